plexus_add_plugin(NAME voxel_grid SOURCES voxel_grid.cpp voxel_grid_stage.cpp)
# ${PCL_IO_LIBRARY}, not the pcl_io target: the target drags in VTK, whose VTK::mpi names an
# MPI::MPI_C target nobody defines, and CMake's generate step fails.
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME voxel_grid_test SOURCES voxel_grid_test.cpp
                  LIBRARIES plexus_voxel_grid_objects pcl_filters ${PCL_IO_LIBRARY})
  plexus_add_test(NAME voxel_grid_stage_test SOURCES voxel_grid_stage_test.cpp)
endif()
plexus_add_bench(NAME voxel_grid_bench SOURCES voxel_grid_bench.cpp
                 LIBRARIES plexus_voxel_grid_objects pcl_filters ${PCL_IO_LIBRARY})
