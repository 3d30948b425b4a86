# occupancy_grid: a persistent 2-D occupancy grid and its inflated costmap (seed 003).
plexus_add_plugin(NAME occupancy_grid SOURCES occupancy_mapper.cpp occupancy_grid_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME occupancy_grid_test SOURCES occupancy_grid_test.cpp
                  LIBRARIES plexus_occupancy_grid_objects)
endif()
