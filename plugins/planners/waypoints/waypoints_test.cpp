// waypoints_test.cpp — the goal advances when the robot is within tolerance, stays the last
// one after the end, and a bad list is a parameter error.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace {

using plexus::testing::StageHarness;

plexus::Pose at(double x, double y, double stamp) {
  plexus::Pose p;
  p.world_from_sensor.translation() = Eigen::Vector3d(x, y, 0);
  p.stamp = stamp;
  return p;
}

TEST(Waypoints, AdvancesWhenReachedAndStaysOnTheLast) {
  StageHarness w("waypoints", "{waypoints: [1, 0, 1, 2], tolerance: 0.3}");
  auto goal_at = [&](double x, double y, double stamp) {
    w.set_input("pose", at(x, y, stamp));
    w.run();
    return *w.output<plexus::Goal>("goal");
  };
  plexus::Goal g = goal_at(0, 0, 0.0);
  EXPECT_EQ(g.index, 0);
  EXPECT_EQ(g.count, 2);
  EXPECT_DOUBLE_EQ(g.pose.x, 1.0);
  EXPECT_FALSE(g.all_reached);
  g = goal_at(0.75, 0.1, 1.0);  // 0.27 m off: reached
  EXPECT_EQ(g.index, 1);
  EXPECT_DOUBLE_EQ(g.pose.y, 2.0);
  EXPECT_NEAR(g.pose.yaw, M_PI / 2, 1e-12);  // heading from waypoint 0
  g = goal_at(1.0, 1.5, 2.0);  // 0.5 m off: not yet
  EXPECT_EQ(g.index, 1);
  EXPECT_FALSE(g.all_reached);
  g = goal_at(1.1, 1.9, 3.0);
  EXPECT_EQ(g.index, 1);
  EXPECT_TRUE(g.all_reached);
  EXPECT_EQ(w.results().counters().at("reached"), 2);
  EXPECT_EQ(std::get<double>(w.results().summaries().at("reached_0_s")), 1.0);
  EXPECT_EQ(std::get<double>(w.results().summaries().at("reached_1_s")), 3.0);
  EXPECT_EQ(std::get<double>(w.results().summaries().at("all_reached")), 1.0);
}

TEST(Waypoints, ReadsTheListFromAFile) {
  plexus::testing::ScratchDir dir;
  std::ofstream(dir / "tour.txt") << "# x y\n1.5 2\n\n-3 4.25\n";
  StageHarness w("waypoints", "{file: " + (dir / "tour.txt").string() + "}");
  w.set_input("pose", at(0, 0, 0));
  w.run();
  const auto g = w.output<plexus::Goal>("goal");
  EXPECT_EQ(g->count, 2);
  EXPECT_DOUBLE_EQ(g->pose.x, 1.5);
  std::ofstream(dir / "bad.txt") << "1 2\n3 x\n";
  EXPECT_NE(plexus::testing::error_of([&] {
              StageHarness b("waypoints", "{file: " + (dir / "bad.txt").string() + "}");
            }).find("bad.txt:2: expected 'x y'"),
            std::string::npos);
  EXPECT_NE(plexus::testing::error_of([&] {
              StageHarness b("waypoints", "{waypoints: [1, 2], file: " +
                                              (dir / "tour.txt").string() + "}");
            }).find("exactly one of the two"),
            std::string::npos);
}

TEST(Waypoints, AnOddOrEmptyListIsAParameterError) {
  EXPECT_NE(plexus::testing::error_of([] { StageHarness w("waypoints", "{waypoints: [1, 2, 3]}"); })
                .find("an even, non-zero count of numbers, not 3"),
            std::string::npos);
  EXPECT_NE(plexus::testing::error_of([] { StageHarness w("waypoints", "{}"); }).find("waypoints"),
            std::string::npos);
}

}  // namespace
