# forward_kinematics: the robot's skeleton in the camera frame from DH chains (seed 001, eqs. 2-5).
plexus_add_plugin(NAME forward_kinematics
                  SOURCES forward_kinematics.cpp forward_kinematics_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME forward_kinematics_test SOURCES forward_kinematics_test.cpp
                  LIBRARIES plexus_forward_kinematics_objects)
  add_dependencies(forward_kinematics_test plexus_forward_kinematics)
endif()
plexus_add_bench(NAME forward_kinematics_bench SOURCES forward_kinematics_bench.cpp
                 LIBRARIES plexus_forward_kinematics_objects)
