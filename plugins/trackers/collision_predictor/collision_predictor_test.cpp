// collision_predictor_test.cpp — seed 001's collision points (3.5), eq. 13's filter and
// eq. 16's velocity on hand-made spheres and obstacle points.
#include "collision_predictor.hpp"

#include <gtest/gtest.h>

#include "plexus/error.hpp"

namespace plexus::trackers {
namespace {

using Eigen::Vector3f;
namespace cat = plexus::robot_category;

constexpr float kTol = 1e-5f;

// Left: sphere 0 at the origin (r 0.3, fixed link: never measured), sphere 1 at (1,0,0) r 0.1
// and sphere 2 at (2,0,0) r 0.5 (movable). Right: one movable sphere at (0,5,0), r 0.1.
SphereModel model() {
  SphereModel m;
  SphereChain left;
  left.name = "left";
  left.centres = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  left.radii = {0.3f, 0.1f, 0.5f};
  left.link = {0, 1, 1};
  left.movable = {0, 1, 1};
  left.support = {0, 0, 0};
  SphereChain right;
  right.name = "right";
  right.centres = {{0, 5, 0}};
  right.radii = {0.1f};
  right.link = {0};
  right.movable = {1};
  right.support = {0};
  m.chains = {left, right};
  m.frame_id = "camera";
  m.stamp = 3.0;
  return m;
}

struct Frame {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> categories;
  void add(const Vector3f& p, std::uint32_t category) {
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    categories.push_back(category);
  }
};

CollisionPoints predict(CollisionPredictor& predictor, const Frame& frame,
                        const SphereModel& spheres = model()) {
  CollisionPoints out;
  predictor.predict(frame.cloud, frame.categories, spheres, out);
  return out;
}

const CollisionParams kParams{0.5, 0.25, 0.05, 0.3};

TEST(AvoidanceVelocity, ThreeRegimesOfEq16) {
  const Vector3f u(0, 0, 1);
  EXPECT_EQ(avoidance_velocity(0.3f, u, kParams), Vector3f::Zero());    // d > d_o
  EXPECT_EQ(avoidance_velocity(0.25f, u, kParams), Vector3f::Zero());   // d = d_o
  // d = 0.15, halfway between d_c and d_o: half of v_max.
  EXPECT_NEAR(avoidance_velocity(0.15f, u, kParams).z(), 0.15f, kTol);
  EXPECT_NEAR(avoidance_velocity(0.2f, u, kParams).z(), 0.3f * 0.05f / 0.2f, kTol);
  EXPECT_NEAR(avoidance_velocity(0.05f, u, kParams).z(), 0.3f, kTol);   // d = d_c: full speed
  EXPECT_NEAR(avoidance_velocity(0.01f, u, kParams).z(), 0.3f, kTol);
  EXPECT_NEAR(avoidance_velocity(-0.04f, u, kParams).z(), 0.3f, kTol);  // inside a sphere
  EXPECT_EQ(avoidance_velocity(-0.04f, u, kParams).head<2>(), Eigen::Vector2f::Zero());
}

TEST(CollisionParams, DcMustBeBelowDo) {
  EXPECT_THROW(CollisionPredictor({0.5, 0.1, 0.1, 0.3}), plexus::ParamError);
  EXPECT_THROW(check_collision_params({0.5, 0.1, 0.2, 0.3}), plexus::ParamError);
  EXPECT_NO_THROW(check_collision_params(kParams));
}

TEST(CollisionPredictor, PairWithTheSmallestClearanceOnMovableSpheres) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  // 0.45 m from sphere 1's centre (clearance 0.35), 0.55 m from sphere 2's (clearance 0.05).
  frame.add({1.45f, 0, 0}, cat::obstacle_left);
  frame.add({0, 0.35f, 0}, cat::obstacle_left);    // 0.05 from the fixed sphere 0: ignored
  frame.add({2, 0.58f, 0}, cat::obstacle_right);   // nearer, but the right arm's
  frame.add({2, 0.59f, 0}, cat::other);
  const CollisionPoints out = predict(predictor, frame);
  ASSERT_EQ(out.arms.size(), 2u);
  EXPECT_EQ(out.arms[0].chain, "left");
  ASSERT_TRUE(out.arms[0].nearest);
  const CollisionPoint& cp = *out.arms[0].nearest;
  EXPECT_EQ(cp.sphere, 2u);
  EXPECT_NEAR(cp.distance, 0.05f, kTol);
  EXPECT_EQ(cp.p_co, Vector3f(1.45f, 0, 0));
  // p_cr: on sphere 2's surface, facing p_co.
  EXPECT_NEAR((cp.p_cr - Vector3f(2, 0, 0)).norm(), 0.5f, kTol);
  EXPECT_TRUE(cp.p_cr.isApprox(Vector3f(1.5f, 0, 0), kTol));
  EXPECT_EQ(out.frame_id, "camera");
  EXPECT_EQ(out.stamp, 3.0);
  // The right arm: its obstacle point is 5 m away from its sphere, but it is the nearest.
  ASSERT_TRUE(out.arms[1].nearest);
  EXPECT_NEAR(out.arms[1].nearest->distance, (Vector3f(2, 0.58f, 0) - Vector3f(0, 5, 0)).norm() - 0.1f,
              kTol);
}

TEST(CollisionPredictor, PCrIsOnTheSurfaceInAnyDirection) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  frame.add({0.8f, 0.2f, -0.1f}, cat::obstacle_left);
  const CollisionPoint cp = *predict(predictor, frame).arms[0].nearest;
  ASSERT_EQ(cp.sphere, 1u);
  const Vector3f centre(1, 0, 0);
  EXPECT_NEAR((cp.p_cr - centre).norm(), 0.1f, kTol);
  EXPECT_NEAR((cp.p_co - cp.p_cr).norm(), cp.distance, kTol);  // p_cr lies on x_k -> p_co
  EXPECT_NEAR((cp.p_co - centre).norm() - 0.1f, cp.distance, kTol);
}

TEST(CollisionPredictor, ObstaclesOfBothArmsCountForEach) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  frame.add({1, 0.3f, 0}, cat::obstacle_both);
  const CollisionPoints out = predict(predictor, frame);
  ASSERT_TRUE(out.arms[0].nearest);
  ASSERT_TRUE(out.arms[1].nearest);
  EXPECT_NEAR(out.arms[0].nearest->distance, 0.2f, kTol);
  EXPECT_NEAR(out.arms[1].nearest->distance, (Vector3f(1, 0.3f, 0) - Vector3f(0, 5, 0)).norm() - 0.1f,
              kTol);
}

TEST(CollisionPredictor, NoObstacleMeansNone) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  frame.add({1, 0.3f, 0}, cat::robot);
  frame.add({1, 0.3f, 0}, cat::operated);
  const CollisionPoints out = predict(predictor, frame);
  EXPECT_FALSE(out.arms[0].nearest);
  EXPECT_FALSE(out.arms[1].nearest);
}

TEST(CollisionPredictor, Eq13FiltersThePointAndRestartsAfterAGap) {
  CollisionPredictor predictor(kParams);  // k_fo = 0.5
  Frame first, second, empty, fourth;
  first.add({1, 0.4f, 0}, cat::obstacle_left);
  second.add({1, 0.2f, 0}, cat::obstacle_left);
  fourth.add({1, 0.3f, 0}, cat::obstacle_left);
  EXPECT_TRUE(predict(predictor, first).arms[0].nearest->p_co_filtered.isApprox(
      Vector3f(1, 0.4f, 0)));  // first frame: p*_co = p_co
  const CollisionPoint cp = *predict(predictor, second).arms[0].nearest;
  EXPECT_TRUE(cp.p_co_filtered.isApprox(Vector3f(1, 0.3f, 0), kTol));  // 0.5 * 0.4 + 0.5 * 0.2
  EXPECT_NEAR(cp.distance, 0.1f, kTol);  // the raw pair's clearance
  // The velocity is the filtered point's: clearance 0.2 -> (0.25 - 0.2) / 0.2 * 0.3, along -y.
  EXPECT_TRUE(cp.velocity.isApprox(Vector3f(0, -0.075f, 0), kTol)) << cp.velocity.transpose();
  EXPECT_FALSE(predict(predictor, empty).arms[0].nearest);
  EXPECT_TRUE(predict(predictor, fourth).arms[0].nearest->p_co_filtered.isApprox(
      Vector3f(1, 0.3f, 0)));  // restarted, not blended with frame 2
}

TEST(CollisionPredictor, APointInsideASphereIsFullSpeedAway) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  frame.add({2, 0, 0.3f}, cat::obstacle_left);  // inside sphere 2 (r 0.5)
  const CollisionPoint cp = *predict(predictor, frame).arms[0].nearest;
  EXPECT_NEAR(cp.distance, -0.2f, kTol);
  EXPECT_TRUE(cp.p_cr.isApprox(Vector3f(2, 0, 0.5f), kTol));
  EXPECT_TRUE(cp.velocity.isApprox(Vector3f(0, 0, -0.3f), kTol)) << cp.velocity.transpose();
}

TEST(CollisionPredictor, ManyPointsFindTheSameAsOne) {  // the blocked loop and its tail
  CollisionPredictor predictor(kParams);
  Frame frame;
  for (int i = 0; i < 37; ++i) frame.add({1, 0.5f + 0.01f * static_cast<float>(i), 0},
                                         cat::obstacle_left);
  frame.add({1, 0.15f, 0}, cat::obstacle_left);  // the 38th, in the last partial block
  EXPECT_NEAR(predict(predictor, frame).arms[0].nearest->distance, 0.05f, kTol);
}

TEST(CollisionPredictor, RefusesMisalignedCategoriesAndIncompleteModels) {
  CollisionPredictor predictor(kParams);
  Frame frame;
  frame.add({1, 0.3f, 0}, cat::obstacle_left);
  frame.categories.push_back(cat::other);
  EXPECT_THROW(predict(predictor, frame), plexus::Error);
  frame.categories.pop_back();
  SphereModel one_arm = model();
  one_arm.chains.pop_back();
  try {
    predict(predictor, frame, one_arm);
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no chain 'right'"), std::string::npos) << e.what();
  }
  SphereModel rigid = model();
  rigid.chains[0].movable = {0, 0, 0};
  EXPECT_THROW(predict(predictor, frame, rigid), plexus::Error);
}

}  // namespace
}  // namespace plexus::trackers
