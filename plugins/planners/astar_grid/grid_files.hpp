// plugins/planners/astar_grid/grid_files.hpp — grid maps from files: the Moving AI benchmark's
// .map and .scen (Sturtevant 2012, movingai.com/benchmarks/formats.html). ROS map_server's
// map.yaml + PGM is plexus/ros_map.hpp.
//
//   const plexus::planners::MovingAiMap map = plexus::planners::read_movingai_map("arena.map");
//   for (const auto& q : plexus::planners::read_movingai_scen("arena.map.scen"))
//     plan(map.traversal(), {q.start_x, q.start_y}, {q.goal_x, q.goal_y});  // vs q.optimal
//
// Every malformed line is a plexus::Error naming FILE:LINE.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "astar_grid.hpp"
#include "plexus/types/occupancy_grid.hpp"

namespace plexus::planners {

// A Moving AI map: `.`, `G` and `S` (swamp) passable; `@`, `O`, `T` and `W` (water) blocked.
// Cell (x, y) is column x of row y, row 0 the file's first.
struct MovingAiMap {
  int width = 0;
  int height = 0;
  std::vector<char> passable;  // width * height, row-major
  std::string file;

  // The planner's grid: passable cells at cost 0, the others blocked.
  TraversalGrid traversal() const;
  // An OccupancyGrid (0 passable, 100 blocked) whose cell (x, y) is the map's, at
  // `resolution` metres with its corner at the origin.
  OccupancyGrid occupancy(double resolution) const;
};

struct MovingAiQuery {
  int bucket = 0;
  std::string map;  // the map's file name as the scenario writes it
  int map_width = 0;
  int map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double optimal = 0.0;  // the published shortest octile length (√2 diagonals, no cutting)
  int line = 0;          // in the .scen file
};

MovingAiMap read_movingai_map(const std::filesystem::path& file);
std::vector<MovingAiQuery> read_movingai_scen(const std::filesystem::path& file);

}  // namespace plexus::planners
