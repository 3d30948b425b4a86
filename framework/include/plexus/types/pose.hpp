// plexus/types/pose.hpp — the sensor's pose in the world (port type "Pose").
//
//   plexus::Pose p;
//   p.world_from_sensor = Eigen::Translation3d(0, 0, 1.75) * Eigen::Quaterniond(...);
//   Eigen::Vector3d in_world = p.world_from_sensor * in_camera;
//
// The world frame is x forward, y left, z up, fixed to the ground at the robot's start
// (seed 000, IV-A). Covariance is over (x, y, z, roll, pitch, yaw), zero when unknown.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "plexus/frames.hpp"
#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct Pose {
  Eigen::Isometry3d world_from_sensor = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::string frame_id = "world";  // the parent frame
  std::string sensor_frame_id;     // the child frame, e.g. "camera"
  Stamp stamp;

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

// Throws plexus::Error when the pose holds a NaN or infinity, or a rotation that is not
// orthonormal to within `tolerance`; `who` names the stage in the message.
void require_valid(const Pose& pose, const std::string& who, double tolerance = 1e-6);

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Pose, "Pose")
