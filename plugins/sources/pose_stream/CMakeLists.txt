# pose_stream: a trajectory file (TUM `stamp tx ty tz qx qy qz qw`) replayed as a timed stream
# of Odometry batches: odometry, a visual localisation, a ground truth (seed 003).
plexus_add_plugin(NAME pose_stream SOURCES pose_stream.cpp LIBRARIES plexus_pose_file)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME pose_stream_test SOURCES pose_stream_test.cpp)
endif()
