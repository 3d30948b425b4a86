plexus_add_plugin(NAME to_world SOURCES to_world.cpp to_world_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME to_world_test SOURCES to_world_test.cpp LIBRARIES plexus_to_world_objects)
  plexus_add_test(NAME to_world_stage_test SOURCES to_world_stage_test.cpp)
endif()
# ${PCL_IO_LIBRARY}, not the pcl_io target: see ../voxel_grid/CMakeLists.txt.
plexus_add_bench(NAME to_world_bench SOURCES to_world_bench.cpp
                 LIBRARIES plexus_to_world_objects ${PCL_IO_LIBRARY})
