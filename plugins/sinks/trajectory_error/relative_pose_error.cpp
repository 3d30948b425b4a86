// relative_pose_error.cpp — see relative_pose_error.hpp.
#include "relative_pose_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plexus/error.hpp"

namespace plexus::sinks {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  if (v.size() % 2 == 1) return v[h];
  const double upper = v[h];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + h));
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

}  // namespace

double rotation_angle_deg(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

void Trajectory3::add(double stamp, const Eigen::Isometry3d& pose) {
  if (!std::isfinite(stamp) || !pose.matrix().allFinite())
    throw plexus::Error("a ground-truth pose or stamp is not finite");
  if (!poses_.empty() && !(stamp > poses_.back().stamp))
    throw plexus::Error("ground-truth stamps must increase (" + std::to_string(stamp) +
                        " after " + std::to_string(poses_.back().stamp) + ")");
  poses_.push_back({stamp, pose});
}

std::optional<Eigen::Isometry3d> Trajectory3::at(double stamp) const {
  if (poses_.empty() || stamp < poses_.front().stamp || stamp > poses_.back().stamp)
    return std::nullopt;
  const auto hi = std::lower_bound(
      poses_.begin(), poses_.end(), stamp,
      [](const StampedPose& p, double s) { return p.stamp < s; });
  if (hi->stamp == stamp || hi == poses_.begin()) return hi->pose;
  const auto lo = hi - 1;
  const double a = (stamp - lo->stamp) / (hi->stamp - lo->stamp);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = (1 - a) * lo->pose.translation() + a * hi->pose.translation();
  t.linear() = Eigen::Quaterniond(lo->pose.linear())
                   .slerp(a, Eigen::Quaterniond(hi->pose.linear()))
                   .normalized()
                   .toRotationMatrix();
  return t;
}

RpeScore relative_pose_error(const StampedPoses& estimate, const Trajectory3& truth) {
  RpeScore s;
  std::optional<Eigen::Isometry3d> last_est, last_truth, truth_from_estimate;
  double ate_t2 = 0, ate_r2 = 0;
  for (const StampedPose& e : estimate) {
    const auto g = truth.at(e.stamp);
    if (!g) {
      last_est.reset();
      last_truth.reset();
      continue;
    }
    if (!truth_from_estimate) truth_from_estimate = *g * e.pose.inverse();
    const Eigen::Isometry3d aligned_error = g->inverse() * (*truth_from_estimate * e.pose);
    ate_t2 += aligned_error.translation().squaredNorm();
    ate_r2 += std::pow(rotation_angle_deg(aligned_error.linear()), 2);
    ++s.aligned;
    if (last_est) {
      const Eigen::Isometry3d err =
          (last_truth->inverse() * *g).inverse() * (last_est->inverse() * e.pose);
      s.translation.push_back(err.translation().norm());
      s.rotation.push_back(rotation_angle_deg(err.linear()));
    }
    last_est = e.pose;
    last_truth = *g;
  }
  s.pairs = s.translation.size();
  s.translation_rmse = rms(s.translation);
  s.rotation_rmse = rms(s.rotation);
  s.translation_median = median(s.translation);
  s.rotation_median = median(s.rotation);
  if (s.pairs) {
    s.translation_max = *std::max_element(s.translation.begin(), s.translation.end());
    s.rotation_max = *std::max_element(s.rotation.begin(), s.rotation.end());
  }
  if (s.aligned) {
    s.ate_translation_rmse = std::sqrt(ate_t2 / s.aligned);
    s.ate_rotation_rmse = std::sqrt(ate_r2 / s.aligned);
  }
  return s;
}

}  // namespace plexus::sinks
