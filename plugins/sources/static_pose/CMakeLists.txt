plexus_add_plugin(NAME static_pose SOURCES static_pose.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME static_pose_test SOURCES static_pose_test.cpp)
endif()
