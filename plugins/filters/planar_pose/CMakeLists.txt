# planar_pose: a pose's x, y and yaw, level on the ground (a walking robot's ground frame).
plexus_add_plugin(NAME planar_pose SOURCES planar_pose.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME planar_pose_test SOURCES planar_pose_test.cpp)
endif()
