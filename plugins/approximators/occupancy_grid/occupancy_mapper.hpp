// occupancy_mapper.hpp — a persistent 2-D occupancy grid built from depth-camera points, and
// its inflated costmap (seed 003, §4.2.3 and §5.2: a 0.05 m grid, 0.5 m inflation).
//
//   plexus::approximators::MapperOptions o;            // 0.05 m cells, 20 x 20 m, G1 band
//   plexus::approximators::OccupancyMapper mapper(o);
//   mapper.integrate(world_points, camera_position);   // once per frame, world frame
//   plexus::OccupancyGrid grid = mapper.grid();        // cells 0..100 / -1 and the costs
//
// Per frame: the points in the height band above the floor (an obstacle the robot could hit)
// and the points on the floor are binned into cells first; one 2-D ray per such cell from the
// camera's cell marks the cells it crosses as missed (free), the end cell as hit (band) or
// missed (floor). A cell changes at most once per frame, a hit winning over a miss. Log-odds
// l += l_hit or l_miss, clamped to [l_min, l_max], persist across frames (a binary Bayes
// filter, Thrun et al., Probabilistic Robotics §9.2). Heights are along `up` (a unit vector:
// z in a z-up world; a dataset's gravity direction otherwise), the grid's axes span the plane
// perpendicular to it.
//
// inflate() is costmap_2d's inflation layer law, with d the distance between cell centres:
//   254 (lethal) on an occupied cell, 253 (inscribed) for 0 < d <= r_inscribed,
//   floor(252 · exp(−k · (d − r_inscribed))) for r_inscribed < d <= r_inflation, 0 beyond;
// unknown cells are 255 unless an obstacle's inflation is higher.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "plexus/types/occupancy_grid.hpp"

namespace plexus::approximators {

struct MapperOptions {
  double resolution = 0.05;  // m (seed 003, §5.2)
  double origin_x = -10.0;   // m: the grid's corner in the grid plane
  double origin_y = -10.0;
  int width = 400;           // cells
  int height = 400;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double floor_height = 0.0;   // m along `up`
  double floor_band = 0.05;    // m: points within this of the floor are floor (free)
  double max_height = 1.40;    // m above the floor: the G1 (1.32 m) and a margin
  double max_range = 4.0;      // m: farther points are noise at a D435i's z² error
  double l_hit = 0.85;         // log-odds of a hit (p 0.70)
  double l_miss = -0.4;        // of a miss (p 0.40)
  double l_min = -2.0;         // clamps, so that a map can change again
  double l_max = 3.5;
  double occupied_probability = 0.65;  // at or above: lethal in the costmap
  double inscribed_radius = 0.25;      // m: the robot's radius
  double inflation_radius = 0.5;       // m (seed 003)
  double cost_scaling_factor = 10.0;   // k, costmap_2d's default
};

// Throws plexus::Error naming the option when the options cannot make a grid.
void check_mapper_options(const MapperOptions& o);

class OccupancyMapper {
 public:
  explicit OccupancyMapper(MapperOptions options);

  // One frame: world points (NaN ones skipped) seen from `camera` (world position).
  void integrate(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& camera);

  // The grid: cells −1 (never seen) or round(100 p), and the inflated costs.
  plexus::OccupancyGrid grid() const;

  // Starts from a known map (a map_server file): its known cells set the log-odds of the
  // grid cells whose centres fall in them (0..100 % as a probability, clamped). Throws
  // plexus::Error when the map's resolution differs from the grid's.
  void seed_from(const plexus::OccupancyGrid& map);

  const MapperOptions& options() const { return options_; }
  // After integrate(): the frame's hit and floor cells, and the cells its rays crossed.
  std::size_t frame_hit_cells() const { return frame_hits_; }
  std::size_t frame_floor_cells() const { return frame_floor_; }
  std::size_t frame_ray_cells() const { return frame_rays_; }

 private:
  MapperOptions options_;
  Eigen::Vector3d axis_x_, axis_y_;  // the grid plane's axes
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::uint32_t> frame_mark_;  // last frame that changed the cell
  std::vector<std::uint8_t> cell_kind_;    // this frame: 0 none, 1 floor, 2 hit
  std::vector<std::uint32_t> ends_;        // this frame's hit/floor cells
  std::uint32_t frame_ = 0;
  std::size_t frame_hits_ = 0, frame_floor_ = 0, frame_rays_ = 0;
};

// Fills grid.cost from grid.cells: occupied = cells >= round(100 · occupied_probability).
void inflate(plexus::OccupancyGrid& grid, double occupied_probability, double inscribed_radius,
             double inflation_radius, double cost_scaling_factor);

// costmap_2d's cost at distance d (m) from the nearest obstacle cell's centre.
std::uint8_t inflation_cost(double d, double inscribed_radius, double inflation_radius,
                            double cost_scaling_factor);

}  // namespace plexus::approximators
