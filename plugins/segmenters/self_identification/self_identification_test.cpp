// self_identification_test.cpp — eqs. 9, 11 and 12 of seed 001 on hand-made superpixels around
// a hand-made two-arm skeleton, and the errors for inputs that do not fit together.
#include "self_identification.hpp"

#include <gtest/gtest.h>

#include "../common/test_arms.hpp"
#include "plexus/error.hpp"

namespace plexus::segmenters {
namespace {

using Eigen::Vector3f;
namespace cat = plexus::robot_category;

// Arms 0.4 m apart at y = ±0.2, z = 1: x_0 on a fixed link, x_1..x_5 (0.1 m apart) on a
// movable one; end-effectors X_n = x_5 = (0.5, ±0.2, 1).
Skeleton two_arms() { return straight_arms(0.2f, 1.0f, 6, 0.1f, true); }

struct Scene {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<float> distance;
  std::vector<std::vector<int>> superpixels;

  // A superpixel of these points, each with d(p) = 1 m unless given.
  void superpixel(const std::vector<Vector3f>& points, const std::vector<float>& d = {}) {
    std::vector<int> indices;
    for (std::size_t i = 0; i < points.size(); ++i) {
      indices.push_back(static_cast<int>(cloud.size()));
      cloud.push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
      distance.push_back(d.empty() ? 1.0f : d[i]);
    }
    superpixels.push_back(indices);
  }

  std::vector<std::uint32_t> segment(SelfIdentificationCounts* counts = nullptr) {
    SelfIdentification selfid(SelfIdentificationParams{});
    std::vector<std::uint32_t> categories;
    const auto c = selfid.segment(cloud, superpixels, distance, two_arms(), categories);
    if (counts != nullptr) *counts = c;
    return categories;
  }
};

std::string error_of(Scene& scene, const Skeleton& skeleton = two_arms()) {
  SelfIdentification selfid(SelfIdentificationParams{});
  std::vector<std::uint32_t> categories;
  try {
    selfid.segment(scene.cloud, scene.superpixels, scene.distance, skeleton, categories);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SelfIdentification, OneNearPointMakesTheWholeSuperpixelRobot) {  // eq. 9, Alg. 2
  Scene scene;
  // Far-away points (would be other) but one has d(p) = 0.04 < d_th.
  scene.superpixel({{3, 3, 3}, {3.1f, 3, 3}, {3.2f, 3, 3}}, {0.2f, 0.04f, 0.3f});
  // The same at d(p) = d_th exactly: not robot (eq. 9 is strict).
  scene.superpixel({{3, 3, 4}, {3.1f, 3, 4}}, {0.05f, 0.2f});
  SelfIdentificationCounts counts;
  const auto c = scene.segment(&counts);
  EXPECT_EQ(c, (std::vector<std::uint32_t>{cat::robot, cat::robot, cat::robot, cat::other,
                                            cat::other}));
  EXPECT_EQ(counts.points[cat::robot], 3u);
  EXPECT_EQ(counts.superpixels[cat::robot], 1u);
  EXPECT_EQ(counts.points[cat::other], 2u);
}

TEST(SelfIdentification, OperatedObjectIsDecidedByTheMeanAtDpd) {  // eq. 11
  Scene scene;
  scene.superpixel({{0.799f, 0.2f, 1}});  // 0.299 m beyond the left end-effector
  scene.superpixel({{0.801f, 0.2f, 1}});  // 0.301 m: neither operated nor near a movable x_k
  // Points 0.1 and 0.45 m beyond the right end-effector: mean 0.275 m away.
  scene.superpixel({{0.6f, -0.2f, 1}, {0.95f, -0.2f, 1}});
  // Within d_obs of the movable links and within d_pd of X_n: operated wins (P_d ⊂ P_SUR − ...).
  scene.superpixel({{0.5f, 0.3f, 1}});
  EXPECT_EQ(scene.segment(), (std::vector<std::uint32_t>{cat::operated, cat::other, cat::operated,
                                                          cat::operated, cat::operated}));
}

TEST(SelfIdentification, ObstaclesPerArmAndOfBothArms) {  // eq. 12
  Scene scene;
  scene.superpixel({{0.1f, 0.45f, 1}});    // 0.25 m from the left x_1, 0.65 m from the right
  scene.superpixel({{0.1f, -0.45f, 1}});   // the mirror: right only
  scene.superpixel({{0.1f, 0.0f, 1}});     // 0.2 m from both x_1
  scene.superpixel({{-0.25f, 0.2f, 1}});   // 0.25 m from the left x_0 (fixed link), 0.35 m from x_1
  scene.superpixel({{0.2f, 0.9f, 1}});     // 0.7 m from everything
  SelfIdentificationCounts counts;
  EXPECT_EQ(scene.segment(&counts),
            (std::vector<std::uint32_t>{cat::obstacle_left, cat::obstacle_right,
                                        cat::obstacle_both, cat::other, cat::other}));
  EXPECT_EQ(counts.superpixels[cat::obstacle_both], 1u);
}

TEST(SelfIdentification, ObstacleDistanceIsOfTheMean) {  // eq. 12 on mu, not on the points
  Scene scene;
  // One point 0.25 m from the left x_1, the other 0.55 m: the mean is 0.4 m away.
  scene.superpixel({{0.1f, 0.45f, 1}, {0.1f, 0.75f, 1}});
  EXPECT_EQ(scene.segment(), (std::vector<std::uint32_t>{cat::other, cat::other}));
}

TEST(SelfIdentification, PointsInNoSuperpixelAreOther) {
  Scene scene;
  scene.superpixel({{0.1f, 0.45f, 1}});
  scene.cloud.push_back(pcl::PointXYZ(0.1f, 0.2f, 1));  // on the arm, but in no superpixel
  scene.distance.push_back(0.0f);
  SelfIdentificationCounts counts;
  EXPECT_EQ(scene.segment(&counts), (std::vector<std::uint32_t>{cat::obstacle_left, cat::other}));
  EXPECT_EQ(counts.unclustered, 1u);
}

TEST(SelfIdentification, RefusesAnIndexOutsideTheCloud) {
  Scene scene;
  scene.superpixel({{0, 0, 0}});
  scene.superpixels.push_back({0, 7});
  const std::string e = error_of(scene);
  EXPECT_NE(e.find("superpixel 1 holds index 7"), std::string::npos) << e;
  scene.superpixels.back() = {-1};
  EXPECT_NE(error_of(scene).find("index -1"), std::string::npos);
}

TEST(SelfIdentification, RefusesOverlappingSuperpixels) {
  Scene scene;
  scene.superpixel({{0, 0, 0}, {0, 0, 0.1f}});
  scene.superpixels.push_back({1});
  EXPECT_NE(error_of(scene).find("point 1 is in two superpixels"), std::string::npos);
}

TEST(SelfIdentification, RefusesADistancePerPointOfAnotherCloud) {
  Scene scene;
  scene.superpixel({{0, 0, 0}, {0, 0, 0.1f}});
  scene.distance.pop_back();
  const std::string e = error_of(scene);
  EXPECT_NE(e.find("'distance' has 1 values but input 'cloud' has 2"), std::string::npos) << e;
}

TEST(SelfIdentification, RefusesASkeletonWithoutBothArms) {
  Scene scene;
  scene.superpixel({{0, 0, 0}});
  Skeleton one_arm = two_arms();
  one_arm.chains.pop_back();
  EXPECT_NE(error_of(scene, one_arm).find("no chain 'right'"), std::string::npos);
  Skeleton rigid = two_arms();
  rigid.chains[0].link_movable = {0, 0};
  EXPECT_NE(error_of(scene, rigid).find("'left' has no interpolation point on a movable link"),
            std::string::npos);
}

}  // namespace
}  // namespace plexus::segmenters
