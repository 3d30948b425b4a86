// Tests of the astar_grid plugin's stages: the planner's path, its replanning rule and status
// counters, and the Moving AI and ROS map sources run as a pipeline would.
#include <gtest/gtest.h>

#include <cmath>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

using plexus::testing::StageHarness;

// 10 x 10 free cells of 0.5 m, origin (-1, -1).
OccupancyGrid open_grid() {
  OccupancyGrid g = OccupancyGrid::unknown(10, 10, 0.5, -1.0, -1.0);
  std::fill(g.cells.begin(), g.cells.end(), 0);
  return g;
}

Pose start_at(double x, double y) {
  Pose p;
  p.world_from_sensor = Eigen::Isometry3d::Identity();
  p.world_from_sensor.translation() = Eigen::Vector3d(x, y, 0.3);
  return p;
}

Goal goal_at(double x, double y, int index = 0) {
  Goal g;
  g.pose = {x, y, 1.0};
  g.index = index;
  return g;
}

std::int64_t counter(StageHarness& s, const std::string& name) {
  const auto& c = s.results().counters();
  return c.count(name) ? c.at(name) : 0;
}

TEST(AStarGridStage, PlansAStraightPathInMetres) {
  StageHarness s("astar_grid");
  s.set_input("grid", open_grid());
  s.set_input("start", start_at(-0.75, -0.75));  // cell (0, 0)
  s.set_input("goal", goal_at(3.75, -0.75));     // cell (9, 0)
  s.run();
  const auto path = s.output<Path>("path");
  ASSERT_TRUE(path);
  ASSERT_EQ(path->poses.size(), 10u);
  EXPECT_NEAR(path->length, 4.5, 1e-12);
  EXPECT_NEAR(path->cost, 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(path->poses.back().yaw, 1.0);  // the goal's
  EXPECT_DOUBLE_EQ(path->poses[3].yaw, 0.0);      // along +x
  EXPECT_EQ(path->frame_id, "world");
  EXPECT_EQ(counter(s, "plans"), 1);
  EXPECT_EQ(counter(s, "status.found"), 1);
}

TEST(AStarGridStage, WithoutAGoalItPlansNothingThenPlansWhenOneArrives) {
  StageHarness s("astar_grid");
  s.set_input("grid", open_grid());
  s.set_input("start", start_at(-0.75, -0.75));
  s.run();
  EXPECT_FALSE(s.has_output("path"));
  EXPECT_FALSE(s.has_output("subgoals"));
  EXPECT_EQ(counter(s, "no_goal"), 1);
  EXPECT_EQ(counter(s, "plans"), 0);
  s.set_input("goal", goal_at(3.75, -0.75));
  s.run();
  ASSERT_TRUE(s.output<Path>("path"));
  EXPECT_EQ(counter(s, "plans"), 1);
}

TEST(AStarGridStage, SubgoalsAreTheStraightSegmentsEnds) {
  StageHarness s("astar_grid");
  s.set_input("grid", open_grid());
  s.set_input("start", start_at(-0.75, -0.75));  // cell (0, 0), yaw 0
  s.set_input("goal", goal_at(3.75, -0.75));     // cell (9, 0), yaw 1
  s.run();
  const auto sub = s.output<Path>("subgoals");
  ASSERT_TRUE(sub);
  // One straight segment: start, its end with yaw 0, then the goal's yaw.
  ASSERT_EQ(sub->poses.size(), 3u);
  EXPECT_DOUBLE_EQ(sub->poses[1].x, 3.75);
  EXPECT_DOUBLE_EQ(sub->poses[1].yaw, 0.0);
  EXPECT_DOUBLE_EQ(sub->poses[2].yaw, 1.0);
  EXPECT_NEAR(sub->length, 4.5, 1e-12);
}

TEST(AStarGridStage, TheHeadingLatticeTurnsInPlaceAndCountsTurnsInTheCost) {
  StageHarness s("astar_grid",
                 "{motion_model: heading_lattice, turn_cost: 0.3, goal_heading: match}");
  s.set_input("grid", open_grid());
  s.set_input("start", start_at(-0.75, -0.75));  // cell (0, 0), facing +x
  Goal g = goal_at(-0.75, 3.75);                 // cell (0, 9), straight up
  g.pose.yaw = M_PI / 2;
  s.set_input("goal", g);
  s.run();
  const auto path = s.output<Path>("path");
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->length, 4.5, 1e-12);
  EXPECT_NEAR(path->cost, 4.5 + 2 * 0.3, 1e-12);  // two 45° turns
  const auto sub = s.output<Path>("subgoals");
  ASSERT_TRUE(sub);
  // Start (yaw 0), turn in place to +y, walk to the goal.
  ASSERT_EQ(sub->poses.size(), 3u);
  EXPECT_DOUBLE_EQ(sub->poses[1].x, sub->poses[0].x);
  EXPECT_NEAR(sub->poses[1].yaw, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(sub->poses[2].y, 3.75);
  EXPECT_ANY_THROW(StageHarness("astar_grid", "{headings: 6}"));
}

TEST(AStarGridStage, KeepsThePathUntilTheGoalChangesOrANewGridBlocksIt) {
  StageHarness s("astar_grid");
  OccupancyGrid g = open_grid();
  s.set_input("grid", g);
  s.set_input("start", start_at(-0.75, -0.75));
  s.set_input("goal", goal_at(3.75, -0.75));
  s.run();
  const auto first = s.output<Path>("path");
  s.set_input("start", start_at(-0.25, -0.75));  // moved along, the same grid
  s.set_input("goal", goal_at(3.75, -0.75));
  s.run();
  EXPECT_EQ(s.output<Path>("path"), first);
  EXPECT_EQ(counter(s, "kept"), 1);

  OccupancyGrid elsewhere = g;  // a new grid that leaves the path free: kept
  elsewhere.cells[elsewhere.index(5, 5)] = 100;
  s.set_input("grid", elsewhere);
  s.run();
  EXPECT_EQ(s.output<Path>("path"), first);
  EXPECT_EQ(counter(s, "kept"), 2);

  OccupancyGrid blocked = g;  // an obstacle on the path: replanned around it
  blocked.cells[blocked.index(5, 0)] = 100;
  s.set_input("grid", blocked);
  s.run();
  const auto around = s.output<Path>("path");
  EXPECT_NE(around, first);
  EXPECT_EQ(counter(s, "replans_blocked"), 1);
  // From (1, 0) around (5, 0) without cutting its corners: 6 straight moves, 2 diagonals.
  EXPECT_NEAR(around->length, 0.5 * (6 + 2 * std::sqrt(2.0)), 1e-12);

  s.set_input("goal", goal_at(-0.75, 3.75, 1));
  s.run();
  EXPECT_EQ(counter(s, "plans"), 3);
}

TEST(AStarGridStage, UnreachableOrBlockedEndsEmitNoPathAndCountWhy) {
  StageHarness s("astar_grid");
  OccupancyGrid g = open_grid();
  for (int y = 0; y < 10; ++y) g.cells[g.index(4, y)] = 100;  // a full wall
  s.set_input("grid", g);
  s.set_input("start", start_at(-0.75, -0.75));
  s.set_input("goal", goal_at(3.75, -0.75));
  s.run();
  EXPECT_FALSE(s.has_output("path"));
  EXPECT_EQ(counter(s, "status.no_path"), 1);
  s.set_input("goal", goal_at(1.25, 0.0, 1));  // on the wall
  s.run();
  EXPECT_EQ(counter(s, "status.goal_blocked"), 1);
  s.set_input("goal", goal_at(50.0, 0.0, 2));
  s.run();
  EXPECT_EQ(counter(s, "status.goal_outside"), 1);
  Pose wrong = start_at(0, 0);
  wrong.frame_id = "odom";
  s.set_input("start", wrong);
  EXPECT_THROW(s.run(), plexus::Error);
}

TEST(AStarGridStage, UsesTheCostmapWhenTheGridHasOne) {
  OccupancyGrid g = open_grid();
  g.cost.assign(g.cells.size(), 0);
  for (int x = 0; x < 9; ++x) g.cost[g.index(x, 1)] = 200;  // a costly row, open at x = 9
  g.cost[g.index(9, 1)] = cost::kInscribed;                 // inscribed: blocked by default
  StageHarness s("astar_grid", "{cost_weight: 0}");
  s.set_input("grid", g);
  s.set_input("start", start_at(-0.75, -0.75));
  s.set_input("goal", goal_at(-0.75, 0.25));  // cell (0, 2): crosses the costly row
  s.run();
  EXPECT_NEAR(s.output<Path>("path")->cost, 1.0, 1e-12);
  StageHarness w("astar_grid", "{cost_weight: 2}");
  w.set_input("grid", g);
  w.set_input("start", start_at(-0.75, -0.75));
  w.set_input("goal", goal_at(-0.75, 0.25));
  w.run();
  EXPECT_NEAR(w.output<Path>("path")->cost, 0.5 * ((1 + 2 * 200 / 252.0) + 1), 1e-12);
}

TEST(MovingAiStages, ThePlannerMatchesTheScenariosOptima) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "movingai");
  StageHarness map("movingai_map", "{path: " + (dir / "arena.map").string() +
                                       ", resolution: 0.5}");
  StageHarness scen("movingai_scen", "{path: " + (dir / "arena.map.scen").string() +
                                         ", resolution: 0.5}");
  StageHarness planner("astar_grid");
  int n = 0;
  for (;; ++n) {
    map.run();
    scen.run();
    if (scen.ended()) break;
    planner.set_input("grid", map.output<OccupancyGrid>("grid"));
    planner.set_input("goal", scen.output<Goal>("goal"));
    planner.set_input("start", scen.output<Pose>("start"));
    planner.run();
    const double optimal = scen.results().series().at("optimal").values().back();
    ASSERT_TRUE(planner.has_output("path")) << n;
    EXPECT_NEAR(planner.output<Path>("path")->length, optimal, 1e-4) << "query " << n;
  }
  EXPECT_EQ(n, 130);
  EXPECT_EQ(planner.results().counters().at("plans"), 130);
}

TEST(RosMapStage, EmitsTheWillowGarageMap) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "rosmaps");
  StageHarness s("ros_map", "{path: " + (dir / "willow_full" / "map.yaml").string() + "}");
  s.run();
  const auto g = s.output<OccupancyGrid>("grid");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->width, 1165);
  EXPECT_EQ(g->height, 945);
  s.run();
  EXPECT_EQ(s.output<OccupancyGrid>("grid"), g);  // the same value every tick
  const std::string bad = plexus::testing::params_error(
      "ros_map", "{path: " + (dir / "willow_full" / "willow-pr2-5cm.world").string() + "}");
  EXPECT_NE(bad, "");
}

}  // namespace
}  // namespace plexus::planners
