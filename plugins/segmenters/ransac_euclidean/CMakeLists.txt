# The ransac_euclidean segmenter: RANSAC plane removal + Euclidean clusters (seed 000, IV-B).
# ${PCL_SEGMENTATION_LIBRARY} and ${PCL_IO_LIBRARY}, not the pcl_segmentation and pcl_io
# targets: those drag in VTK, whose VTK::mpi names an undefined MPI::MPI_C target (see
# ../../filters/voxel_grid/CMakeLists.txt).
plexus_add_plugin(NAME ransac_euclidean
                  SOURCES plane_removal.cpp euclidean_clustering.cpp segmenter_params.cpp
                          ransac_euclidean_stage.cpp global_plane_stage.cpp
                  LIBRARIES pcl_common pcl_search pcl_kdtree pcl_sample_consensus
                            ${PCL_SEGMENTATION_LIBRARY})
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ransac_euclidean_test SOURCES ransac_euclidean_test.cpp
                  LIBRARIES plexus_ransac_euclidean_objects pcl_filters ${PCL_IO_LIBRARY})
  plexus_add_test(NAME global_plane_test SOURCES global_plane_test.cpp)
endif()
plexus_add_bench(NAME ransac_euclidean_bench SOURCES ransac_euclidean_bench.cpp
                 LIBRARIES plexus_ransac_euclidean_objects pcl_filters ${PCL_IO_LIBRARY})
# The bench renders its synthetic frame with these plugins (through StageHarness).
if(TARGET ransac_euclidean_bench)
  add_dependencies(ransac_euclidean_bench plexus_synthetic plexus_to_world plexus_voxel_grid)
endif()
