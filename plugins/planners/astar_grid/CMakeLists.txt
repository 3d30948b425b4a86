# astar_grid: the grid A* planner of seed 003 and its map sources (Moving AI, ROS map_server).
plexus_add_plugin(NAME astar_grid SOURCES astar_grid.cpp grid_files.cpp astar_grid_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME astar_grid_test SOURCES astar_grid_test.cpp
                  LIBRARIES plexus_astar_grid_objects)
  plexus_add_test(NAME astar_grid_stage_test SOURCES astar_grid_stage_test.cpp)
endif()
plexus_add_bench(NAME astar_grid_bench SOURCES astar_grid_bench.cpp
                 LIBRARIES plexus_astar_grid_objects)
