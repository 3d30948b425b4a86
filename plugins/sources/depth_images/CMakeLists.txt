# depth_images: the source that replays depth (and colour) image files or a TUM RGB-D folder.
plexus_add_plugin(NAME depth_images SOURCES depth_images.cpp
  LIBRARIES opencv_core opencv_imgcodecs)

# The test compares with the grabber sequence's PCD files via pcl::io::loadPCDFile
# (${PCL_IO_LIBRARY}: the bare libpcl_io.so, see ../pcd_sequence/CMakeLists.txt) and measures
# slambook overlap with pcl_kdtree; it runs depth_to_cloud through StageHarness.
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME depth_images_test SOURCES depth_images_test.cpp
    LIBRARIES plexus_depth_images_objects opencv_core opencv_imgcodecs ${PCL_IO_LIBRARY}
              pcl_kdtree)
endif()
