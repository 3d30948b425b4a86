# depth_to_cloud: the filter that back-projects a depth image into an organized cloud.
plexus_add_plugin(NAME depth_to_cloud SOURCES depth_to_cloud.cpp depth_to_cloud_stage.cpp
  LIBRARIES opencv_core)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME depth_to_cloud_test SOURCES depth_to_cloud_test.cpp
    LIBRARIES plexus_depth_to_cloud_objects opencv_core)
endif()
plexus_add_bench(NAME depth_to_cloud_bench SOURCES depth_to_cloud_bench.cpp
  LIBRARIES plexus_depth_to_cloud_objects opencv_core)
