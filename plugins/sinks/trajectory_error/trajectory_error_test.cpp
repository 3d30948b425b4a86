// trajectory_error_test.cpp — the relative pose error on hand-made trajectories, and the sink.
#include <cmath>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "relative_pose_error.hpp"

namespace {

using plexus::sinks::relative_pose_error;
using plexus::sinks::StampedPoses;
using plexus::sinks::Trajectory3;
using plexus::testing::StageHarness;

Eigen::Isometry3d pose(double x, double y, double z, double yaw_deg) {
  return Eigen::Translation3d(x, y, z) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
}

// The truth walks 0.1 m along its x axis and turns 2° per frame, from (1, 2, 0.5) heading 30°.
Trajectory3 walking_truth(int frames) {
  Trajectory3 t;
  Eigen::Isometry3d p = pose(1, 2, 0.5, 30);
  for (int i = 0; i < frames; ++i) {
    t.add(i * 0.1, p);
    p = p * pose(0.1, 0, 0, 2);
  }
  return t;
}

TEST(RelativePoseError, AnExactOdometryInItsOwnFrameScoresZero) {
  const Trajectory3 truth = walking_truth(10);
  StampedPoses odom;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 10; ++i) {
    odom.push_back({i * 0.1, p});
    p = p * pose(0.1, 0, 0, 2);
  }
  const auto s = relative_pose_error(odom, truth);
  EXPECT_EQ(s.pairs, 9u);
  EXPECT_EQ(s.aligned, 10u);
  EXPECT_NEAR(s.translation_rmse, 0, 1e-9);
  EXPECT_NEAR(s.rotation_rmse, 0, 1e-6);
  EXPECT_NEAR(s.ate_translation_rmse, 0, 1e-9);
  EXPECT_NEAR(s.ate_rotation_rmse, 0, 1e-6);
}

TEST(RelativePoseError, ATenPercentLongStepIsOneCentimetrePerFrame) {
  const Trajectory3 truth = walking_truth(5);
  StampedPoses odom;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 5; ++i) {
    odom.push_back({i * 0.1, p});
    p = p * pose(0.11, 0, 0, 2);
  }
  const auto s = relative_pose_error(odom, truth);
  ASSERT_EQ(s.pairs, 4u);
  for (double t : s.translation) EXPECT_NEAR(t, 0.01, 1e-9);
  EXPECT_NEAR(s.translation_rmse, 0.01, 1e-9);
  EXPECT_NEAR(s.translation_median, 0.01, 1e-9);
  EXPECT_NEAR(s.rotation_rmse, 0, 1e-6);
  EXPECT_GT(s.ate_translation_rmse, 0.01) << "the absolute error accumulates the drift";
}

TEST(RelativePoseError, OneWrongTurnIsOnePairsRotationErrorAndTheMedianIgnoresIt) {
  const Trajectory3 truth = walking_truth(6);
  StampedPoses odom;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    odom.push_back({i * 0.1, p});
    p = p * pose(0.1, 0, 0, i == 2 ? 5 : 2);  // 3° too many between frames 2 and 3
  }
  const auto s = relative_pose_error(odom, truth);
  ASSERT_EQ(s.pairs, 5u);
  EXPECT_NEAR(s.rotation[2], 3.0, 1e-6);
  EXPECT_NEAR(s.rotation_max, 3.0, 1e-6);
  EXPECT_NEAR(s.rotation_median, 0.0, 1e-6);
  EXPECT_NEAR(s.rotation_rmse, 3.0 / std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(s.translation_max, 0.0, 1e-9) << "the turn comes after the step";
}

TEST(RelativePoseError, TheTruthIsInterpolatedAtTheEstimatesStamps) {
  Trajectory3 truth;
  truth.add(0.0, pose(0, 0, 0, 0));
  truth.add(1.0, pose(1, 0, 0, 10));
  const auto mid = truth.at(0.5);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(plexus::sinks::rotation_angle_deg(mid->linear()), 5.0, 1e-9);
  EXPECT_FALSE(truth.at(-0.01));
  EXPECT_FALSE(truth.at(1.01));
  // the estimate's step is the interpolated truth's: 0.5 m ahead and 5° turned at 2.5°, 7.5°
  const Eigen::Isometry3d step = pose(0.25, 0, 0, 2.5).inverse() * pose(0.75, 0, 0, 7.5);
  StampedPoses odom{{0.25, pose(0, 0, 0, 0)}, {0.75, step}, {1.5, pose(9, 9, 9, 0)}};
  const auto s = relative_pose_error(odom, truth);
  EXPECT_EQ(s.pairs, 1u) << "the pose after the truth's end is not scored";
  EXPECT_NEAR(s.translation_rmse, 0, 1e-9);
  EXPECT_NEAR(s.rotation_rmse, 0, 1e-6);
}

TEST(RelativePoseError, TheMedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  Trajectory3 truth;
  for (int i = 0; i < 5; ++i) truth.add(i, pose(0, 0, 0, 0));
  StampedPoses odom{{0, pose(0, 0, 0, 0)}, {1, pose(0.01, 0, 0, 0)}, {2, pose(0.03, 0, 0, 0)},
                    {3, pose(0.06, 0, 0, 0)}, {4, pose(0.10, 0, 0, 0)}};
  const auto s = relative_pose_error(odom, truth);
  ASSERT_EQ(s.pairs, 4u);
  EXPECT_NEAR(s.translation_median, 0.025, 1e-12);
  EXPECT_NEAR(s.translation_max, 0.04, 1e-12);
}

TEST(RelativePoseError, RefusesATruthWhoseStampsDoNotIncrease) {
  Trajectory3 truth;
  truth.add(1.0, pose(0, 0, 0, 0));
  EXPECT_THROW(truth.add(1.0, pose(0, 0, 0, 0)), plexus::Error);
}

double summary(StageHarness& h, const std::string& key) {
  return std::get<double>(h.results().summaries().at(key));
}

TEST(TrajectoryErrorSink, ScoresAPoseStreamAgainstATruthArrivingOnTicks) {
  StageHarness sink("trajectory_error");
  Eigen::Isometry3d truth = pose(1, 0, 0, 90), odom = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    plexus::Odometry t;
    plexus::OdometrySample sample;
    sample.stamp = i * 0.1;
    sample.pose = truth;
    t.samples.push_back(sample);
    t.frame_id = "world";
    plexus::Pose p;
    p.world_from_sensor = odom;
    p.frame_id = "odom";
    p.stamp = i * 0.1;
    sink.set_input("pose", p);
    sink.set_input("truth", t);
    sink.run();
    truth = truth * pose(0.05, 0, 0, 1);
    odom = odom * pose(0.06, 0, 0, 1);
  }
  sink.finish();
  EXPECT_EQ(summary(sink, "poses"), 8);
  EXPECT_EQ(summary(sink, "scored_pairs"), 7);
  EXPECT_NEAR(summary(sink, "rpe_translation_rmse_m"), 0.01, 1e-9);
  EXPECT_NEAR(summary(sink, "rpe_translation_median_m"), 0.01, 1e-9);
  EXPECT_NEAR(summary(sink, "rpe_rotation_rmse_deg"), 0, 1e-6);
  EXPECT_GT(summary(sink, "ate_translation_rmse_m"), 0.01);
}

}  // namespace
