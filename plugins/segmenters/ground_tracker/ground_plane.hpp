// ground_plane.hpp — the tracked ground plane (port type "GroundPlane"), ground_tracker's
// `ground` output (seed 002, III).
//
//   auto g = ctx.input<plexus::segmenters::GroundPlane>("ground");
//   double height_above_ground = g->normal.dot(p) + g->d;   // p in g->frame_id
//   if (!g->accepted) { /* this frame's estimate is the Kalman prediction alone */ }
#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "plexus/port_type.hpp"

namespace plexus::segmenters {

struct GroundPlane {
  // The plane normal . p + d = 0 in frame_id, the unit normal pointing up (towards the side of
  // the frame's +z), so d is the height of the frame's origin above the ground.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  // The filter's state: the normal's tilts atan2(n_x, n_z), atan2(n_y, n_z) (rad) and the
  // height d (m), with its 3 x 3 covariance over (tilt_x, tilt_y, height).
  double tilt_x = 0.0;
  double tilt_y = 0.0;
  double height = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool accepted = false;     // this frame's RANSAC plane updated the estimate
  std::size_t inliers = 0;   // of the accepted fit, in the points sampled for RANSAC
  std::string frame_id;
  double stamp = 0.0;
};

}  // namespace plexus::segmenters

PLEXUS_PORT_TYPE(plexus::segmenters::GroundPlane, "GroundPlane")
