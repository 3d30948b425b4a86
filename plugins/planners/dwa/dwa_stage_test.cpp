// dwa_stage_test.cpp — the dwa stage as a pipeline loads it, through StageHarness: ports, the
// last command as the window's velocity, the goal, parameter checks, results and errors.
//
//   build/tests/dwa_stage_test   (or ctest -R dwa_stage_test)
#include <cmath>

#include "dwa_scenes.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

using plexus::testing::StageHarness;

plexus::Pose pose_at(double x, double y, double yaw) {
  plexus::Pose p;
  p.world_from_sensor = Eigen::Translation3d(x, y, 0.0) *
                        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  p.sensor_frame_id = "base";
  p.stamp = 2.5;
  return p;
}

plexus::Path path_along_x() {
  plexus::Path path;
  for (int i = 0; i <= 60; ++i) path.poses.push_back({0.05 * i, 0.0, 0.0});
  path.length = 3.0;
  return path;
}

void set_inputs(StageHarness& stage, const plexus::Pose& pose) {
  stage.set_input("grid", free_grid(100, 100, 0.05, -1.0, -2.5));
  stage.set_input("path", path_along_x());
  stage.set_input("pose", pose);
}

TEST(DwaStage, CommandsWithinTheWindowOfItsLastCommand) {
  StageHarness stage("dwa", "{base_frame: base_link}");
  set_inputs(stage, pose_at(0, 0, 0));
  stage.run();
  auto cmd = stage.output<plexus::Twist>("cmd_vel");
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->frame_id, "base_link");
  EXPECT_EQ(cmd->stamp, 2.5);
  EXPECT_NEAR(cmd->linear.x(), 0.05, 1e-9);  // from rest: 0.5 m/s^2 over 0.1 s
  EXPECT_LE(std::abs(cmd->angular.z()), 0.15 + 1e-9);
  const auto traj = stage.output<plexus::Path>("trajectory");
  ASSERT_EQ(traj->poses.size(), 34u);
  EXPECT_EQ(traj->frame_id, "world");
  EXPECT_GT(traj->poses.back().x, 0.08);
  set_inputs(stage, pose_at(0.005, 0, 0));
  stage.run();
  cmd = stage.output<plexus::Twist>("cmd_vel");
  EXPECT_NEAR(cmd->linear.x(), 0.1, 1e-9);  // the window moved with the last command
  EXPECT_EQ(stage.results().counters().at("admissible"), 800);
  EXPECT_EQ(stage.results().counters().at("rejected"), 0);
  EXPECT_EQ(stage.results().series().at("v").values().size(), 2u);
  EXPECT_EQ(stage.results().series().at("omega").values().size(), 2u);
}

TEST(DwaStage, ZeroWithinTheGoalsTolerance) {
  StageHarness stage("dwa");
  set_inputs(stage, pose_at(1.9, 0.1, 0));
  plexus::Goal goal;
  goal.pose = {2.0, 0.0, 0.0};
  goal.tolerance = 0.2;
  stage.set_input("goal", goal);
  stage.run();
  const auto cmd = stage.output<plexus::Twist>("cmd_vel");
  EXPECT_EQ(cmd->linear.x(), 0.0);
  EXPECT_EQ(cmd->angular.z(), 0.0);
  EXPECT_TRUE(stage.output<plexus::Path>("trajectory")->poses.empty());
  EXPECT_EQ(stage.results().counters().at("goal_reached"), 1);
}

// The robot stands in the wall's inscribed band: every roll-out, rotations included, stays in
// or crosses it, so none is admissible.
TEST(DwaStage, CountsRotationsInPlaceWhenBoxedIn) {
  StageHarness stage("dwa");
  plexus::OccupancyGrid g = free_grid(100, 100, 0.05, -1.0, -2.5);
  add_box(g, {0.1, -2.5}, {0.2, 2.5});
  inflate(g, 0.15, 0.55);
  stage.set_input("grid", g);
  stage.set_input("path", path_along_x());
  stage.set_input("pose", pose_at(0, 0, 0));
  stage.run();
  EXPECT_EQ(stage.results().counters().at("rotate_in_place"), 1);
  EXPECT_EQ(stage.results().counters().at("admissible"), 0);
  EXPECT_GT(stage.results().counters().at("rejected_inscribed"), 0);
  EXPECT_EQ(stage.output<plexus::Twist>("cmd_vel")->linear.x(), 0.0);
}

TEST(DwaStage, RefusesAGridWithoutCostsAndFramesThatDiffer) {
  StageHarness stage("dwa");
  set_inputs(stage, pose_at(0, 0, 0));
  plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(10, 10, 0.05, 0, 0);
  stage.set_input("grid", g);
  EXPECT_THROW(stage.run(), plexus::Error);
  set_inputs(stage, pose_at(0, 0, 0));
  plexus::Path odom = path_along_x();
  odom.frame_id = "odom";
  stage.set_input("path", odom);
  EXPECT_THROW(stage.run(), plexus::Error);
}

TEST(DwaStage, ParameterChecks) {
  const std::string e = plexus::testing::params_error("dwa", "{min_vel_x: 0.5, max_vel_x: 0.2}");
  EXPECT_NE(e.find("must not exceed max_vel_x"), std::string::npos) << e;
  EXPECT_NE(plexus::testing::params_error("dwa", "{vx_samples: 1}"), "");
  EXPECT_EQ(plexus::testing::params_error("dwa", "{sim_time: 2.0, vx_samples: 10}"), "");
}

}  // namespace
}  // namespace plexus::planners
