// pose_ekf_test.cpp — the planar EKF without the framework: eqs. 4.3–4.7 against matrices
// worked out by hand, the yaw wrap, the gate, recovery, delayed and dropped measurements, NaN
// refusal, and a simulated walk where the fusion beats both the odometry and the raw visual pose.
//
//   build/tests/pose_ekf_test
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "plexus/error.hpp"
#include "pose_ekf.hpp"

namespace plexus::trackers {
namespace {

constexpr double kPi = 3.14159265358979323846;

PoseEkfEstimate estimate(const PoseEkfState& x, const PoseEkfCovariance& P, double stamp = 0) {
  PoseEkfEstimate e;
  e.x = x;
  e.P = P;
  e.stamp = stamp;
  return e;
}

PoseEkfCovariance diagonal(double a, double b, double c, double d, double e) {
  PoseEkfCovariance P = PoseEkfCovariance::Zero();
  P.diagonal() << a, b, c, d, e;
  return P;
}

TEST(PoseEkf, PredictFollowsEqs43And44ByHand) {
  PoseEkfParams params;
  params.q_xy = 0.1;
  params.q_yaw = 0.2;
  params.q_v = 0.3;
  params.q_w = 0.4;
  PoseEkfState x;
  x << 1, 2, 0, 1, 0.5;  // yaw 0: cos 1, sin 0
  PoseEkfCovariance P = diagonal(0.01, 0.02, 0.03, 0.04, 0.05);
  const double dt = 0.1;
  pose_ekf_predict(params, dt, x, P);

  PoseEkfState expected_x;
  expected_x << 1 + 1 * dt, 2, 0.5 * dt, 1, 0.5;
  // F = I with F(0,3) = dt, F(1,2) = v dt = 0.1, F(2,4) = dt; P' = F P Fᵀ + Q dt.
  PoseEkfCovariance expected = PoseEkfCovariance::Zero();
  expected(0, 0) = 0.01 + dt * dt * 0.04 + 0.1 * dt;
  expected(1, 1) = 0.02 + 0.1 * 0.1 * 0.03 + 0.1 * dt;
  expected(2, 2) = 0.03 + dt * dt * 0.05 + 0.2 * dt;
  expected(3, 3) = 0.04 + 0.3 * dt;
  expected(4, 4) = 0.05 + 0.4 * dt;
  expected(0, 3) = expected(3, 0) = dt * 0.04;
  expected(1, 2) = expected(2, 1) = 0.1 * 0.03;
  expected(2, 4) = expected(4, 2) = dt * 0.05;
  EXPECT_TRUE(x.isApprox(expected_x, 1e-12)) << x.transpose();
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-15) << P;

  PoseEkfState north;
  north << 0, 0, kPi / 2, 2, 0;  // facing +y
  PoseEkfCovariance Pn = PoseEkfCovariance::Zero();
  pose_ekf_predict(params, 0.5, north, Pn);
  EXPECT_NEAR(north(0), 0, 1e-12);
  EXPECT_NEAR(north(1), 1.0, 1e-12);
  EXPECT_NEAR(Pn(0, 0), 0.1 * 0.5, 1e-15);  // F P Fᵀ = 0: only Q
}

TEST(PoseEkf, PoseUpdateFollowsEqs45To47ByHand) {
  PoseEkf ekf{PoseEkfParams{}};
  PoseEkfState x;
  x << 1, 2, 0.1, 0, 0;
  PoseEkfCovariance P = diagonal(0.04, 0.09, 0.01, 1, 1);
  P(0, 3) = P(3, 0) = 0.1;  // x and v correlated
  ekf.reset(estimate(x, P, 5.0));
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  R.diagonal() << 0.04, 0.09, 0.01;
  const PoseEkfOutcome o = ekf.add(PoseEkfMeasurement::pose(5.0, 1.1, 1.9, 0.2, R));  // dt 0

  ASSERT_EQ(o.status, PoseEkfOutcome::Status::accepted);
  // S = diag(0.08, 0.18, 0.02); y = (0.1, −0.1, 0.1); d² = 0.01/0.08 + 0.01/0.18 + 0.01/0.02.
  EXPECT_NEAR(o.mahalanobis2, 0.125 + 0.01 / 0.18 + 0.5, 1e-12);
  // K = P Hᵀ S⁻¹: K(0,0) = K(1,1) = K(2,2) = 0.5, K(3,0) = 0.1/0.08 = 1.25.
  const PoseEkfState& s = ekf.state();
  EXPECT_NEAR(s(0), 1.05, 1e-12);
  EXPECT_NEAR(s(1), 1.95, 1e-12);
  EXPECT_NEAR(s(2), 0.15, 1e-12);
  EXPECT_NEAR(s(3), 1.25 * 0.1, 1e-12);
  EXPECT_NEAR(s(4), 0, 1e-12);
  // P' = (I − K H) P.
  const PoseEkfCovariance& Pu = ekf.covariance();
  EXPECT_NEAR(Pu(0, 0), 0.04 - 0.04 * 0.04 / 0.08, 1e-12);
  EXPECT_NEAR(Pu(1, 1), 0.045, 1e-12);
  EXPECT_NEAR(Pu(2, 2), 0.005, 1e-12);
  EXPECT_NEAR(Pu(0, 3), 0.1 - 0.04 * 0.1 / 0.08, 1e-12);
  EXPECT_NEAR(Pu(3, 0), Pu(0, 3), 1e-15);
  EXPECT_NEAR(Pu(3, 3), 1 - 0.1 * 0.1 / 0.08, 1e-12);
  EXPECT_NEAR(Pu(4, 4), 1, 1e-12);
}

TEST(PoseEkf, VelocityAndYawRateUpdatesByHand) {
  PoseEkf ekf{PoseEkfParams{}};
  PoseEkfState x = PoseEkfState::Zero();
  ekf.reset(estimate(x, diagonal(1, 1, 1, 0.3, 0.1)));
  ekf.add(PoseEkfMeasurement::velocity(0, 1.0, 0.5, 0.1, 0.1));
  // K_v = 0.3 / 0.4, K_w = 0.1 / 0.2.
  EXPECT_NEAR(ekf.state()(3), 0.75, 1e-12);
  EXPECT_NEAR(ekf.state()(4), 0.25, 1e-12);
  EXPECT_NEAR(ekf.covariance()(3, 3), 0.3 - 0.09 / 0.4, 1e-12);
  EXPECT_NEAR(ekf.covariance()(4, 4), 0.05, 1e-12);
  ekf.add(PoseEkfMeasurement::yaw_rate(0, 0.45, 0.05));  // K = 0.05 / 0.1
  EXPECT_NEAR(ekf.state()(4), 0.35, 1e-12);
  EXPECT_NEAR(ekf.covariance()(4, 4), 0.025, 1e-12);
}

TEST(PoseEkf, YawInnovationIsWrapped) {
  PoseEkf ekf{PoseEkfParams{}};
  PoseEkfState x = PoseEkfState::Zero();
  x(2) = 3.1;
  ekf.reset(estimate(x, diagonal(0.01, 0.01, 0.01, 1, 1)));
  const PoseEkfOutcome o =
      ekf.add(PoseEkfMeasurement::pose(0, 0, 0, -3.1, Eigen::Matrix3d::Identity() * 0.01));
  EXPECT_NEAR(o.innovation(2), 2 * kPi - 6.2, 1e-12);
  EXPECT_EQ(o.status, PoseEkfOutcome::Status::accepted);
  EXPECT_NEAR(ekf.state()(2), wrap_angle(3.1 + 0.5 * (2 * kPi - 6.2)), 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(7 * kPi / 2), -kPi / 2, 1e-12);
}

TEST(PoseEkf, GateRejectsAHalfMetreOutlierAndAcceptsAConsistentPose) {
  PoseEkf ekf{PoseEkfParams{}};
  ekf.reset(estimate(PoseEkfState::Zero(), diagonal(4e-4, 4e-4, 1e-4, 1, 1)));
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  R.diagonal() << 9e-4, 9e-4, 3e-4;
  const PoseEkfOutcome outlier = ekf.add(PoseEkfMeasurement::pose(0, 0.5, 0, 0, R));
  EXPECT_EQ(outlier.status, PoseEkfOutcome::Status::gated);
  EXPECT_NEAR(outlier.mahalanobis2, 0.25 / 13e-4, 1e-9);  // 192 > 11.34
  EXPECT_TRUE(ekf.state().isZero(0));
  const PoseEkfOutcome ok = ekf.add(PoseEkfMeasurement::pose(0, 0.03, -0.02, 0.01, R));
  EXPECT_EQ(ok.status, PoseEkfOutcome::Status::accepted);
  EXPECT_NEAR(ok.mahalanobis2, 9e-4 / 13e-4 + 4e-4 / 13e-4 + 1e-4 / 4e-4, 1e-9);
  EXPECT_EQ(ekf.counts().gated, 1);
  EXPECT_EQ(ekf.counts().accepted, 1);
}

TEST(PoseEkf, RecoversAfterKRejectionsInARow) {
  PoseEkfParams params;
  params.recovery_after = 3;
  params.recovery_inflation = 100;
  PoseEkf ekf{params};
  ekf.reset(estimate(PoseEkfState::Zero(), diagonal(4e-4, 4e-4, 1e-4, 1, 1)));
  const Eigen::Matrix3d R = Eigen::Vector3d(9e-4, 9e-4, 3e-4).asDiagonal();
  // The robot was moved by 0.5 m: every pose disagrees with the filter.
  for (int k = 1; k <= 3; ++k) {
    const PoseEkfOutcome o = ekf.add(PoseEkfMeasurement::pose(0, 0.5, 0, 0, R));
    EXPECT_EQ(o.status, PoseEkfOutcome::Status::gated) << k;
    EXPECT_EQ(o.recovered, k == 3) << k;
  }
  EXPECT_NEAR(ekf.covariance()(0, 0), 4e-2, 1e-15);  // × 100
  EXPECT_EQ(ekf.counts().recoveries, 1);
  // d² = 0.25 / (0.04 + 0.0009) = 6.1 < 11.34: accepted now.
  const PoseEkfOutcome o = ekf.add(PoseEkfMeasurement::pose(0, 0.5, 0, 0, R));
  EXPECT_EQ(o.status, PoseEkfOutcome::Status::accepted);
  EXPECT_NEAR(ekf.state()(0), 0.5 * 4e-2 / (4e-2 + 9e-4), 1e-12);
}

// Odometry at 100 Hz and a gyro at 200 Hz over 1 s while turning.
std::vector<PoseEkfMeasurement> inputs() {
  std::vector<PoseEkfMeasurement> m;
  for (int i = 1; i <= 200; ++i) {
    const double t = 0.005 * i;
    if (i % 2 == 0) m.push_back(PoseEkfMeasurement::velocity(t, 0.5 + 0.1 * t, 0.3, 0.0025, 0.01));
    m.push_back(PoseEkfMeasurement::yaw_rate(t, 0.3 + 0.05 * std::sin(9 * t), 4e-4));
  }
  return m;
}

TEST(PoseEkf, DelayedMeasurementEqualsTheSameMeasurementInOrder) {
  const Eigen::Matrix3d R = Eigen::Vector3d(9e-4, 9e-4, 3e-4).asDiagonal();
  const PoseEkfMeasurement visual = PoseEkfMeasurement::pose(0.4025, 0.22, 0.03, 0.1, R);
  PoseEkf in_order{PoseEkfParams{}}, late{PoseEkfParams{}};
  bool fused = false;
  for (const PoseEkfMeasurement& m : inputs()) {
    if (!fused && m.stamp > visual.stamp) {
      EXPECT_FALSE(in_order.add(visual).delayed);
      fused = true;
    }
    in_order.add(m);
    late.add(m);
  }
  const PoseEkfOutcome o = late.add(visual);  // 0.6 s late
  EXPECT_TRUE(o.delayed);
  EXPECT_EQ(o.status, PoseEkfOutcome::Status::accepted);
  EXPECT_EQ(late.time(), 1.0);
  EXPECT_LT((late.state() - in_order.state()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((late.covariance() - in_order.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(late.counts().delayed, 1);
  EXPECT_EQ(in_order.counts().delayed, 0);
  EXPECT_FALSE(late.state().isApprox(PoseEkf{PoseEkfParams{}}.state()));
}

TEST(PoseEkf, MeasurementsOlderThanTheHistoryAreDropped) {
  PoseEkfParams params;
  params.history = 0.5;
  PoseEkf ekf{params};
  for (const PoseEkfMeasurement& m : inputs()) ekf.add(m);
  const PoseEkfState before = ekf.state();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 1e-3;
  EXPECT_EQ(ekf.add(PoseEkfMeasurement::pose(0.45, 0, 0, 0, R)).status,
            PoseEkfOutcome::Status::dropped);
  EXPECT_EQ(ekf.state(), before);
  EXPECT_EQ(ekf.counts().dropped, 1);
  EXPECT_TRUE(ekf.add(PoseEkfMeasurement::pose(0.55, 0.25, 0, 0.15, R)).delayed);
}

TEST(PoseEkf, RefusesNaN) {
  PoseEkf ekf{PoseEkfParams{}};
  EXPECT_THROW(ekf.add(PoseEkfMeasurement::yaw_rate(0, std::nan(""), 1e-3)), plexus::Error);
  EXPECT_THROW(ekf.add(PoseEkfMeasurement::velocity(std::nan(""), 0, 0, 1e-3, 1e-3)),
               plexus::Error);
  EXPECT_FALSE(ekf.started());
  PoseEkfParams bad;
  bad.gate = 0;
  EXPECT_THROW(PoseEkf{bad}, plexus::ParamError);
}

TEST(PoseEkf, VelocityFromPosesIgnoresTheOdometryFramesDrift) {
  // An arc of radius 2 m turned by 0.2 rad in 0.1 s: v = 4 m/s, ω = 2 rad/s; the odometry
  // frame itself is anywhere.
  const Eigen::Isometry3d drift = Eigen::Translation3d(5, -3, 0.2) *
                                  Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d start = drift * Eigen::Translation3d(1, 1, 0) *
                                  Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d end = start * Eigen::Translation3d(2 * std::sin(0.2),
                                                             2 * (1 - std::cos(0.2)), 0) *
                                Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ());
  const Eigen::Vector2d vw = velocity_from_poses(start, end, 0.1);
  EXPECT_NEAR(vw(0), 4.0, 1e-9);
  EXPECT_NEAR(vw(1), 2.0, 1e-9);
  const Eigen::Vector2d back = velocity_from_poses(end * Eigen::Translation3d(0.1, 0, 0), end, 0.1);
  EXPECT_NEAR(back(0), -1.0, 1e-12);
}

// A walk of 30 s: odometry at 100 Hz with a 3 % scale error and 0.5°/s yaw bias, a gyro at
// 200 Hz, a 5 Hz visual pose (σ 3 cm, 1°) arriving 100 ms late with 2 % outliers of 0.5 m;
// the estimate is read at 20 Hz ticks.
TEST(PoseEkf, FusionBeatsOdometryAndTheRawVisualPose) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double step = 0.005, deg = kPi / 180;
  PoseEkf ekf{PoseEkfParams{}};
  double x = 0, y = 0, yaw = 0;             // truth
  double ox = 0, oy = 0, oyaw = 0;          // the odometry's dead reckoning
  struct Late { double arrival; PoseEkfMeasurement m; };
  std::vector<Late> pending;
  double fused2 = 0, odom2 = 0, visual2 = 0;
  int ticks = 0, visuals = 0;
  for (int i = 1; i <= 6000; ++i) {
    const double t = step * i;
    const double v = 0.4 + 0.1 * std::sin(0.5 * t), w = 0.3 * std::sin(0.3 * t);
    x += v * std::cos(yaw + 0.5 * w * step) * step;
    y += v * std::sin(yaw + 0.5 * w * step) * step;
    yaw += w * step;
    ekf.add(PoseEkfMeasurement::yaw_rate(t, w + 0.01 * n(rng), 4e-4));
    if (i % 2 == 0) {
      const double ov = 1.03 * v + 0.01 * n(rng), ow = w + 0.5 * deg + 0.02 * n(rng);
      ox += ov * std::cos(oyaw + 0.5 * ow * 2 * step) * 2 * step;
      oy += ov * std::sin(oyaw + 0.5 * ow * 2 * step) * 2 * step;
      oyaw += ow * 2 * step;
      ekf.add(PoseEkfMeasurement::velocity(t, ov, ow, 0.05 * 0.05, 0.1 * 0.1));
    }
    if (i % 40 == 0) {  // 5 Hz
      double vx = x + 0.03 * n(rng), vy = y + 0.03 * n(rng);
      const double vyaw = yaw + deg * n(rng);
      if (u(rng) < 0.02) {
        const double a = 2 * kPi * u(rng);
        vx += 0.5 * std::cos(a);
        vy += 0.5 * std::sin(a);
      }
      visual2 += (vx - x) * (vx - x) + (vy - y) * (vy - y);
      ++visuals;
      const Eigen::Matrix3d R = Eigen::Vector3d(9e-4, 9e-4, deg * deg).asDiagonal();
      pending.push_back({t + 0.1, PoseEkfMeasurement::pose(t, vx, vy, vyaw, R)});
    }
    while (!pending.empty() && pending.front().arrival <= t + 1e-9) {
      ekf.add(pending.front().m);
      pending.erase(pending.begin());
    }
    if (i % 10 == 0) {  // 20 Hz ticks
      const PoseEkfEstimate e = ekf.estimate_at(t);
      fused2 += (e.x(0) - x) * (e.x(0) - x) + (e.x(1) - y) * (e.x(1) - y);
      odom2 += (ox - x) * (ox - x) + (oy - y) * (oy - y);
      ++ticks;
    }
  }
  const double fused = std::sqrt(fused2 / ticks), odom = std::sqrt(odom2 / ticks),
               visual = std::sqrt(visual2 / visuals);
  RecordProperty("fused_rmse_mm", static_cast<int>(fused * 1000));
  std::printf("planar RMSE: fused %.4f m, odometry %.4f m, visual %.4f m; gated %lld, "
              "accepted %lld, delayed %lld\n",
              fused, odom, visual, static_cast<long long>(ekf.counts().gated),
              static_cast<long long>(ekf.counts().accepted),
              static_cast<long long>(ekf.counts().delayed));
  EXPECT_LT(fused, 0.5 * visual);
  EXPECT_LT(fused, 0.75 * std::sqrt(2.0) * 0.03);  // below the visual noise without outliers
  EXPECT_LT(fused, 0.2 * odom);
  EXPECT_GE(ekf.counts().gated, 1);
  EXPECT_EQ(ekf.counts().recoveries, 0);
}

}  // namespace
}  // namespace plexus::trackers
