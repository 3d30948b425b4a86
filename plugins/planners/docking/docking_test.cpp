// plugins/planners/docking/docking_test.cpp — the door-frame errors, the seed's order of
// corrections, the zone's boundary, the stage's ports, and a closed loop that walks a noisy
// simulated robot into the zone.
//
//   ninja -C build docking_test && build/bin/docking_test
#include <cmath>
#include <random>

#include <plexus/error.hpp>
#include <plexus/testing/gtest.hpp>
#include <plexus/types/pose.hpp>

#include "docking.hpp"

namespace plexus::planners {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(DoorError, IsTheRobotInTheEntryFrame) {
  // Entry at (2, 1) heading +y (90 deg): door x is world +y, door y is world -x.
  const PlanarPose entry{2.0, 1.0, 90 * kDeg};
  DoorError e = door_error({2.0, 1.3, 90 * kDeg}, entry);
  EXPECT_NEAR(e.dx, 0.3, 1e-12);
  EXPECT_NEAR(e.dy, 0.0, 1e-12);
  EXPECT_NEAR(e.dtheta, 0.0, 1e-12);
  e = door_error({1.8, 1.0, 100 * kDeg}, entry);
  EXPECT_NEAR(e.dx, 0.0, 1e-12);
  EXPECT_NEAR(e.dy, 0.2, 1e-12);
  EXPECT_NEAR(e.dtheta, 10 * kDeg, 1e-12);
  // Entry heading 30 deg, robot 0.1 m along it and 0.05 m to its left, yaw across +-180.
  const PlanarPose tilted{0.0, 0.0, 30 * kDeg};
  const double c = std::cos(30 * kDeg), s = std::sin(30 * kDeg);
  e = door_error({0.1 * c - 0.05 * s, 0.1 * s + 0.05 * c, -170 * kDeg}, tilted);
  EXPECT_NEAR(e.dx, 0.1, 1e-12);
  EXPECT_NEAR(e.dy, 0.05, 1e-12);
  EXPECT_NEAR(e.dtheta, 160 * kDeg, 1e-12);
  e = door_error({0, 0, -160 * kDeg}, {0, 0, 170 * kDeg});
  EXPECT_NEAR(e.dtheta, 30 * kDeg, 1e-12);
}

TEST(DockingZone, BoundaryOnEachAxis) {
  const DockingZone z;
  const double in = 1 - 1e-6, out = 1 + 1e-6;
  EXPECT_TRUE(in_zone({0.05 * in, -0.05 * in, 2.5 * kDeg * in}, z));
  EXPECT_FALSE(in_zone({0.05 * out, 0, 0}, z));
  EXPECT_FALSE(in_zone({-0.05 * out, 0, 0}, z));
  EXPECT_FALSE(in_zone({0, 0.05 * out, 0}, z));
  EXPECT_FALSE(in_zone({0, -0.05 * out, 0}, z));
  EXPECT_FALSE(in_zone({0, 0, 2.5 * kDeg * out}, z));
  EXPECT_FALSE(in_zone({0, 0, -2.5 * kDeg * out}, z));
  EXPECT_TRUE(in_zone({-0.05 * in, 0.05 * in, -2.5 * kDeg * in}, z));
}

TEST(DockingController, ReducesThetaThenXThenY) {
  DockingController ctl({}, {});
  // All three out: theta first (robot yawed left of the entry: turn right).
  ModalCommand c = ctl.next({0.2, -0.3, 10 * kDeg});
  EXPECT_EQ(c.kind, ModalKind::turn_right);
  EXPECT_NEAR(c.amount, 2 * kDeg, 1e-12);
  // Theta settled, x out (robot beyond P_entry: step back), y out.
  c = ctl.next({0.2, -0.3, 0.5 * kDeg});
  EXPECT_EQ(c.kind, ModalKind::step_backward);
  EXPECT_DOUBLE_EQ(c.amount, 0.025);
  c = ctl.next({0.005, -0.3, 0.5 * kDeg});
  EXPECT_EQ(c.kind, ModalKind::sidestep_left);
  // Theta leaves the zone again while sidestepping: it pre-empts.
  c = ctl.next({0.005, -0.2, -3 * kDeg});
  EXPECT_EQ(c.kind, ModalKind::turn_left);
  c = ctl.next({0.0, 0.0, 0.0});
  EXPECT_EQ(c.kind, ModalKind::stop);
  EXPECT_EQ(ctl.active_axis(), -1);
  // Short of the entry and right of it.
  c = ctl.next({-0.1, 0.0, 0.0});
  EXPECT_EQ(c.kind, ModalKind::step_forward);
  c = ctl.next({0.0, 0.1, 0.0});
  EXPECT_EQ(c.kind, ModalKind::sidestep_right);
}

TEST(DockingController, KeepsCorrectingInsideTheToleranceUntilSettled) {
  DockingController ctl({}, {});
  EXPECT_EQ(ctl.next({-0.08, 0.08, 0}).kind, ModalKind::step_forward);
  // dx within the zone (0.04) but not settled: still forward, not a sidestep yet.
  EXPECT_EQ(ctl.next({-0.04, 0.08, 0}).kind, ModalKind::step_forward);
  EXPECT_EQ(ctl.next({-0.01, 0.08, 0}).kind, ModalKind::sidestep_right);
}

// Applies a modal command to the true pose: steps and turns with a relative error of
// `scale_noise` (1 sigma) and an independent slip across the motion.
void apply(const ModalCommand& c, PlanarPose& p, std::mt19937& rng) {
  std::normal_distribution<double> scale(1.0, 0.1), slip(0.0, 0.002), yaw_slip(0.0, 0.2 * kDeg);
  double fwd = 0, left = 0, turn = 0;
  switch (c.kind) {
    case ModalKind::stop: return;
    case ModalKind::turn_left: turn = c.amount; break;
    case ModalKind::turn_right: turn = -c.amount; break;
    case ModalKind::step_forward: fwd = c.amount; break;
    case ModalKind::step_backward: fwd = -c.amount; break;
    case ModalKind::sidestep_left: left = c.amount; break;
    case ModalKind::sidestep_right: left = -c.amount; break;
  }
  fwd = fwd * scale(rng) + slip(rng);
  left = left * scale(rng) + slip(rng);
  p.x += std::cos(p.yaw) * fwd - std::sin(p.yaw) * left;
  p.y += std::sin(p.yaw) * fwd + std::cos(p.yaw) * left;
  p.yaw = wrap_angle(p.yaw + turn * scale(rng) + yaw_slip(rng));
}

// Closed loop through the stage itself: measured pose = truth + noise (sigma 5 mm, 0.5 deg),
// motions with 10 % scale error and 2 mm / 0.2 deg slip. From 12 starts up to 0.3 m and 20 deg
// off, the truth must end in the zone within the step bound below.
TEST(DockingStage, ClosedLoopReachesTheZoneFromEveryStart) {
  const PlanarPose entry_pose{1.0, -0.5, 80 * kDeg};
  plexus::Goal entry;
  entry.pose = entry_pose;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.3, 0.3), yaw_off(-20 * kDeg, 20 * kDeg);
  std::normal_distribution<double> meas(0.0, 0.005), meas_yaw(0.0, 0.5 * kDeg);
  int worst = 0;
  for (int start = 0; start < 12; ++start) {
    plexus::testing::StageHarness dock("docking", "{}");
    dock.set_input("entry", entry);
    PlanarPose truth{entry_pose.x + off(rng), entry_pose.y + off(rng),
                     entry_pose.yaw + yaw_off(rng)};
    const DoorError e0 = door_error(truth, entry_pose);
    // Each axis: its error over a step, 40 % for the scale error, and 20 for noise and overshoot.
    const int bound = int(1.4 * (std::abs(e0.dtheta) / (2 * kDeg) + std::abs(e0.dx) / 0.025 +
                                 std::abs(e0.dy) / 0.025)) + 20;
    int steps = 0;
    bool stopped = false;
    for (; steps <= bound; ++steps) {
      plexus::Pose measured;
      measured.stamp = steps;
      measured.world_from_sensor =
          Eigen::Translation3d(truth.x + meas(rng), truth.y + meas(rng), 0.0) *
          Eigen::AngleAxisd(truth.yaw + meas_yaw(rng), Eigen::Vector3d::UnitZ());
      dock.set_input("pose", measured);
      dock.run();
      const auto cmd = dock.output<ModalCommand>("command");
      ASSERT_TRUE(cmd);
      if (cmd->kind == ModalKind::stop) {
        EXPECT_TRUE(dock.output<DockingState>("state")->in_zone);
        stopped = true;
        break;
      }
      apply(*cmd, truth, rng);
    }
    ASSERT_TRUE(stopped) << "start " << start << " not in the zone after " << bound << " steps";
    // The measured pose was in the zone; the truth within the zone widened by 3 sigma.
    const DoorError e = door_error(truth, entry_pose);
    EXPECT_LE(std::abs(e.dx), 0.05 + 0.015) << start;
    EXPECT_LE(std::abs(e.dy), 0.05 + 0.015) << start;
    EXPECT_LE(std::abs(e.dtheta), 2.5 * kDeg + 1.5 * kDeg) << start;
    worst = std::max(worst, steps);
  }
  RecordProperty("worst_steps", worst);
}

TEST(DockingStage, ReportsTheStateAndCountsCommands) {
  plexus::testing::StageHarness dock("docking", "{}");
  plexus::Pose pose;
  pose.world_from_sensor = Eigen::Translation3d(0.2, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  dock.set_input("pose", pose);
  dock.run();
  EXPECT_FALSE(dock.output<DockingState>("state")->has_entry);
  EXPECT_EQ(dock.output<ModalCommand>("command")->kind, ModalKind::stop);
  plexus::Goal entry;
  dock.set_input("entry", entry);
  dock.run();
  const auto state = dock.output<DockingState>("state");
  EXPECT_TRUE(state->has_entry);
  EXPECT_NEAR(state->dx, 0.2, 1e-12);
  EXPECT_FALSE(state->in_zone);
  EXPECT_EQ(dock.output<ModalCommand>("command")->kind, ModalKind::step_backward);
  dock.clear_inputs();
  pose.world_from_sensor = Eigen::Isometry3d::Identity();
  dock.set_input("pose", pose);  // no entry on this tick: the last one is kept
  dock.run();
  EXPECT_TRUE(dock.output<DockingState>("state")->in_zone);
  EXPECT_EQ(dock.results().series().at("in_zone").values(), (std::vector<double>{0, 0, 1}));
}

TEST(DockingStage, RefusesStepsWiderThanTheZone) {
  EXPECT_NE(plexus::testing::params_error("docking", "{step: 0.12}").find("zone's width"),
            std::string::npos);
  EXPECT_NE(plexus::testing::params_error("docking", "{turn_step_deg: 6}").find("angular"),
            std::string::npos);
  EXPECT_EQ(plexus::testing::params_error("docking", "{step: 0.05}"), "");
}

}  // namespace
}  // namespace plexus::planners
