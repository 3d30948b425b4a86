// forward_kinematics.hpp — a robot's skeleton in the camera frame from its joint state
// (seed 001, eqs. 2, 3 and 5), and the reading of the stage's nested parameters.
//
//   plexus::filters::ForwardKinematicsConfig config = plexus::filters::read_forward_kinematics_config(params);
//   plexus::filters::ForwardKinematics fk(std::move(config));
//   plexus::Skeleton skeleton;
//   fk.compute(joint_state, skeleton);     // throws plexus::Error for a missing or NaN joint
//
// Direction of T (eq. 3), pinned: `camera_from_robot` maps robot-base-frame points INTO the
// camera frame, X_camera = T · X_robot. The seed's eq. 3 and eq. 4 name the two frames the
// other way round in places; with calibration pairs the fit is computed robot -> camera.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "plexus/kinematics.hpp"
#include "plexus/params.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::filters {

struct FkChain {
  DhChain dh;            // name, base_from_chain (robot base <- frame 0), rows, joint names
  bool movable = true;   // false: a fixed chain (the torso); none of its links is movable
};

struct ForwardKinematicsConfig {
  std::vector<FkChain> chains;
  Eigen::Isometry3d camera_from_robot = Eigen::Isometry3d::Identity();  // T of eq. 3
  std::optional<double> calibration_rms;  // metres, when T was fitted to calibration pairs
  std::size_t points_per_link = 5;        // m of eq. 5
  std::string frame = "camera";
};

// The stage's parameters read into a config. A problem inside `chains`, `camera_from_robot` or
// `calibration_pairs` is a plexus::ParamValueError at the offending key or value; problems of
// the parameters taken together (neither or both of the transform's forms, a degenerate or
// inconsistent calibration set) are plexus::ParamErrors on the parameter to change.
ForwardKinematicsConfig read_forward_kinematics_config(const Params& params);

// A transform written as {xyz: [x, y, z], rpy: [roll, pitch, yaw]} (URDF convention:
// R = Rz(yaw) Ry(pitch) Rx(roll), then the translation), as {matrix: 4 rows of 4}, or as a
// list of these composed left to right ([mount, offset] = mount · offset). `param` and `what`
// name it in messages.
Eigen::Isometry3d read_transform(const RawValue& value, const std::string& param,
                                 const std::string& what);

// Eq. 5 on one chain whose `joints` and `link_movable` are filled: m points per link
// x_k = X_i + j/m (X_{i+1} − X_i), j = 0..m−1, then the last vertex once; point_link[k] = i.
void interpolate_chain(SkeletonChain& chain, std::size_t points_per_link);

class ForwardKinematics {
 public:
  explicit ForwardKinematics(ForwardKinematicsConfig config);

  // The skeleton of `joints` (eqs. 2, 3, 5), in the config's frame, stamped as `joints`.
  // Throws plexus::Error naming the chain and joint when a joint is missing from the state
  // (listing the names it has) or its position is not finite.
  void compute(const JointState& joints, Skeleton& out);

  const ForwardKinematicsConfig& config() const { return config_; }

 private:
  ForwardKinematicsConfig config_;
  std::vector<double> angles_;  // reused per chain and frame
};

}  // namespace plexus::filters
