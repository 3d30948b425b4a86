// ingress_mission_test.cpp — the phases on hand-made ticks, and the whole mission in a small
// closed loop: a robot that executes each directive with a size error and heading slip.
#include "ingress_mission.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace plexus::planners {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A modal robot: a directive runs at 0.5 m/s or 0.5 rad/s with a relative size error, and the
// mission sees "still" once it has stood still for 10 ticks (no_movement's window).
struct ModalRobot {
  PlanarPose pose;
  double remaining = 0.0;  // s
  double v = 0.0, vy = 0.0, w = 0.0;
  int still_ticks = 100;
  std::mt19937 rng{7};
  double scale_error = 0.05;

  void take(const ModalCommand& c) {
    if (c.kind == ModalKind::stop || remaining > 0.0) return;
    std::normal_distribution<double> n(0.0, scale_error);
    const double size = c.amount * (1.0 + n(rng));
    const bool turn = c.kind == ModalKind::turn_left || c.kind == ModalKind::turn_right;
    const bool side = c.kind == ModalKind::sidestep_left || c.kind == ModalKind::sidestep_right;
    const double sign = (c.kind == ModalKind::turn_right || c.kind == ModalKind::step_backward ||
                         c.kind == ModalKind::sidestep_right)
                            ? -1.0 : 1.0;
    v = turn || side ? 0.0 : 0.5 * sign;
    vy = side ? 0.5 * sign : 0.0;
    w = turn ? 0.5 * sign : 0.0;
    remaining = size / 0.5;
  }
  void tick() {
    const double h = std::min(kDt, remaining);
    if (h > 0.0) {
      pose.x += h * (v * std::cos(pose.yaw) - vy * std::sin(pose.yaw));
      pose.y += h * (v * std::sin(pose.yaw) + vy * std::cos(pose.yaw));
      pose.yaw += w * h;
      remaining -= h;
      still_ticks = 0;
    } else {
      ++still_ticks;
    }
  }
  bool still() const { return still_ticks >= 10; }
};

// An L-shaped plan: start (0, 0), a corner at (2, 0) then P_entry at (2, 1.5) facing +x.
Path l_plan(const PlanarPose& start) {
  Path p;
  p.poses = {start, {0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {2.0, 0.0, M_PI / 2}, {2.0, 1.5, M_PI / 2},
             {2.0, 1.5, 0.0}};
  return p;
}

TEST(IngressMission, SearchTakesTheMedianOfAgreeingSightings) {
  IngressMissionConfig c;
  c.search_frames = 5;
  IngressMission m(c);
  MissionStep in;
  in.robot = PlanarPose{};
  in.still = true;
  const double xs[] = {3.10, 3.14, 3.12, 3.20, 3.16};
  for (int i = 0; i < 5; ++i) {
    in.stamp = i * kDt;
    in.entry = PlanarPose{xs[i], -0.2, 0.01 * i};
    const MissionDecision d = m.step(in);
    if (i < 4) {
      EXPECT_EQ(m.phase(), IngressPhase::search);
      EXPECT_FALSE(d.goal);
    } else {
      ASSERT_EQ(m.phase(), IngressPhase::approach);
      ASSERT_TRUE(d.goal);
      ASSERT_TRUE(m.entry());
      EXPECT_DOUBLE_EQ(m.entry()->x, 3.14);
      EXPECT_DOUBLE_EQ(m.entry()->y, -0.2);
      EXPECT_NEAR(m.entry()->yaw, 0.02, 1e-3);
      // The approach goal: P_entry moved back approach_offset along its heading.
      EXPECT_NEAR(d.goal->pose.x, 3.14 - c.approach_offset * std::cos(m.entry()->yaw), 1e-12);
      EXPECT_NEAR(d.goal->pose.y, -0.2 - c.approach_offset * std::sin(m.entry()->yaw), 1e-12);
      EXPECT_DOUBLE_EQ(d.goal->pose.yaw, m.entry()->yaw);
      EXPECT_FALSE(d.goal->all_reached);
    }
  }
}

TEST(IngressMission, AnOutlierSightingDelaysTheChoiceAndATimeoutFails) {
  IngressMissionConfig c;
  c.search_frames = 3;
  c.search_timeout = 1.0;
  IngressMission m(c);
  MissionStep in;
  in.robot = PlanarPose{};
  in.still = true;
  const double xs[] = {3.0, 4.0, 3.0, 3.01};  // 4.0 is 1 m off: dropped, then 3 agree
  for (int i = 0; i < 4; ++i) {
    in.stamp = i * kDt;
    in.entry = PlanarPose{xs[i], 0.0, 0.0};
    m.step(in);
    EXPECT_EQ(m.phase(), i < 3 ? IngressPhase::search : IngressPhase::approach) << i;
  }
  IngressMission never(c);
  in.entry.reset();
  for (int i = 0; i <= 31; ++i) {
    in.stamp = i * kDt;
    never.step(in);
  }
  EXPECT_EQ(never.phase(), IngressPhase::failed);
  EXPECT_NE(never.failure().find("search"), std::string::npos);
}

TEST(IngressMission, WaitsForMovementThenStillnessBeforeTheNextDirective) {
  IngressMissionConfig c;
  c.search_frames = 1;
  IngressMission m(c);
  MissionStep in;
  in.robot = PlanarPose{};
  in.still = true;
  in.entry = PlanarPose{2.0, 0.0, 0.0};
  m.step(in);  // search done
  in.entry.reset();
  Path plan;
  plan.poses = {{0, 0, 0}, {2.0, 0.0, 0.0}};
  in.subgoals = plan;
  in.stamp = kDt;
  const MissionDecision first = m.step(in);
  ASSERT_TRUE(first.command);
  EXPECT_EQ(first.command->kind, ModalKind::step_forward);
  EXPECT_NEAR(first.command->amount, 2.0, 1e-12);
  // Still on the next ticks (the robot has not started to move yet): nothing new.
  in.stamp = 2 * kDt;
  EXPECT_FALSE(m.step(in).command);
  in.still = false;  // moving
  in.stamp = 3 * kDt;
  EXPECT_FALSE(m.step(in).command);
  in.still = true;   // stopped short: 0.3 m to go, straight ahead
  in.robot = PlanarPose{1.7, 0.0, 0.0};
  in.stamp = 4 * kDt;
  const MissionDecision again = m.step(in);
  ASSERT_TRUE(again.command);
  EXPECT_NEAR(again.command->amount, 0.3, 1e-12);
}

TEST(IngressMission, WalksAnLShapedPlanAndDocks) {
  for (int trial = 0; trial < 10; ++trial) {
    IngressMission m(IngressMissionConfig{});
    ModalRobot robot;
    robot.rng.seed(trial + 1);
    const PlanarPose entry{2.0, 1.5, 0.0};
    int ticks = 0;
    for (; ticks < 30 * 120 && m.phase() != IngressPhase::done &&
           m.phase() != IngressPhase::failed;
         ++ticks) {
      MissionStep in;
      in.stamp = ticks * kDt;
      in.robot = robot.pose;
      in.still = robot.still();
      if (m.phase() == IngressPhase::search) in.entry = entry;
      if (m.phase() != IngressPhase::search) in.subgoals = l_plan(PlanarPose{});
      // The docking planner's rule in brief: one 2.5 cm step or 2° turn toward the zone.
      const double ex = robot.pose.x - entry.x, ey = robot.pose.y - entry.y;
      const double et = std::remainder(robot.pose.yaw - entry.yaw, 2 * M_PI);
      in.dock_in_zone = std::abs(ex) <= 0.05 && std::abs(ey) <= 0.05 && std::abs(et) <= 0.0436;
      if (std::abs(et) > 0.0436) in.dock = ModalCommand{et > 0 ? ModalKind::turn_right : ModalKind::turn_left, 0.035};
      else if (std::abs(ex) > 0.05) in.dock = ModalCommand{ex > 0 ? ModalKind::step_backward : ModalKind::step_forward, 0.025};
      else if (std::abs(ey) > 0.05) in.dock = ModalCommand{ey > 0 ? ModalKind::sidestep_right : ModalKind::sidestep_left, 0.025};
      else in.dock = ModalCommand{};
      const MissionDecision d = m.step(in);
      if (d.command) robot.take(*d.command);
      robot.tick();
    }
    ASSERT_EQ(m.phase(), IngressPhase::done) << "trial " << trial << ": " << m.failure()
                                             << " at (" << robot.pose.x << ", " << robot.pose.y << ")";
    EXPECT_NEAR(robot.pose.x, entry.x, 0.05 + 0.01);
    EXPECT_NEAR(robot.pose.y, entry.y, 0.05 + 0.01);
    EXPECT_LT(m.directives(), 40);
  }
}

}  // namespace
}  // namespace plexus::planners
