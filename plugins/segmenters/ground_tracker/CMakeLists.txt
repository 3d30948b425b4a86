# ${PCL_SEGMENTATION_LIBRARY}, not the pcl_segmentation target: see
# ../ransac_euclidean/CMakeLists.txt.
plexus_add_plugin(NAME ground_tracker
                  SOURCES ground_kalman.cpp ground_tracker.cpp ground_tracker_stage.cpp
                  LIBRARIES pcl_common pcl_search pcl_sample_consensus
                            ${PCL_SEGMENTATION_LIBRARY})
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ground_tracker_test SOURCES ground_tracker_test.cpp
                  LIBRARIES plexus_ground_tracker_objects)
endif()
# The bench merges seed 002's two views first: merge_clouds.cpp is compiled in (its objects
# library holds that plugin's exports too, which would clash with this one's).
plexus_add_bench(NAME ground_tracker_bench
                 SOURCES ground_tracker_bench.cpp ../../filters/merge_clouds/merge_clouds.cpp
                 LIBRARIES plexus_ground_tracker_objects)
# The walk to the vehicle on hubo_ingress's scene: its ray caster and merge_clouds compiled in
# (their plugins' objects libraries hold those plugins' exports, which would clash with this
# one's).
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ground_tracker_walk_test
                  SOURCES ground_tracker_walk_test.cpp ../../filters/merge_clouds/merge_clouds.cpp
                          ../../sources/hubo_ingress/hubo_ingress.cpp
                  LIBRARIES plexus_ground_tracker_objects plexus_depth_camera opencv_core)
endif()
