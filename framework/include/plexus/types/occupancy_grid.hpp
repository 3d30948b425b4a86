// plexus/types/occupancy_grid.hpp — a 2-D occupancy grid and its costmap (port type
// "OccupancyGrid"), laid out as ROS's nav_msgs/OccupancyGrid.
//
//   plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(400, 400, 0.05, -10.0, -10.0);
//   if (auto c = g.cell_at(2.3, -1.0)) g.cells[g.index(c->x, c->y)] = 100;   // occupied
//   const Eigen::Vector2d centre = g.centre(12, 40);                       // world metres
//
// Cell (x, y) is cells[y * width + x]; x grows along the frame's x axis and y along its y from
// `origin` (the world position of cell (0, 0)'s outer corner; the grid is not rotated). Cells
// hold -1 (unknown) or an occupancy 0..100 (%), as nav_msgs. `cost`, when not empty, is an
// inflated costmap of the same cells with costmap_2d's values: 0 free, 1..252 decaying with the
// distance to the nearest obstacle, 253 within the robot's inscribed radius, 254 lethal (an
// obstacle), 255 unknown; approximators/occupancy_grid's README has the law.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

namespace cost {
inline constexpr std::uint8_t kFree = 0;
inline constexpr std::uint8_t kInscribed = 253;
inline constexpr std::uint8_t kLethal = 254;
inline constexpr std::uint8_t kUnknown = 255;
}  // namespace cost

struct GridCell {
  int x = 0;
  int y = 0;
  bool operator==(const GridCell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const GridCell& o) const { return !(*this == o); }
};

struct OccupancyGrid {
  double resolution = 0.05;  // metres per cell side
  double origin_x = 0.0;     // world position of cell (0, 0)'s corner, metres
  double origin_y = 0.0;
  int width = 0;             // cells along x
  int height = 0;            // cells along y
  std::vector<std::int8_t> cells;   // width * height: -1 unknown, else 0..100
  std::vector<std::uint8_t> cost;   // empty, or width * height costmap values (see above)
  std::string frame_id = "world";
  Stamp stamp;

  // A grid of unknown cells.
  static OccupancyGrid unknown(int width, int height, double resolution, double origin_x,
                               double origin_y) {
    OccupancyGrid g;
    g.width = width;
    g.height = height;
    g.resolution = resolution;
    g.origin_x = origin_x;
    g.origin_y = origin_y;
    g.cells.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), -1);
    return g;
  }

  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  // The cell holding world point (wx, wy); nullopt outside the grid or for a NaN.
  std::optional<GridCell> cell_at(double wx, double wy) const {
    const double fx = std::floor((wx - origin_x) / resolution);
    const double fy = std::floor((wy - origin_y) / resolution);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return std::nullopt;
    return GridCell{static_cast<int>(fx), static_cast<int>(fy)};
  }
  // The world position of a cell's centre.
  Eigen::Vector2d centre(int x, int y) const {
    return {origin_x + (x + 0.5) * resolution, origin_y + (y + 0.5) * resolution};
  }
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::OccupancyGrid, "OccupancyGrid")
