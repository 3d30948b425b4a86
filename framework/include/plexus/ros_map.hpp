// plexus/ros_map.hpp — occupancy grids in ROS map_server's format: map.yaml + a PGM image, as
// RTAB-Map, Nav2's map_saver and the ROS map repositories write them.
//
//   plexus::OccupancyGrid g = plexus::read_ros_map("rosmaps/willow_full/map.yaml");
//   plexus::write_ros_map(g, out / "map.yaml");   // map.yaml + map.pgm, each whole or absent
//
// Reading: the yaml's image (a P5 PGM, relative to the yaml), resolution, origin [x, y, yaw]
// (yaw must be 0: OccupancyGrid is not rotated), negate, occupied_thresh, free_thresh and mode
// (trinary, the default; scale; raw). The image's top row is the grid's last (y up). Every
// problem is a plexus::Error naming FILE:LINE.
//
// Writing, as map_saver does in trinary mode: occupied cells (>= occupied_percent) black (0),
// free cells (<= free_percent) white (254), the rest and unknown cells 205; the yaml says
// occupied_thresh 0.65 and free_thresh 0.196, so that reading it back gives the same three
// classes.
#pragma once

#include <filesystem>

#include "plexus/types/occupancy_grid.hpp"

namespace plexus {

OccupancyGrid read_ros_map(const std::filesystem::path& yaml_file);

// Writes `yaml_file` and the PGM beside it (same stem, .pgm).
void write_ros_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_file,
                   int occupied_percent = 65, int free_percent = 19);

}  // namespace plexus
