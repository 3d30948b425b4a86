// self_identification.hpp — the robot, the operated object and each arm's obstacles among the
// superpixels of the ROI (seed 001, eq. 9 and Alg. 2, eqs. 11 and 12), without the framework.
//
//   plexus::segmenters::SelfIdentification selfid({0.05, 0.3, 0.3});   // d_th, d_pd, d_obs
//   std::vector<std::uint32_t> categories;
//   const auto counts = selfid.segment(roi.points, superpixels, d.values, skeleton, categories);
//   // categories[i]: plexus::robot_category of ROI point i
//
// A superpixel is robot when one of its points has d(p) < d_th (eq. 9); otherwise operated
// when its mean is nearer than d_pd to the end-effector X_n of either arm (eq. 11); otherwise
// an obstacle of each arm whose x_k on movable links are nearer than d_obs to its mean
// (eq. 12; both arms: obstacle_both); otherwise other. ROI points in no superpixel are other.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "../common/arm_reach.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::segmenters {

struct SelfIdentificationParams {
  double d_th = 0.05;   // m, eq. 9 (the seed's 50 mm, Remark 5)
  double d_pd = 0.3;    // m, eq. 11 (the seed's 300 mm)
  double d_obs = 0.3;   // m, eq. 12 (the seed's 300 mm)
};

struct SelfIdentificationCounts {
  std::array<std::size_t, robot_category::count> points{};       // per category
  std::array<std::size_t, robot_category::count> superpixels{};  // per category
  std::size_t unclustered = 0;  // ROI points in no superpixel (labelled other)
};

class SelfIdentification {
 public:
  explicit SelfIdentification(SelfIdentificationParams params) : params_(params) {}

  // Labels every point of `cloud` (the ROI) into `categories`, resized to cloud.size().
  // `distance`: d(p) of eq. 6 per point. Throws plexus::Error naming the input when distance
  // is not one value per point, a superpixel index is outside the cloud, a point is in two
  // superpixels, or the skeleton lacks an arm ('left', 'right') with movable links.
  SelfIdentificationCounts segment(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                   const std::vector<std::vector<int>>& superpixels,
                                   const std::vector<float>& distance, const Skeleton& skeleton,
                                   std::vector<std::uint32_t>& categories);

  const SelfIdentificationParams& params() const { return params_; }

 private:
  // The category of one superpixel, whose indices have been checked.
  std::uint32_t classify(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                         const std::vector<int>& superpixel,
                         const std::vector<float>& distance) const;

  SelfIdentificationParams params_;
  ArmReach left_, right_;  // buffers reused from frame to frame
};

}  // namespace plexus::segmenters
