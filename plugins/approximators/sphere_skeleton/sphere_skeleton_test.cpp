// sphere_skeleton_test.cpp — Alg. 3 and eq. 10 of seed 001 on hand-made robot points: the
// nearest centre over all chains, the largest distance, the T_k gate and the filter law over
// frames, and the errors for a changing skeleton or misaligned categories.
#include "sphere_skeleton.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "plexus/error.hpp"

namespace plexus::approximators {
namespace {

using Eigen::Vector3f;
namespace cat = plexus::robot_category;

// Chain "left": x_0 = (0,0,1) on fixed link 0, x_1 = (0.5,0,1) and x_2 = (1,0,1) on movable
// link 1. Chain "torso": one x_k at (0.5, 0.3, 1) on fixed link 0.
Skeleton skeleton() {
  Skeleton s;
  SkeletonChain left;
  left.name = "left";
  left.joints = {{0, 0, 1}, {0.25f, 0, 1}, {1, 0, 1}};
  left.link_movable = {0, 1};
  left.points = {{0, 0, 1}, {0.5f, 0, 1}, {1, 0, 1}};
  left.point_link = {0, 1, 1};
  SkeletonChain torso;
  torso.name = "torso";
  torso.joints = {{0.5f, 0.3f, 1}, {0.5f, 0.3f, 2}};
  torso.link_movable = {0};
  torso.points = {{0.5f, 0.3f, 1}};
  torso.point_link = {0};
  s.chains = {left, torso};
  s.frame_id = "camera";
  s.stamp = 1.5;
  return s;
}

struct Frame {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> categories;

  // `count` points in the plane z = 1 at `radius` around `centre`, the last one at `farthest`.
  void ring(const Vector3f& centre, std::size_t count, float radius, float farthest,
            std::uint32_t category = cat::robot) {
    for (std::size_t i = 0; i < count; ++i) {
      const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(count);
      const float r = i + 1 == count ? farthest : radius;
      cloud.push_back(pcl::PointXYZ(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a),
                                    centre.z()));
      categories.push_back(category);
    }
  }
};

SphereModel run(SphereSkeleton& model, const Frame& frame, const Skeleton& s = skeleton()) {
  SphereModel spheres;
  model.update(frame.cloud, frame.categories, s, spheres);
  return spheres;
}

TEST(SphereSkeleton, RadiiStartAtZeroAndFollowTheSkeleton) {
  SphereSkeleton model({0.8, 20});
  const SphereModel spheres = run(model, Frame{});
  ASSERT_EQ(spheres.chains.size(), 2u);
  const SphereChain& left = spheres.chains[0];
  EXPECT_EQ(left.name, "left");
  EXPECT_EQ(left.radii, (std::vector<float>{0, 0, 0}));
  EXPECT_EQ(left.centres[1], Vector3f(0.5f, 0, 1));
  EXPECT_EQ(left.link, (std::vector<std::uint32_t>{0, 1, 1}));
  EXPECT_EQ(left.movable, (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_EQ(spheres.chains[1].name, "torso");
  EXPECT_EQ(spheres.frame_id, "camera");
  EXPECT_EQ(spheres.stamp, 1.5);
}

TEST(SphereSkeleton, RawRadiusIsTheFarthestPointOfTheNearestCentre) {  // Alg. 3
  SphereSkeleton model({0.0, 1});  // k_fr = 0: r* = r_k
  Frame frame;
  frame.ring({0.5f, 0, 1}, 30, 0.05f, 0.12f);   // X_1, farthest at 0.12
  frame.ring({0.5f, 0.3f, 1}, 10, 0.08f, 0.08f);  // nearer the torso's centre than left's x_1
  frame.ring({1, 0, 1}, 10, 0.1f, 0.1f, cat::obstacle_left);  // not robot: ignored
  const SphereModel spheres = run(model, frame);
  EXPECT_EQ(spheres.chains[0].support, (std::vector<std::uint32_t>{0, 30, 0}));
  EXPECT_NEAR(spheres.chains[0].radii[1], 0.12f, 1e-6);
  EXPECT_EQ(spheres.chains[0].radii[2], 0.0f);
  EXPECT_EQ(spheres.chains[1].support, std::vector<std::uint32_t>{10});
  EXPECT_NEAR(spheres.chains[1].radii[0], 0.08f, 1e-6);
  EXPECT_EQ(model.robot_points(), 40u);
}

TEST(SphereSkeleton, GateAndFilterLawOverThreeFrames) {  // eq. 10, T_k
  SphereSkeleton model({0.5, 20});
  Frame first;
  first.ring({0, 0, 1}, 20, 0.1f, 0.1f);  // |X_0| = T_k: updated, r* = 0.5 * 0 + 0.5 * 0.1
  EXPECT_NEAR(run(model, first).chains[0].radii[0], 0.05f, 1e-6);
  EXPECT_EQ(model.updated(), 1u);

  Frame second;
  second.ring({0, 0, 1}, 19, 0.2f, 0.2f);  // one short of T_k: r* inherited
  const SphereModel skipped = run(model, second);
  EXPECT_NEAR(skipped.chains[0].radii[0], 0.05f, 1e-6);
  EXPECT_EQ(skipped.chains[0].support[0], 19u);
  EXPECT_EQ(model.updated(), 0u);

  Frame third;
  third.ring({0, 0, 1}, 25, 0.1f, 0.2f);  // r = 0.2: r* = 0.5 * 0.05 + 0.5 * 0.2
  EXPECT_NEAR(run(model, third).chains[0].radii[0], 0.125f, 1e-6);
}

TEST(SphereSkeleton, RefusesASkeletonThatChangesDuringTheRun) {
  SphereSkeleton model({0.8, 20});
  run(model, Frame{});
  Skeleton longer = skeleton();
  longer.chains[0].points.push_back({1.5f, 0, 1});
  longer.chains[0].point_link.push_back(1);
  try {
    run(model, Frame{}, longer);
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'left' has 4 interpolation points but had 3"),
              std::string::npos)
        << e.what();
  }
  Skeleton renamed = skeleton();
  renamed.chains[1].name = "head";
  EXPECT_THROW(run(model, Frame{}, renamed), plexus::Error);
  Skeleton fewer = skeleton();
  fewer.chains.pop_back();
  EXPECT_THROW(run(model, Frame{}, fewer), plexus::Error);
}

// skeleton_roi's nearest x_k (eq. 6's argmin over the same x_k) gives the same model as
// Alg. 3's own search, frame after frame; a misaligned or out-of-range one is refused.
TEST(SphereSkeleton, AGivenNearestCentreGivesTheSameModel) {
  Frame frame;
  frame.ring({0, 0, 1}, 25, 0.08f, 0.1f);
  frame.ring({0.5f, 0, 1}, 30, 0.06f, 0.07f);
  frame.ring({0.5f, 0.3f, 1}, 22, 0.05f, 0.05f);
  frame.ring({1, 0, 1}, 10, 0.05f, 0.05f, cat::other);
  const Skeleton s = skeleton();
  std::vector<Vector3f> x;
  for (const auto& chain : s.chains) x.insert(x.end(), chain.points.begin(), chain.points.end());
  std::vector<std::uint32_t> nearest;
  for (const auto& p : frame.cloud) {
    std::uint32_t best = 0;
    for (std::uint32_t k = 1; k < x.size(); ++k)
      if ((p.getVector3fMap() - x[k]).squaredNorm() < (p.getVector3fMap() - x[best]).squaredNorm())
        best = k;
    nearest.push_back(best);
  }
  SphereSkeleton searched(SphereSkeletonParams{}), given(SphereSkeletonParams{});
  for (int f = 0; f < 3; ++f) {
    SphereModel a, b;
    searched.update(frame.cloud, frame.categories, s, a);
    given.update(frame.cloud, frame.categories, s, b, &nearest);
    ASSERT_EQ(a.chains.size(), b.chains.size());
    for (std::size_t c = 0; c < a.chains.size(); ++c) {
      EXPECT_EQ(a.chains[c].radii, b.chains[c].radii) << "frame " << f << " chain " << c;
      EXPECT_EQ(a.chains[c].support, b.chains[c].support) << "frame " << f << " chain " << c;
    }
    EXPECT_EQ(searched.robot_points(), given.robot_points());
  }
  std::vector<std::uint32_t> short_nearest(3, 0), beyond(frame.cloud.size(), 9);
  SphereModel out;
  EXPECT_THROW(given.update(frame.cloud, frame.categories, s, out, &short_nearest), plexus::Error);
  EXPECT_THROW(given.update(frame.cloud, frame.categories, s, out, &beyond), plexus::Error);
}

TEST(SphereSkeleton, RefusesMisalignedCategories) {
  SphereSkeleton model({0.8, 20});
  Frame frame;
  frame.ring({0, 0, 1}, 5, 0.1f, 0.1f);
  frame.categories.pop_back();
  try {
    run(model, frame);
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'categories' has 4 labels but input 'cloud' has 5"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plexus::approximators
