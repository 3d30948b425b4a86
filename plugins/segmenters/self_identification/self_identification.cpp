// self_identification.cpp — eq. 9 / Alg. 2 per superpixel, then eqs. 11 and 12 on its mean.
#include "self_identification.hpp"

#include <cmath>
#include <string>

#include "plexus/error.hpp"

namespace plexus::segmenters {

namespace {
constexpr std::uint32_t kUnlabelled = robot_category::count;  // no superpixel has the point yet
}

std::uint32_t SelfIdentification::classify(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                           const std::vector<int>& superpixel,
                                           const std::vector<float>& distance) const {
  const float d_th = static_cast<float>(params_.d_th);
  // seed 001, eq. 9 and Alg. 2: one point nearer than d_TH to the skeleton makes it robot.
  for (const int i : superpixel)
    if (distance[static_cast<std::size_t>(i)] < d_th) return robot_category::robot;

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t finite = 0;
  for (const int i : superpixel) {
    const pcl::PointXYZ& p = cloud[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    sum += Eigen::Vector3d(p.x, p.y, p.z);
    ++finite;
  }
  if (finite == 0) return robot_category::other;
  const Eigen::Vector3f mean = (sum / static_cast<double>(finite)).cast<float>();

  // seed 001, eq. 11: the mean near either arm's end-effector X_n is the operated object.
  const float d_pd = static_cast<float>(params_.d_pd);
  if ((mean - left_.end_effector()).squaredNorm() < d_pd * d_pd ||
      (mean - right_.end_effector()).squaredNorm() < d_pd * d_pd)
    return robot_category::operated;

  // seed 001, eq. 12: d_l(mu) < d_obs over the x_k on each arm's movable links.
  const float d_obs = static_cast<float>(params_.d_obs);
  return obstacle_category(left_.within(mean, d_obs * d_obs), right_.within(mean, d_obs * d_obs));
}

SelfIdentificationCounts SelfIdentification::segment(
    const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<std::vector<int>>& superpixels,
    const std::vector<float>& distance, const Skeleton& skeleton,
    std::vector<std::uint32_t>& categories) {
  const std::size_t n = cloud.size();
  require_distance_per_point(n, distance.size());
  left_.refill(skeleton, kLeftArm);
  right_.refill(skeleton, kRightArm);

  categories.assign(n, kUnlabelled);
  SelfIdentificationCounts counts;
  for (std::size_t s = 0; s < superpixels.size(); ++s) {
    const std::vector<int>& superpixel = superpixels[s];
    for (const int i : superpixel) {
      if (i < 0 || static_cast<std::size_t>(i) >= n)
        throw Error("input 'clusters': superpixel " + std::to_string(s) + " holds index " +
                    std::to_string(i) + " but the ROI cloud has " + std::to_string(n) +
                    " points (were the superpixels made of another cloud?)");
    }
    if (superpixel.empty()) continue;
    const std::uint32_t category = classify(cloud, superpixel, distance);
    for (const int i : superpixel) {
      std::uint32_t& label = categories[static_cast<std::size_t>(i)];
      if (label != kUnlabelled)
        throw Error("input 'clusters': point " + std::to_string(i) +
                    " is in two superpixels (the second is " + std::to_string(s) +
                    "): superpixels must not overlap");
      label = category;
    }
    ++counts.superpixels[category];
  }
  for (std::uint32_t& label : categories) {
    if (label == kUnlabelled) {
      label = robot_category::other;
      ++counts.unclustered;
    }
    ++counts.points[label];
  }
  return counts;
}

}  // namespace plexus::segmenters
