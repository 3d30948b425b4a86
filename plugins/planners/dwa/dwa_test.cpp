// dwa_test.cpp — the DWA library: the dynamic window (hand-computed), the unicycle roll-out
// against closed-form arcs, and closed-loop scenes where every chosen trajectory is checked
// against the costmap (walls, a gap, a pillar, obstacles beside), boxed in, free space.
//
//   build/tests/dwa_test   (or ctest -R dwa_test)
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "dwa.hpp"
#include "dwa_scenes.hpp"
#include "plexus/error.hpp"

namespace plexus::planners {
namespace {

constexpr double kTol = 1e-9;

std::vector<PlanarPose> straight_path(Eigen::Vector2d from, Eigen::Vector2d to,
                                      double step = 0.05) {
  std::vector<PlanarPose> path;
  const Eigen::Vector2d d = to - from;
  const int n = static_cast<int>(std::ceil(d.norm() / step));
  const double yaw = std::atan2(d.y(), d.x());
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = from + d * (static_cast<double>(i) / n);
    path.push_back({p.x(), p.y(), yaw});
  }
  return path;
}

TEST(DynamicWindow, HandComputedLimits) {
  const DwaParams p;  // T = 0.1 s, acc 0.5, decel 0.5, alpha 1.5, v in [0, 0.2], |w| <= 0.6
  DwaWindow w = dynamic_window({0.1, 0.2}, p);
  EXPECT_NEAR(w.v_min, 0.05, kTol);
  EXPECT_NEAR(w.v_max, 0.15, kTol);
  EXPECT_NEAR(w.omega_min, 0.05, kTol);
  EXPECT_NEAR(w.omega_max, 0.35, kTol);
  w = dynamic_window({0.0, 0.0}, p);  // from rest: cannot reverse (min_vel_x = 0)
  EXPECT_NEAR(w.v_min, 0.0, kTol);
  EXPECT_NEAR(w.v_max, 0.05, kTol);
  EXPECT_NEAR(w.omega_min, -0.15, kTol);
  EXPECT_NEAR(w.omega_max, 0.15, kTol);
  w = dynamic_window({0.2, -0.55}, p);  // at the limits
  EXPECT_NEAR(w.v_min, 0.15, kTol);
  EXPECT_NEAR(w.v_max, 0.2, kTol);
  EXPECT_NEAR(w.omega_min, -0.6, kTol);
  EXPECT_NEAR(w.omega_max, -0.4, kTol);
  w = dynamic_window({5.0, 9.0}, p);  // beyond the limits: clamped first
  EXPECT_NEAR(w.v_max, 0.2, kTol);
  EXPECT_NEAR(w.omega_max, 0.6, kTol);
  EXPECT_NEAR(w.omega_min, 0.45, kTol);
  DwaParams q;
  q.decel_lim_x = 2.0;
  q.control_period = 0.05;
  EXPECT_NEAR(dynamic_window({0.2, 0}, q).v_min, 0.1, kTol);
}

TEST(Simulate, FollowsTheClosedFormArc) {
  const PlanarPose start{1.0, 2.0, 0.3};
  const double v = 0.2, w = 0.5, r = v / w;
  const auto poses = simulate(start, {v, w}, 1.7, 0.05);
  ASSERT_EQ(poses.size(), 34u);
  const Eigen::Vector2d centre(start.x - r * std::sin(start.yaw), start.y + r * std::cos(start.yaw));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = 0.05 * static_cast<double>(i + 1);
    const double yaw = start.yaw + w * t;
    EXPECT_NEAR(poses[i].x, centre.x() + r * std::sin(yaw), 1e-9);
    EXPECT_NEAR(poses[i].y, centre.y() - r * std::cos(yaw), 1e-9);
    EXPECT_NEAR(poses[i].yaw, yaw, 1e-9);
  }
}

TEST(Simulate, StraightLineRotationAndAShortLastStep) {
  const auto line = simulate({0, 0, M_PI / 2}, {0.2, 0.0}, 1.7, 0.05);
  EXPECT_NEAR(line.back().x, 0.0, 1e-12);
  EXPECT_NEAR(line.back().y, 0.34, 1e-12);
  const auto spin = simulate({1, 1, 0}, {0.0, -0.6}, 1.7, 0.05);
  EXPECT_NEAR(spin.back().x, 1.0, 1e-12);
  EXPECT_NEAR(spin.back().y, 1.0, 1e-12);
  EXPECT_NEAR(spin.back().yaw, -1.02, 1e-12);
  const auto odd = simulate({0, 0, 0}, {0.1, 0.0}, 1.0, 0.3);  // 0.3, 0.6, 0.9, 1.0
  ASSERT_EQ(odd.size(), 4u);
  EXPECT_NEAR(odd[2].x, 0.09, 1e-12);
  EXPECT_NEAR(odd[3].x, 0.1, 1e-12);
}

TEST(CheckTrajectory, VerdictsAndObstacleCost) {
  OccupancyGrid g = free_grid(10, 10, 0.1, 0, 0);
  g.cost[g.index(5, 0)] = 100;
  g.cost[g.index(7, 0)] = cost::kInscribed;
  g.cost[g.index(3, 0)] = cost::kUnknown;
  const PlanarPose start{0.05, 0.05, 0};
  const std::vector<PlanarPose> to6{{0.35, 0.05, 0}, {0.55, 0.05, 0}, {0.65, 0.05, 0}};
  EXPECT_EQ(check_trajectory(start, to6, g, false, true).verdict, DwaVerdict::unknown);
  const DwaObstacleCheck max = check_trajectory(start, to6, g, false, false);
  EXPECT_EQ(max.verdict, DwaVerdict::admissible);
  EXPECT_EQ(max.cost, 252.0);  // the unknown cell let through
  EXPECT_EQ(check_trajectory(start, {{0.55, 0.05, 0}}, g, true, true).cost, 100.0);
  EXPECT_EQ(check_trajectory(start, {{0.75, 0.05, 0}}, g, false, true).verdict,
            DwaVerdict::inscribed);
  g.cost[g.index(8, 0)] = cost::kLethal;
  EXPECT_EQ(check_trajectory(start, {{0.85, 0.05, 0}}, g, false, true).verdict,
            DwaVerdict::lethal);
  EXPECT_EQ(check_trajectory(start, {{1.05, 0.05, 0}}, g, false, true).verdict,
            DwaVerdict::off_grid);
  // The start's own cell never rejects.
  EXPECT_EQ(check_trajectory({0.85, 0.05, 0}, {{0.95, 0.05, 0}}, g, false, true).verdict,
            DwaVerdict::admissible);
}

TEST(DwaParams, RefusesContradictions) {
  DwaParams p;
  p.min_vel_x = 0.3;
  EXPECT_THROW(DwaPlanner{p}, ParamError);
  p = DwaParams{};
  p.time_step = 2.0;
  EXPECT_THROW(DwaPlanner{p}, ParamError);
  EXPECT_NO_THROW(DwaPlanner{DwaParams{}});
}

struct Drive {
  int ticks = 0;
  int rotations = 0;
  int colliding = 0;  // chosen trajectories with a pose off the grid or on a cost >= 253
  PlanarPose robot;
};

// Closed loop: plan, check every pose of the chosen trajectory (and the robot's own cell)
// against the costmap, move the robot by the command for one control period, repeat.
Drive drive(const OccupancyGrid& g, PlanarPose robot, const std::vector<PlanarPose>& path,
          int ticks, const DwaParams& p = DwaParams{}) {
  DwaPlanner dwa(p);
  DwaVelocity v;
  Drive run;
  const Eigen::Vector2d goal(path.back().x, path.back().y);
  for (int t = 0; t < ticks; ++t) {
    if ((Eigen::Vector2d(robot.x, robot.y) - goal).norm() < 0.1) break;
    const DwaResult r = dwa.plan(robot, v, g, path, goal);
    EXPECT_EQ(r.admissible + r.rejected, p.vx_samples * p.vtheta_samples);
    if (r.rotate_in_place) {
      ++run.rotations;
      EXPECT_EQ(r.command.v, 0.0);
    } else {
      for (const PlanarPose& q : r.trajectory) {
        const auto c = g.cell_at(q.x, q.y);
        if (!c || g.cost[g.index(c->x, c->y)] >= cost::kInscribed) {
          ++run.colliding;
          ADD_FAILURE() << "tick " << t << ": chosen trajectory hits " << q.x << ", " << q.y;
          break;
        }
      }
    }
    v = r.command;
    robot = simulate(robot, v, p.control_period, p.control_period).back();
    const auto c = g.cell_at(robot.x, robot.y);
    EXPECT_TRUE(c && g.cost[g.index(c->x, c->y)] < cost::kInscribed) << "tick " << t;
    ++run.ticks;
  }
  run.robot = robot;
  EXPECT_EQ(run.colliding, 0);
  return run;
}

// 6 m x 5 m, robot at the origin looking along +x, the path along y = 0 to x = 4.
OccupancyGrid scene() { return free_grid(120, 100, 0.05, -1.0, -2.5); }
const std::vector<PlanarPose> kPath = straight_path({0, 0}, {4, 0});

TEST(DwaScenes, WallAcrossThePathStopsBeforeIt) {
  OccupancyGrid g = scene();
  add_box(g, {0.8, -2.5}, {0.9, 2.5});
  inflate(g, 0.15, 0.55);
  const Drive run = drive(g, {0, 0, 0}, kPath, 150);
  // The first lethal cell's centre is at 0.825: the robot stays out of its inscribed band,
  // having driven up to it (and stays there: a path through a wall is the global planner's
  // to change).
  EXPECT_LT(run.robot.x, 0.825 - 0.15 + 0.025);
  EXPECT_GT(run.robot.x, 0.5);
}

TEST(DwaScenes, GoesThroughAGap) {
  OccupancyGrid g = scene();
  add_box(g, {1.0, -2.5}, {1.1, -0.35});
  add_box(g, {1.0, 0.35}, {1.1, 2.5});
  inflate(g, 0.15, 0.55);
  const Drive run = drive(g, {0, 0, 0}, kPath, 300);
  EXPECT_GT(run.robot.x, 2.0);
}

// A pillar ahead with the path the global planner would draw around it, 0.45 m off its
// centre: cutting the path's corners leads toward the pillar's inscribed band.
TEST(DwaScenes, PillarAheadIsPassedAlongTheDetour) {
  OccupancyGrid g = scene();
  add_disc(g, {1.0, 0.0}, 0.15);
  inflate(g, 0.15, 0.55);
  std::vector<PlanarPose> detour = straight_path({0, 0}, {0.6, -0.45});
  for (const auto& leg : {straight_path({0.6, -0.45}, {1.4, -0.45}),
                          straight_path({1.4, -0.45}, {2.0, 0.0}), straight_path({2, 0}, {4, 0})})
    detour.insert(detour.end(), leg.begin() + 1, leg.end());
  const Drive run = drive(g, {0, 0, 0}, detour, 400);
  EXPECT_GT(run.robot.x, 3.0);
}

// A sudden pillar on the path (not yet planned around): with Nav2's weights PathDist holds the
// robot on the path, so it stops before the inscribed band instead of swerving; never into it.
TEST(DwaScenes, PillarOnThePathStopsBeforeIt) {
  OccupancyGrid g = scene();
  add_disc(g, {1.0, 0.1}, 0.15);
  inflate(g, 0.15, 0.55);
  const Drive run = drive(g, {0, 0, 0}, kPath, 200);
  EXPECT_GT(run.robot.x, 0.5);
  EXPECT_LT(run.robot.x, 1.0);
}

TEST(DwaScenes, CorridorBesideThePath) {
  OccupancyGrid g = scene();
  add_box(g, {0.3, 0.4}, {3.0, 0.5});
  add_box(g, {0.3, -0.5}, {3.0, -0.4});
  inflate(g, 0.15, 0.55);
  const Drive run = drive(g, {0, 0.05, 0.2}, kPath, 300);
  EXPECT_GT(run.robot.x, 3.0);
  EXPECT_LT(std::abs(run.robot.y), 0.2);
}

TEST(DwaScenes, BoxedInStopsAndRotatesTowardThePath) {
  OccupancyGrid g = scene();
  for (double a = 0; a < 2 * M_PI; a += 0.05)
    add_disc(g, {0.25 * std::cos(a), 0.25 * std::sin(a)}, 0.04);
  inflate(g, 0.15, 0.55);
  DwaPlanner dwa{DwaParams{}};
  const auto left = straight_path({0, 0}, {0, 2});
  DwaResult r = dwa.plan({0, 0, 0}, {0.1, 0}, g, left, std::nullopt);
  EXPECT_TRUE(r.rotate_in_place);
  EXPECT_EQ(r.admissible, 0);
  EXPECT_EQ(r.rejected, 400);
  EXPECT_EQ(r.command.v, 0.0);
  EXPECT_NEAR(r.command.omega, 0.15, kTol);  // toward +y, as fast as the window allows
  r = dwa.plan({0, 0, 0}, {0.1, 0}, g, straight_path({0, 0}, {0, -2}), std::nullopt);
  EXPECT_TRUE(r.rotate_in_place);
  EXPECT_NEAR(r.command.omega, -0.15, kTol);
  EXPECT_EQ(r.trajectory.size(), 34u);
}

TEST(DwaScenes, HeadsTowardTheGoalInFreeSpace) {
  const OccupancyGrid g = scene();
  const auto path = straight_path({0, 0}, {2, 1});
  DwaPlanner dwa{DwaParams{}};
  const DwaResult first = dwa.plan({0, 0, 0}, {}, g, path, Eigen::Vector2d(2, 1));
  EXPECT_FALSE(first.rotate_in_place);
  EXPECT_EQ(first.admissible, 400);
  EXPECT_GT(first.command.omega, 0.0);  // the goal is to the left
  EXPECT_GT(first.command.v, 0.0);
  const Drive run = drive(g, {0, 0, 0}, path, 250);
  EXPECT_LT((Eigen::Vector2d(run.robot.x, run.robot.y) - Eigen::Vector2d(2, 1)).norm(), 0.1);
  EXPECT_EQ(run.rotations, 0);
}

TEST(DwaPlanner, RefusesAGridWithoutCostsAnEmptyPathAndACoarseStep) {
  DwaPlanner dwa{DwaParams{}};
  OccupancyGrid g = scene();
  EXPECT_THROW(dwa.plan({}, {}, g, {}, std::nullopt), Error);
  g.cost.clear();
  EXPECT_THROW(dwa.plan({}, {}, g, kPath, std::nullopt), Error);
  DwaParams p;
  p.time_step = 0.5;
  g = free_grid(100, 100, 0.05, -1, -2.5);
  EXPECT_THROW(DwaPlanner{p}.plan({}, {}, g, kPath, std::nullopt), Error);
}

}  // namespace
}  // namespace plexus::planners
