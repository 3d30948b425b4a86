# trajectory_error: a 6-DoF pose stream scored against a ground truth by the relative pose
# error per frame (seed 002, IV: visual odometry against OpenCV's RgbdOdometry).
plexus_add_plugin(NAME trajectory_error SOURCES relative_pose_error.cpp
                  trajectory_error_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME trajectory_error_test SOURCES trajectory_error_test.cpp
                  LIBRARIES plexus_trajectory_error_objects)
endif()
