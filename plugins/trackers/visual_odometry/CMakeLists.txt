# visual_odometry: RGB-D visual odometry against a keyframe and the no_movement decision
# (seed 002, IV and V), OpenCV only.
plexus_add_plugin(NAME visual_odometry SOURCES visual_odometry.cpp dense_alignment.cpp
                  visual_odometry_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_video opencv_calib3d)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME visual_odometry_test SOURCES visual_odometry_test.cpp
                  LIBRARIES plexus_visual_odometry_objects opencv_core opencv_imgproc
                            opencv_imgcodecs)
  # seed 002's embedded walk (the hubo_ingress scene) as the camera's input; the odometry's
  # source is compiled in, as two plugins' objects would both define the plugin entry points
  plexus_add_test(NAME visual_odometry_walk_test
                  SOURCES visual_odometry_walk_test.cpp visual_odometry.cpp dense_alignment.cpp
                  LIBRARIES plexus_hubo_ingress_objects opencv_core opencv_imgproc opencv_video
                            opencv_calib3d)
endif()
plexus_add_bench(NAME visual_odometry_bench SOURCES visual_odometry_bench.cpp visual_odometry.cpp
                 dense_alignment.cpp
                 LIBRARIES plexus_hubo_ingress_objects opencv_core opencv_imgproc opencv_video
                           opencv_calib3d)
