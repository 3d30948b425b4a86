# The depth_map segmenter: supporting planes by RANSAC, then connected components on the
# organized cloud's pixel grid (seed 000, IV-B).
plexus_add_plugin(NAME depth_map
                  SOURCES depth_segmentation.cpp depth_map_stage.cpp
                  LIBRARIES pcl_common)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME depth_map_test SOURCES depth_map_test.cpp
                  LIBRARIES plexus_depth_map_objects)
  # The mosd test reads its frames with the pcd_sequence source (through StageHarness).
  add_dependencies(depth_map_test plexus_pcd_sequence)
endif()
plexus_add_bench(NAME depth_map_bench SOURCES depth_map_bench.cpp
                 LIBRARIES plexus_depth_map_objects)
# The bench reads its mosd frame with the pcd_sequence plugin (through StageHarness).
if(TARGET depth_map_bench)
  add_dependencies(depth_map_bench plexus_pcd_sequence)
endif()
