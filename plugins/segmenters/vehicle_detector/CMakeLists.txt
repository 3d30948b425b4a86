# vehicle_detector: seed 002 §III's vehicle detection, 2-D template matching of a coarse vehicle
# model on the obstacles' heightmap. The test and the bench render hubo_ingress's scene:
# hubo_ingress.cpp is compiled in (its objects library holds that plugin's exports too, which
# would clash with this one's).
plexus_add_plugin(NAME vehicle_detector SOURCES vehicle_detector.cpp vehicle_detector_stage.cpp
                  LIBRARIES pcl_common)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME vehicle_detector_test
                  SOURCES vehicle_detector_test.cpp ../../sources/hubo_ingress/hubo_ingress.cpp
                  LIBRARIES plexus_vehicle_detector_objects plexus_depth_camera opencv_core)
endif()
plexus_add_bench(NAME vehicle_detector_bench
                 SOURCES vehicle_detector_bench.cpp ../../sources/hubo_ingress/hubo_ingress.cpp
                 LIBRARIES plexus_vehicle_detector_objects plexus_depth_camera opencv_core)
