# The segments_pcd sink: each frame's segmentation as a binary PCD (x y z label).
plexus_add_plugin(NAME segments_pcd SOURCES segments_pcd.cpp segments_pcd_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  # ${PCL_IO_LIBRARY}, not pcl_io: see ../../filters/voxel_grid/CMakeLists.txt (VTK's MPI).
  plexus_add_test(NAME segments_pcd_test SOURCES segments_pcd_test.cpp
                  LIBRARIES plexus_segments_pcd_objects ${PCL_IO_LIBRARY})
endif()
