// relative_pose_error.hpp — the relative pose error (RPE) of an estimated 6-DoF trajectory
// against a ground truth, frame to frame (Sturm et al., the TUM RGB-D benchmark's metric at a
// step of one frame).
//
//   plexus::sinks::Trajectory3 truth;
//   truth.add(t, world_from_camera);                  // ascending stamps
//   std::vector<plexus::sinks::StampedPose> estimate{{t0, odom_from_camera0}, ...};
//   plexus::sinks::RpeScore s = plexus::sinks::relative_pose_error(estimate, truth);
//   s.translation_rmse;  // metres; s.rotation_rmse: degrees
//
// For consecutive estimates i-1, i the error is E = (G_{i-1}⁻¹ G_i)⁻¹ (P_{i-1}⁻¹ P_i), G the truth
// interpolated at the estimates' stamps (linear translation, slerp rotation): its translation
// norm and rotation angle. The estimate is aligned to the truth at its first frame for the
// absolute error (ATE); the RPE does not depend on that alignment. Estimates outside the
// truth's time span are not scored.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

namespace plexus::sinks {

struct StampedPose {
  double stamp = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};
using StampedPoses = std::vector<StampedPose, Eigen::aligned_allocator<StampedPose>>;

class Trajectory3 {
 public:
  // Throws plexus::Error when `stamp` does not increase or the pose is not finite.
  void add(double stamp, const Eigen::Isometry3d& pose);
  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  // The pose at `stamp`, interpolated; nullopt outside [first, last] stamp.
  std::optional<Eigen::Isometry3d> at(double stamp) const;

 private:
  StampedPoses poses_;
};

struct RpeScore {
  std::size_t pairs = 0;  // consecutive pairs scored
  double translation_rmse = 0, translation_median = 0, translation_max = 0;  // metres
  double rotation_rmse = 0, rotation_median = 0, rotation_max = 0;           // degrees
  std::size_t aligned = 0;  // frames scored by the absolute error
  double ate_translation_rmse = 0;  // metres, aligned at the first scored frame
  double ate_rotation_rmse = 0;     // degrees
  std::vector<double> translation, rotation;  // per pair, in order
};

RpeScore relative_pose_error(const StampedPoses& estimate, const Trajectory3& truth);

double rotation_angle_deg(const Eigen::Matrix3d& r);

}  // namespace plexus::sinks
