// plexus/kinematics.hpp — standard Denavit–Hartenberg chains as polylines, and the rigid
// transform that best maps one set of points onto another (seed 001, eqs. 2–4).
//
//   plexus::DhChain left;
//   left.name = "left";
//   left.base_from_chain = mount;                               // the arm's mount on the base
//   left.rows = {{0.27035, 0.069, -M_PI / 2, 0.0}, ...};        // d, a, alpha, theta_offset
//   left.joints = {"left_s0", "left_s1", ...};                  // one per row, "" when fixed
//   plexus::ChainPolyline line = plexus::dh_polyline(left, angles);   // robot base frame
//
//   plexus::RigidFit fit = plexus::fit_rigid_transform(robot_points, camera_points);
//   Eigen::Vector3d in_camera = fit.to_from_from * in_robot;   // T of eq. 3; fit.rms in metres
//
// Used by the stages that compute a robot's skeleton and by the scenes that draw one, so both
// agree on the kinematics to the last bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace plexus {

// One row of a standard DH table: ^{i-1}A_i = Rz(θ_i + theta_offset) · Tz(d) · Tx(a) · Rx(alpha),
// θ_i the row's joint angle (0 for a fixed row). Metres and radians.
struct DhRow {
  double d = 0.0;
  double a = 0.0;
  double alpha = 0.0;
  double theta_offset = 0.0;
};

struct DhChain {
  std::string name;
  Eigen::Isometry3d base_from_chain = Eigen::Isometry3d::Identity();  // frame 0 on the base
  std::vector<DhRow> rows;
  std::vector<std::string> joints;  // joints[i] turns row i; "" for a row no joint turns
};

// The chain as a polyline in the robot's base frame: X_0 (frame 0's origin), then per row the
// corner after Tz(d) when both d and a are non-zero (else the elbow corner is cut), and frame
// i's origin. Vertices closer than 1e-9 m to the previous one are dropped.
struct ChainPolyline {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::uint8_t> link_movable;  // per segment vertices[i] -> vertices[i+1]: 1 when a
                                           // joint at or before its row turns it
  Eigen::Isometry3d base_from_end = Eigen::Isometry3d::Identity();  // frame n: X_n's frame
};

// Throws plexus::Error when `angles` does not have one value per row, or a value is not finite.
ChainPolyline dh_polyline(const DhChain& chain, const std::vector<double>& angles);

// ^{i-1}A_i of one row at joint angle `theta`.
Eigen::Isometry3d dh_transform(const DhRow& row, double theta);

// The rigid transform T minimising Σ‖T·from_i − to_i‖² (Kabsch/Umeyama, no scale), and the RMS
// of the residuals. Needs at least 3 pairs whose `from` and `to` points are not collinear;
// fewer pairs, mismatched counts, non-finite coordinates or a degenerate set throw
// plexus::Error saying which.
struct RigidFit {
  Eigen::Isometry3d to_from_from = Eigen::Isometry3d::Identity();
  double rms = 0.0;  // metres
};
RigidFit fit_rigid_transform(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to);

}  // namespace plexus
