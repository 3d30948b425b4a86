// plexus/camera_mount.hpp — where a camera's optical frame is, given how its body is mounted.
//
//   // A camera 1.2 m up on the robot's base, pitched 20° down:
//   Eigen::Isometry3d base_from_camera = plexus::camera_mount({0.1, 0, 1.2}, {0, 20, 0});
//   Eigen::Isometry3d world_from_camera = world_from_base * base_from_camera;
//
// The body's axes are x forward, y left, z up (the parent's, turned by yaw about z, then pitch
// about y — positive looks down — then roll about x, in degrees, as a person measures a
// mount); the optical frame is x right, y down, z forward (docs/architecture.md §2).
#pragma once

#include <array>

#include <Eigen/Geometry>

namespace plexus {

Eigen::Isometry3d camera_mount(const std::array<double, 3>& position,
                               const std::array<double, 3>& roll_pitch_yaw_deg);

}  // namespace plexus
