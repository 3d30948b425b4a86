# camera_pose: a robot base's pose composed with its camera's mount (seed 003's D435i on the G1).
plexus_add_plugin(NAME camera_pose SOURCES camera_pose.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME camera_pose_test SOURCES camera_pose_test.cpp)
endif()
