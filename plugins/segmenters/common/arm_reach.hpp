// arm_reach.hpp — what the robot segmenters of this folder (self_identification,
// fixed_radius_robot) share, header-only: the interpolation points x_k on an arm's movable
// links, the test "nearer than a reach to them" (seed 001, eq. 12's d_l), the obstacle category
// from the two arms' tests, and the input checks of the ROI cloud and its d(p).
//
//   ArmReach left = ArmReach::of(skeleton, "left");
//   const bool near = left.within(p, d_obs * d_obs);                  // d_l(p) < d_obs
//   labels[i] = obstacle_category(near, right.within(p, d_obs * d_obs));
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plexus/error.hpp"
#include "plexus/frame_check.hpp"
#include "plexus/results.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::segmenters {

// The movable chains: the arms, whose end-effectors eq. 11 uses and whose movable links eq. 12
// measures obstacles to. The pipeline's skeleton names them so (docs: the Baxter plan).
inline constexpr const char* kLeftArm = "left";
inline constexpr const char* kRightArm = "right";

// The x_k of one arm that lie on its movable links, coordinates apart (a tight float loop),
// with the box around them for an early rejection, and the arm's end-effector X_n.
class ArmReach {
 public:
  // Throws plexus::Error when `skeleton` has no chain `name` or that chain has no x_k on a
  // movable link.
  static ArmReach of(const Skeleton& skeleton, const char* name) {
    ArmReach arm;
    arm.refill(skeleton, name);
    return arm;
  }

  // As of(), reusing this object's buffers.
  void refill(const Skeleton& skeleton, const char* name) {
    const SkeletonChain* chain = skeleton.chain(name);
    if (chain == nullptr)
      throw Error(std::string("the skeleton has no chain '") + name +
                  "' (the arms must be called 'left' and 'right')");
    if (chain->point_link.size() != chain->points.size())
      throw Error(std::string("skeleton chain '") + name + "' has " +
                  std::to_string(chain->points.size()) + " points x_k but " +
                  std::to_string(chain->point_link.size()) + " point_link entries");
    x_.clear();
    y_.clear();
    z_.clear();
    lo_.setConstant(std::numeric_limits<float>::infinity());
    hi_.setConstant(-std::numeric_limits<float>::infinity());
    for (std::size_t k = 0; k < chain->points.size(); ++k) {
      if (!chain->movable(chain->point_link[k])) continue;
      const Eigen::Vector3f& x = chain->points[k];
      x_.push_back(x.x());
      y_.push_back(x.y());
      z_.push_back(x.z());
      lo_ = lo_.cwiseMin(x);
      hi_ = hi_.cwiseMax(x);
    }
    if (x_.empty())
      throw Error(std::string("skeleton chain '") + name +
                  "' has no interpolation point on a movable link: it cannot be an arm");
    end_effector_ = chain->end_effector;
  }

  // Whether some x_k is nearer to p than sqrt(reach_squared), strictly.
  bool within(const Eigen::Vector3f& p, float reach_squared) const {
    const float reach = std::sqrt(reach_squared);
    if ((p.array() < lo_.array() - reach).any() || (p.array() > hi_.array() + reach).any())
      return false;
    const std::size_t n = x_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const float dx = x_[k] - p.x(), dy = y_[k] - p.y(), dz = z_[k] - p.z();
      if (dx * dx + dy * dy + dz * dz < reach_squared) return true;
    }
    return false;
  }

  const Eigen::Vector3f& end_effector() const { return end_effector_; }
  std::size_t size() const { return x_.size(); }

 private:
  std::vector<float> x_, y_, z_;
  Eigen::Vector3f lo_ = Eigen::Vector3f::Zero(), hi_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f end_effector_ = Eigen::Vector3f::Zero();
};

// obstacle_left, obstacle_right or obstacle_both by which arms the point (or superpixel mean)
// is near (eq. 12); other when neither.
inline std::uint32_t obstacle_category(bool near_left, bool near_right) {
  if (near_left && near_right) return robot_category::obstacle_both;
  if (near_left) return robot_category::obstacle_left;
  if (near_right) return robot_category::obstacle_right;
  return robot_category::other;
}

// Throws plexus::Error when d(p) is not one value per ROI point.
inline void require_distance_per_point(std::size_t cloud_points, std::size_t distances) {
  if (cloud_points != distances)
    throw Error("input 'distance' has " + std::to_string(distances) + " values but input "
                "'cloud' has " + std::to_string(cloud_points) +
                " points: d(p) must be aligned with the ROI cloud (both from skeleton_roi)");
}

// Records each category's point count of this frame as the series `<category>_points`.
inline void record_category_points(
    plexus::Results& results, const std::array<std::size_t, robot_category::count>& points) {
  static const std::array<std::string, robot_category::count> names = [] {
    std::array<std::string, robot_category::count> n;
    for (std::uint32_t c = 0; c < robot_category::count; ++c)
      n[c] = std::string(robot_category::name(c)) + "_points";
    return n;
  }();
  for (std::uint32_t c = robot_category::robot; c < robot_category::count; ++c)
    results.record(names[c], static_cast<double>(points[c]));
}

}  // namespace plexus::segmenters
