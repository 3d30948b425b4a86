// navigation_eval_test.cpp — interpolated truth, SE(2) alignment and RMSE by hand, and the
// stage's summaries on a made-up run.
#include <cmath>

#include <gtest/gtest.h>

#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "trajectory_error.hpp"

namespace plexus::sinks {
namespace {

TEST(PlanarTrajectory, InterpolatesAndScores) {
  PlanarTrajectory t;
  t.add(0.0, 0.0, 0.0, 0.0);
  t.add(1.0, 1.0, 0.0, M_PI / 2);
  const auto e = t.error_of(0.5, 0.5, 0.3, M_PI / 4 + 0.1);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->planar, 0.3, 1e-12);
  EXPECT_NEAR(e->yaw, 0.1, 1e-12);
  EXPECT_FALSE(t.error_of(1.5, 0, 0, 0));  // past the truth
  EXPECT_NEAR(t.length(), 1.0, 1e-12);
  // Yaw across ±pi takes the shorter arc: halfway between 170° and -170° is 180°.
  PlanarTrajectory w;
  w.add(0.0, 0, 0, 170 * M_PI / 180);
  w.add(1.0, 0, 0, -170 * M_PI / 180);
  EXPECT_NEAR(w.error_of(0.5, 0, 0, M_PI)->yaw, 0.0, 1e-12);
  EXPECT_THROW(w.add(1.0, 0, 0, 0), plexus::Error);
}

TEST(PlanarTrajectory, AlignsAStreamByItsFirstSample) {
  // The odometry frame is the world turned 90° and shifted to (2, 1).
  const PlanarAlignment a = align_first(0.0, 0.0, 0.0, 2.0, 1.0, M_PI / 2);
  double x = 1.0, y = 0.0, yaw = 0.0;  // 1 m ahead in odom
  a.apply(x, y, yaw);
  EXPECT_NEAR(x, 2.0, 1e-12);
  EXPECT_NEAR(y, 2.0, 1e-12);
  EXPECT_NEAR(yaw, M_PI / 2, 1e-12);
  PlanarErrors errors;
  errors.add({0.3, 0.0});
  errors.add({0.4, 0.0});
  EXPECT_NEAR(errors.planar_rmse(), std::sqrt((0.09 + 0.16) / 2), 1e-12);
  EXPECT_NEAR(errors.planar_mean(), 0.35, 1e-12);
}

plexus::Odometry one_sample(double t, double x, double y, double yaw, const char* frame) {
  plexus::Odometry o;
  o.frame_id = frame;
  plexus::OdometrySample s;
  s.stamp = t;
  s.pose = Eigen::Translation3d(x, y, 0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  o.samples.push_back(s);
  return o;
}

TEST(NavigationEvalStage, SummarisesEstimateOdometryAndGoal) {
  plexus::testing::StageHarness eval("navigation_eval");
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k, x = 0.1 * k;  // the truth walks along x at 1 m/s
    plexus::Pose estimate;
    estimate.world_from_sensor.translation() = Eigen::Vector3d(x, 0.05, 0);  // 5 cm off
    estimate.stamp = t;
    plexus::Goal goal;
    goal.count = 1;
    goal.all_reached = k >= 8;
    eval.set_input("pose", estimate)
        .set_input("truth", one_sample(t, x, 0, 0, "world"))
        // Odometry from (5, 5) in its own frame, 10 % long: its drift grows to 0.1 m.
        .set_input("odometry", one_sample(t, 5 + 1.1 * x, 5, 0, "odom"))
        .set_input("goal", goal);
    eval.run();
  }
  eval.finish();
  const auto& s = eval.results().summaries();
  EXPECT_NEAR(std::get<double>(s.at("estimate_planar_rmse_m")), 0.05, 1e-9);
  // Aligned at its first sample, the odometry is at 1.1 x: off by 0.01 k, k = 0..10: 0.05 m.
  EXPECT_NEAR(std::get<double>(s.at("odometry_planar_mean_m")), 0.05, 1e-9);
  EXPECT_NEAR(std::get<double>(s.at("path_length_m")), 1.0, 1e-9);
  EXPECT_EQ(std::get<double>(s.at("waypoints_reached")), 1.0);
  EXPECT_NEAR(std::get<double>(s.at("all_reached_at_s")), 0.8, 1e-12);
  EXPECT_EQ(s.count("visual_planar_rmse_m"), 0u) << "no visual input, no score";
}

}  // namespace
}  // namespace plexus::sinks
