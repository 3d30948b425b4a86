# waypoints: a list of goals, the next one taken when the robot reaches the current (seed 003).
plexus_add_plugin(NAME waypoints SOURCES waypoints.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME waypoints_test SOURCES waypoints_test.cpp)
endif()
