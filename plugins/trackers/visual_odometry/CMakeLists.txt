# visual_odometry: RGB-D visual odometry against a keyframe and the no_movement decision
# (seed 002, IV and V), OpenCV only.
plexus_add_plugin(NAME visual_odometry SOURCES visual_odometry.cpp visual_odometry_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_video opencv_calib3d)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME visual_odometry_test SOURCES visual_odometry_test.cpp
                  LIBRARIES plexus_visual_odometry_objects opencv_core opencv_imgproc
                            opencv_imgcodecs)
endif()
plexus_add_bench(NAME visual_odometry_bench SOURCES visual_odometry_bench.cpp
                 LIBRARIES plexus_visual_odometry_objects opencv_core opencv_imgproc)
