// DH polylines against hand-computed joint positions, and the rigid fit of eq. 4 on exact and
// degenerate point sets (seed 001, eqs. 2–4).
#include "plexus/kinematics.hpp"

#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/types/robot.hpp"

namespace plexus {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A planar two-link arm: row 1 (a = 1) turned by q1, row 2 (a = 0.5) by q2.
DhChain planar_arm() {
  DhChain c;
  c.name = "planar";
  c.rows = {{0.0, 1.0, 0.0, 0.0}, {0.0, 0.5, 0.0, 0.0}};
  c.joints = {"q1", "q2"};
  return c;
}

TEST(DhPolyline, PlanarArmJointsAreWhereTrigonometrySaysTheyAre) {
  const ChainPolyline line = dh_polyline(planar_arm(), {kPi / 2, -kPi / 2});
  ASSERT_EQ(line.vertices.size(), 3u);
  EXPECT_TRUE(line.vertices[0].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_NEAR((line.vertices[1] - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((line.vertices[2] - Eigen::Vector3d(0.5, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((line.base_from_end.translation() - Eigen::Vector3d(0.5, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(line.link_movable, (std::vector<std::uint8_t>{1, 1}));
}

// A row with both d and a puts its frame origin off the line from the previous one: the
// corner after Tz(d) is a vertex, or the link is cut short.
TEST(DhPolyline, ARowWithDAndAInsertsItsCorner) {
  DhChain c;
  c.name = "shoulder";
  c.base_from_chain.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  c.rows = {{0.27, 0.069, -kPi / 2, 0.0}};
  c.joints = {"s0"};
  const ChainPolyline line = dh_polyline(c, {kPi / 2});
  ASSERT_EQ(line.vertices.size(), 3u);
  EXPECT_NEAR((line.vertices[1] - Eigen::Vector3d(0.1, 0.2, 0.57)).norm(), 0.0, 1e-12);
  // a along x rotated by θ = 90° about z: +y.
  EXPECT_NEAR((line.vertices[2] - Eigen::Vector3d(0.1, 0.269, 0.57)).norm(), 0.0, 1e-12);
  // Rx(-90°) turns z to +y, Rz(90°) then turns +y to -x: frame 1's z axis.
  const Eigen::Vector3d z1 = line.base_from_end.linear().col(2);
  EXPECT_NEAR((z1 - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12) << z1.transpose();
}

TEST(DhPolyline, ChainWithoutJointsIsFixedAndZeroLengthRowsAddNoVertex) {
  DhChain torso;
  torso.name = "torso";
  torso.rows = {{0.5, 0.0, 0.0, 0.0}, {0.0, 0.0, kPi / 2, 0.0}};
  torso.joints = {"", ""};
  const ChainPolyline line = dh_polyline(torso, {0.0, 0.0});
  ASSERT_EQ(line.vertices.size(), 2u);
  EXPECT_EQ(line.link_movable, (std::vector<std::uint8_t>{0}));
}

TEST(DhPolyline, MatchesTheProductOfRowTransforms) {
  DhChain c = planar_arm();
  c.rows = {{0.3, 0.1, -kPi / 2, 0.2}, {0.0, 0.0, kPi / 2, kPi / 2}, {0.36, 0.07, -kPi / 2, 0.0}};
  c.joints = {"a", "b", "c"};
  const std::vector<double> q = {0.4, -1.1, 2.0};
  Eigen::Isometry3d expected = c.base_from_chain;
  for (std::size_t i = 0; i < q.size(); ++i) expected = expected * dh_transform(c.rows[i], q[i]);
  const ChainPolyline line = dh_polyline(c, q);
  EXPECT_TRUE(line.base_from_end.isApprox(expected, 1e-12));
  EXPECT_NEAR((line.vertices.back() - expected.translation()).norm(), 0.0, 1e-12);
}

TEST(DhPolyline, WrongAngleCountOrNaNIsAnError) {
  EXPECT_NE(error_of([] { dh_polyline(planar_arm(), {0.0}); })
                .find("chain 'planar' has 2 DH rows but 1 joint angles"),
            std::string::npos);
  EXPECT_NE(error_of([] { dh_polyline(planar_arm(), {0.0, std::nan("")}); })
                .find("row 1 (joint 'q2') is not finite"),
            std::string::npos);
}

// Eq. 3 maps robot-frame points into the camera frame; an asymmetric T (rotation and
// translation on every axis) catches a fit returned the other way round.
TEST(RigidFit, RecoversAnAsymmetricTransformExactly) {
  Eigen::Isometry3d camera_from_robot = Eigen::Isometry3d::Identity();
  camera_from_robot.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  camera_from_robot.pretranslate(Eigen::Vector3d(0.4, -1.2, 2.5));
  const std::vector<Eigen::Vector3d> robot = {
      {0.5, 0.1, 0.2}, {0.7, -0.3, 0.4}, {0.2, 0.6, -0.1}, {0.9, 0.2, 0.8}};
  std::vector<Eigen::Vector3d> camera;
  for (const auto& p : robot) camera.push_back(camera_from_robot * p);
  const RigidFit fit = fit_rigid_transform(robot, camera);
  EXPECT_TRUE(fit.to_from_from.isApprox(camera_from_robot, 1e-9));
  EXPECT_LT(fit.rms, 1e-12);
  // Three non-collinear points suffice (eq. 4's inverse would need four non-coplanar).
  const RigidFit three = fit_rigid_transform({robot[0], robot[1], robot[2]},
                                             {camera[0], camera[1], camera[2]});
  EXPECT_TRUE(three.to_from_from.isApprox(camera_from_robot, 1e-9));
}

TEST(RigidFit, ReportsTheResidualOfNoisyPairs) {
  const std::vector<Eigen::Vector3d> from = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Eigen::Vector3d> to = from;
  to[3].z() += 0.01;  // one point 1 cm off
  const RigidFit fit = fit_rigid_transform(from, to);
  EXPECT_GT(fit.rms, 1e-3);
  EXPECT_LT(fit.rms, 0.01);
}

TEST(RigidFit, DegenerateSetsAreErrorsNamingTheProblem) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  const std::vector<Eigen::Vector3d> ok = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_NE(error_of([&] { fit_rigid_transform(line, ok); }).find("first points are collinear"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fit_rigid_transform(ok, line); }).find("second points are collinear"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fit_rigid_transform({ok[0], ok[1]}, {ok[0], ok[1]}); })
                .find("at least 3 point pairs, got 2"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fit_rigid_transform(ok, {ok[0], ok[1], ok[2]}); })
                .find("4 points against 3"),
            std::string::npos);
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(1, 2, 3));
  EXPECT_NE(error_of([&] { fit_rigid_transform(same, ok); }).find("all coincide"),
            std::string::npos);
}

TEST(RobotTypes, LookupsByNameAndCategoryNames) {
  JointState q;
  q.names = {"left_s0", "left_s1"};
  q.positions = {0.1, -0.4};
  EXPECT_EQ(q.position("left_s1"), -0.4);
  EXPECT_FALSE(q.position("right_s1").has_value());
  Skeleton s;
  s.chains.resize(2);
  s.chains[0].name = "left";
  s.chains[1].name = "right";
  s.chains[1].points.resize(3);
  EXPECT_EQ(s.chain("right"), &s.chains[1]);
  EXPECT_EQ(s.chain("torso"), nullptr);
  EXPECT_EQ(s.point_count(), 3u);
  EXPECT_STREQ(robot_category::name(robot_category::operated), "operated");
  EXPECT_STREQ(robot_category::name(99), "unknown");
}

}  // namespace
}  // namespace plexus
