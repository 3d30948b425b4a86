// plugins/approximators/doorway/doorway.hpp — seed 002 §III's doorway search: the floor slice,
// a horizontal RANSAC plane, and the floor rectangle maximising P(R) = (N_in − N_out)/A by a
// cross-entropy search (port type "FloorRectangle").
//
//   plexus::approximators::DoorwayOptions o;            // defaults: the seed's numbers
//   o.axis_known = true; o.axis = {1.0, 0.0, 1.57}; o.vehicle_width = 1.1;
//   plexus::approximators::FloorRectangle r = plexus::approximators::find_doorway(cloud, o, {0, 0});
//   if (r.found) goal = r.entry;                        // P_entry, stand-off before the edge
//
// The cloud is rectified: z up, the ground at z = 0, only the vehicle's points.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plexus/port_type.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/navigation.hpp"

namespace plexus::approximators {

struct FloorRectangle {
  bool found = false;
  std::string why;                // when not found: what was missing
  double cx = 0.0, cy = 0.0;      // centre, m
  double yaw = 0.0;               // rad: the direction of `length`
  double length = 0.0, width = 0.0;
  double height = 0.0;            // the floor plane's z at the centre
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  // n·p + d = 0, n up, unit
  std::array<Eigen::Vector2d, 4> corners;  // counter-clockwise; side i: corner i -> i+1
  int edge = -1;                           // the side facing the robot: the doorway
  Eigen::Vector2d edge_a = Eigen::Vector2d::Zero(), edge_b = Eigen::Vector2d::Zero();
  PlanarPose entry;               // P_entry: stand-off before the edge's midpoint, facing in
  double score = 0.0;             // P(R) of the rectangle found
  double fill = 1.0;              // the floor's seen density (inlier cells / closed region)
  std::size_t slice_points = 0, inliers = 0, impingements = 0;
  std::string frame_id;
  double stamp = 0.0;
};

struct DoorwayOptions {
  double slice_min = 0.15, slice_max = 0.40;  // z_floor bounds, m (§III)
  double max_tilt = 0.0872664625997165;       // 5 deg: the normal's angle to vertical
  double plane_distance = 0.02;               // RANSAC inlier distance, m
  int ransac_iterations = 300;
  std::size_t min_inliers = 50;
  double min_score = 0.2;                     // a best rectangle scoring less is no floor
  double cell = 0.02;                         // occupancy cell of N_in / N_out / A, m
  double min_fill = 0.25;                      // R grows while its cells are floor this often,
                                              // relative to the floor's seen density
  int closing = 1;                            // cells: the closing that measures that density
  int iterations = 10;                        // cross-entropy iterations (§III: 10)
  int samples = 200;                          // rectangles per iteration
  double elite_fraction = 0.1;
  std::uint32_t seed = 1;
  bool axis_known = true;                     // §III's 2 free variables
  std::array<double, 3> axis{0.0, 0.0, 0.0};  // a point (x, y) of the centreline and its yaw
  double vehicle_width = 1.2;
  std::array<double, 2> along_range{-2.0, 2.0};   // centre's offset along the axis, m
  std::array<double, 2> length_range{0.2, 1.2};
  std::array<double, 2> width_range{0.4, 1.6};     // general mode
  std::array<double, 4> center_box{-5, -5, 5, 5};  // general mode: xmin, ymin, xmax, ymax
  std::array<double, 2> yaw_range{-1.5707963267948966, 1.5707963267948966};
  double standoff = 0.25;                     // P_entry's distance before the edge, m
  double impingement_min = 0.04;              // above the floor plane, m
  double impingement_max = 1.5;
};

// The search; `impinging` (when given) receives the impingement points.
FloorRectangle find_doorway(const Cloud& cloud, const DoorwayOptions& o,
                            const Eigen::Vector2d& robot, Cloud* impinging = nullptr);

// The corners of a rectangle, counter-clockwise from (+length/2, -width/2).
std::array<Eigen::Vector2d, 4> rectangle_corners(double cx, double cy, double yaw,
                                                 double length, double width);

}  // namespace plexus::approximators

PLEXUS_PORT_TYPE(plexus::approximators::FloorRectangle, "FloorRectangle")
