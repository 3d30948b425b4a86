// fixed_radius_robot_test.cpp — seed 001's previous method on hand-made points around a
// hand-made two-arm skeleton, and the seed's rule for its radius.
#include "fixed_radius_robot.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "../common/test_arms.hpp"
#include "plexus/error.hpp"

namespace plexus::segmenters {
namespace {

using Eigen::Vector3f;
namespace cat = plexus::robot_category;

// Arms along +x at y = ±0.2, z = 1: x_0 on a fixed link, x_1..x_5 (0.1 m apart) on a movable
// one; X_n = x_5 = (0.5, ±0.2, 1).
Skeleton two_arms() { return straight_arms(0.2f, 1.0f, 6, 0.1f, true); }

std::vector<std::uint32_t> segment(const std::vector<Vector3f>& points,
                                   const std::vector<float>& distance, FixedRadiusParams params) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const Vector3f& p : points) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  FixedRadiusRobot previous(params);
  std::vector<std::uint32_t> categories;
  previous.segment(cloud, distance, two_arms(), categories);
  return categories;
}

TEST(FixedRadiusRobot, InsideTheRadiusIsRobotOutsideAnObstacleOfTheNearArms) {
  const std::vector<Vector3f> points = {
      {0.3f, 0.25f, 1},    // d = 0.05 < radius: robot
      {0.3f, 0.28f, 1},    // d = 0.08 = radius: not robot (strict), 0.08 from the left links
      {0.1f, -0.45f, 1},   // 0.25 m from the right x_1 only
      {0.1f, 0.0f, 1},     // 0.2 m from both x_1
      {-0.25f, 0.2f, 1},   // 0.25 m from the left x_0 (fixed link), 0.35 m from x_1
      {0.5f, 0.25f, 1},    // beside the end-effector: with no d_pd, an obstacle
  };
  const std::vector<float> d = {0.05f, 0.08f, 0.25f, 0.2f, 0.25f, 0.1f};
  EXPECT_EQ(segment(points, d, {0.08, 0.3, std::nullopt}),
            (std::vector<std::uint32_t>{cat::robot, cat::obstacle_left, cat::obstacle_right,
                                        cat::obstacle_both, cat::other, cat::obstacle_left}));
}

TEST(FixedRadiusRobot, OperatedObjectOnlyWithDpd) {
  const std::vector<Vector3f> points = {{0.5f, 0.3f, 1}, {0.1f, 0.45f, 1}};
  const std::vector<float> d = {0.1f, 0.25f};
  EXPECT_EQ(segment(points, d, {0.05, 0.3, 0.3}),
            (std::vector<std::uint32_t>{cat::operated, cat::obstacle_left}));
  EXPECT_EQ(segment(points, d, {0.05, 0.3, std::nullopt}),
            (std::vector<std::uint32_t>{cat::obstacle_left, cat::obstacle_left}));
}

TEST(FixedRadiusRobot, LargerDobsMakesEveryPointOutsideTheRadiusAnObstacle) {
  const std::vector<Vector3f> points = {{0.2f, 0.9f, 1}};  // 0.7 m from the left links
  EXPECT_EQ(segment(points, {0.7f}, {0.05, 0.3, std::nullopt}),
            std::vector<std::uint32_t>{cat::other});
  EXPECT_EQ(segment(points, {0.7f}, {0.05, 0.8, std::nullopt}),
            std::vector<std::uint32_t>{cat::obstacle_left});
}

TEST(FixedRadiusRobot, RefusesAMisalignedDistance) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0, 0, 0));
  FixedRadiusRobot previous({0.05, 0.3, std::nullopt});
  std::vector<std::uint32_t> categories;
  try {
    previous.segment(cloud, {}, two_arms(), categories);
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'distance' has 0 values"), std::string::npos);
  }
}

TEST(FixedRadiusRobot, RadiusRuleLeavesNoRobotPointOutside) {  // seed 001, section 5
  const std::vector<float> d = {0.01f, 0.093f, 0.2f, 0.04f};
  const std::vector<std::uint32_t> truth = {cat::robot, cat::robot, cat::obstacle_left,
                                            cat::robot};
  const float radius = radius_enclosing_robot(d, truth);
  EXPECT_GT(radius, 0.093f);  // the bulkiest robot point is inside (d(p) < radius) ...
  EXPECT_EQ(std::nextafter(radius, 0.0f), 0.093f);  // ... and no smaller radius keeps it
  // Applied with that radius, no ground-truth robot point is labelled otherwise.
  const std::vector<Vector3f> points = {{0.3f, 0.21f, 1}, {0.3f, 0.293f, 1}, {0.3f, 0.4f, 1},
                                        {0.3f, 0.24f, 1}};
  const auto labels = segment(points, d, {radius, 0.3, std::nullopt});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] == cat::robot) {
      EXPECT_EQ(labels[i], cat::robot) << i;
    }
  }
  EXPECT_EQ(labels[2], cat::obstacle_left);
}

TEST(FixedRadiusRobot, RadiusRuleRefusesASceneWithoutRobotOrMisaligned) {
  EXPECT_THROW(radius_enclosing_robot({0.1f}, {cat::other}), plexus::Error);
  EXPECT_THROW(radius_enclosing_robot({0.1f, 0.2f}, {cat::robot}), plexus::Error);
  EXPECT_THROW(radius_enclosing_robot({NAN}, {cat::robot}), plexus::Error);
}

}  // namespace
}  // namespace plexus::segmenters
