// fixed_radius_robot.cpp — the previous method of seed 001, section 5, point by point.
#include "fixed_radius_robot.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "plexus/error.hpp"

namespace plexus::segmenters {

std::array<std::size_t, robot_category::count> FixedRadiusRobot::segment(
    const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<float>& distance,
    const Skeleton& skeleton, std::vector<std::uint32_t>& categories) {
  const std::size_t n = cloud.size();
  require_distance_per_point(n, distance.size());
  left_.refill(skeleton, kLeftArm);
  right_.refill(skeleton, kRightArm);

  const float radius = static_cast<float>(params_.radius);
  const float reach_squared = static_cast<float>(params_.d_obs * params_.d_obs);
  const bool with_operated = params_.d_pd.has_value();
  const float d_pd_squared = with_operated ? static_cast<float>(*params_.d_pd * *params_.d_pd) : 0;

  categories.resize(n);
  std::array<std::size_t, robot_category::count> counts{};
  for (std::size_t i = 0; i < n; ++i) {
    const pcl::PointXYZ& q = cloud[i];
    const Eigen::Vector3f p(q.x, q.y, q.z);
    std::uint32_t category;
    if (distance[i] < radius) {
      category = robot_category::robot;  // seed 001, section 5: inside the neighbourhood
    } else if (!p.allFinite()) {
      category = robot_category::other;
    } else if (with_operated && ((p - left_.end_effector()).squaredNorm() < d_pd_squared ||
                                 (p - right_.end_effector()).squaredNorm() < d_pd_squared)) {
      category = robot_category::operated;
    } else {
      category = obstacle_category(left_.within(p, reach_squared),
                                   right_.within(p, reach_squared));
    }
    categories[i] = category;
    ++counts[category];
  }
  return counts;
}

float radius_enclosing_robot(const std::vector<float>& distance,
                             const std::vector<std::uint32_t>& truth, std::uint32_t robot_label) {
  if (distance.size() != truth.size())
    throw Error("radius_enclosing_robot: " + std::to_string(truth.size()) +
                " ground-truth labels for " + std::to_string(distance.size()) +
                " distances: both must be aligned with the ROI cloud");
  float largest = -1.0f;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] != robot_label) continue;
    if (!std::isfinite(distance[i]))
      throw Error("radius_enclosing_robot: ground-truth robot point " + std::to_string(i) +
                  " has no finite d(p)");
    largest = std::max(largest, distance[i]);
  }
  if (largest < 0.0f)
    throw Error("radius_enclosing_robot: no point is labelled robot (" +
                std::to_string(robot_label) + ") in the ground truth");
  return std::nextafter(largest, std::numeric_limits<float>::infinity());
}

}  // namespace plexus::segmenters
