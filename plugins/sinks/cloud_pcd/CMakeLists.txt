# The cloud_pcd sink: each frame's cloud as a binary PCD (x y z).
plexus_add_plugin(NAME cloud_pcd SOURCES cloud_pcd_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  # ${PCL_IO_LIBRARY}, not pcl_io: see ../../filters/voxel_grid/CMakeLists.txt (VTK's MPI).
  plexus_add_test(NAME cloud_pcd_test SOURCES cloud_pcd_test.cpp
                  LIBRARIES plexus_cloud_pcd_objects ${PCL_IO_LIBRARY})
endif()
