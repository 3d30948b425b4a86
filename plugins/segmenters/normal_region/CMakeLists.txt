# The normal_region segmenter: surface normals + region growing, separating touching and
# stacked objects (seed 000, IV-B, normal-based segmentation).
plexus_add_plugin(NAME normal_region
                  SOURCES normal_region.cpp normal_region_stage.cpp
                  LIBRARIES pcl_common pcl_kdtree)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME normal_region_test SOURCES normal_region_test.cpp
                  LIBRARIES plexus_normal_region_objects)
  # The mosd test reads the scenes through the pcd_sequence plugin.
  add_dependencies(normal_region_test plexus_pcd_sequence)
endif()
plexus_add_bench(NAME normal_region_bench SOURCES normal_region_bench.cpp
                 LIBRARIES plexus_normal_region_objects ${PCL_IO_LIBRARY})
