// plexus/types/odometry.hpp — stamped poses and/or twists of one tick (port type "Odometry").
//
//   const auto odom = ctx.input<plexus::Odometry>("odometry");   // from pose_stream, a simulator
//   for (const plexus::OdometrySample& s : odom->samples)         // ascending stamps
//     if (s.has_pose) use(s.stamp, s.pose.translation());         // odom->frame_id from the base
//
// One type for every pose stream: wheel or leg odometry (in an `odom` frame that drifts), a
// visual localisation (in `world`/`map`, low rate, late, sometimes wrong), a motion-capture
// ground truth. Like ImuSamples it carries the batch of samples stamped in
// (previous tick, this tick]: many for a 200 Hz stream, none on most ticks for a 5 Hz one.
// Covariances are over (x, y, z, roll, pitch, yaw) and (vx, vy, vz, wx, wy, wz); zero means
// unknown.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct OdometrySample {
  Stamp stamp;
  bool has_pose = true;
  // frame_id from child_frame_id: the robot's base in the odometry's frame.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  bool has_twist = false;
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // m/s, in the child frame
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // rad/s, in the child frame
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

struct Odometry {
  std::vector<OdometrySample, Eigen::aligned_allocator<OdometrySample>> samples;  // ascending
  double from = 0.0;  // the previous tick's stamp (seconds): samples are in (from, to]
  double to = 0.0;    // this tick's stamp
  std::string frame_id = "odom";        // the parent frame of the poses
  std::string child_frame_id = "base";  // the frame that moves
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Odometry, "Odometry")
