plexus_add_plugin(NAME fixed_radius_robot SOURCES fixed_radius_robot.cpp fixed_radius_robot_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME fixed_radius_robot_test SOURCES fixed_radius_robot_test.cpp
                  LIBRARIES plexus_fixed_radius_robot_objects)
  plexus_add_test(NAME fixed_radius_robot_stage_test SOURCES fixed_radius_robot_stage_test.cpp)
endif()
plexus_add_bench(NAME fixed_radius_robot_bench SOURCES fixed_radius_robot_bench.cpp
                 LIBRARIES plexus_fixed_radius_robot_objects)
