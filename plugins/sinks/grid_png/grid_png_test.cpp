// grid_png_test.cpp — the grid picture read back with cv::imread: its size, the colour at an
// occupied, a free, an inscribed and an unknown cell, on the path, at the robot and on its trail;
// every `every`-th frame written; bad inputs refused.
#include "grid_render.hpp"

#include <cstdlib>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sinks {
namespace {

using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

constexpr int kScale = 4;

// 40 x 40 cells of 0.1 m from (-2, -2): unknown, with a free block, an obstacle and its
// inscribed neighbour.
plexus::OccupancyGrid grid() {
  plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(40, 40, 0.1, -2.0, -2.0);
  g.cost.assign(g.cells.size(), plexus::cost::kUnknown);
  for (int y = 5; y < 35; ++y)
    for (int x = 2; x < 34; ++x) {
      g.cells[g.index(x, y)] = 0;
      g.cost[g.index(x, y)] = plexus::cost::kFree;
    }
  g.cells[g.index(30, 30)] = 100;
  g.cost[g.index(30, 30)] = plexus::cost::kLethal;
  g.cost[g.index(31, 30)] = plexus::cost::kInscribed;
  return g;
}

// The colour at the centre of cell (x, y): y up, so row (height - 1 - y).
cv::Vec3b at_cell(const cv::Mat& img, int x, int y) {
  return img.at<cv::Vec3b>((40 - 1 - y) * kScale + kScale / 2 - 1, x * kScale + kScale / 2 - 1);
}

std::string text(const cv::Vec3b& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         ")";
}

plexus::Pose pose_at(double x, double y, double yaw) {
  plexus::Pose p;
  p.world_from_sensor.translate(Eigen::Vector3d(x, y, 0));
  p.world_from_sensor.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  p.sensor_frame_id = "base";
  return p;
}

// A cell's centre in world metres.
Eigen::Vector2d centre(int x, int y) { return grid().centre(x, y); }

#define EXPECT_COLOUR(img, x, y, colour) \
  EXPECT_EQ(text(at_cell(img, x, y)), text(colour)) << "cell (" << (x) << ", " << (y) << ")"

TEST(GridPngStage, TheCellsThePathAndTheRobot) {
  ScratchDir dir;
  StageHarness sink("grid_png", "{path: map, scale: 4}", dir.path());
  sink.set_input("grid", grid());
  plexus::Path path;  // along row 20, cells 5 .. 15
  for (int x = 5; x <= 15; ++x) path.poses.push_back({centre(x, 20).x(), centre(x, 20).y(), 0});
  sink.set_input("path", path);
  sink.set_input("pose", pose_at(centre(25, 10).x(), centre(25, 10).y(), M_PI / 2));
  plexus::Goal goal;
  goal.pose = {centre(8, 30).x(), centre(8, 30).y(), 0};
  sink.set_input("goal", goal);
  sink.run();
  sink.finish();
  if (const char* keep = std::getenv("GRID_PNG_KEEP"))  // to look at the picture
    std::filesystem::copy_file(dir / "map" / "frame_000000.png", keep,
                               std::filesystem::copy_options::overwrite_existing);
  const cv::Mat img = cv::imread((dir / "map" / "frame_000000.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 40 * kScale);
  EXPECT_EQ(img.rows, 40 * kScale);
  EXPECT_COLOUR(img, 30, 30, grid_colour::kOccupied);
  EXPECT_COLOUR(img, 31, 30, grid_colour::kInscribed);
  EXPECT_COLOUR(img, 20, 25, grid_colour::kFree);
  EXPECT_COLOUR(img, 37, 20, grid_colour::kUnknown);
  EXPECT_COLOUR(img, 10, 20, grid_colour::kPath);
  EXPECT_COLOUR(img, 25, 10, grid_colour::kRobot);
  EXPECT_COLOUR(img, 8, 30, grid_colour::kGoal);
  EXPECT_EQ(sink.results().counters().at("pictures"), 1);
}

TEST(GridPngStage, EveryNthFrameWithTheTrails) {
  ScratchDir dir;
  StageHarness sink("grid_png", "{every: 2, scale: 4}", dir.path());
  for (int i = 0; i < 3; ++i) {
    sink.set_input("grid", grid());
    sink.set_input("pose", pose_at(centre(10 + 5 * i, 10).x(), centre(10, 10).y(), 0));
    plexus::Odometry truth;
    truth.frame_id = "world";
    plexus::OdometrySample s;
    s.pose = pose_at(centre(10 + 5 * i, 25).x(), centre(10, 25).y(), 0).world_from_sensor;
    truth.samples.push_back(s);
    sink.set_input("truth", truth);
    sink.run();
  }
  sink.finish();
  EXPECT_TRUE(std::filesystem::exists(dir / "grid" / "frame_000000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "grid" / "frame_000001.png"));
  const cv::Mat img = cv::imread((dir / "grid" / "frame_000002.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_COLOUR(img, 20, 10, grid_colour::kRobot);       // where it is
  EXPECT_COLOUR(img, 12, 10, grid_colour::kRobotTrail);  // where it was (frame 1 not drawn)
  EXPECT_COLOUR(img, 12, 25, grid_colour::kTruth);       // the true pose's trail
  EXPECT_COLOUR(img, 21, 26, grid_colour::kFree);        // inside the truth's ring
}

TEST(GridPngStage, AnInputInAnotherFrameIsRefused) {
  ScratchDir dir;
  StageHarness sink("grid_png", "{}", dir.path());
  sink.set_input("grid", grid());
  plexus::Path path;
  path.frame_id = "odom";
  sink.set_input("path", path);
  try {
    sink.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'path' is in frame 'odom' but the grid is in "
                                         "'world'"),
              std::string::npos)
        << e.what();
  }
}

TEST(GridRender, RefusesACostOfTheWrongSize) {
  plexus::OccupancyGrid g = grid();
  g.cost.pop_back();
  EXPECT_THROW(render_grid(GridScene(g), {}), plexus::Error);
}

TEST(GridRender, ScaleBarLengths) {
  EXPECT_DOUBLE_EQ(scale_bar_metres(1.0), 1.0);
  EXPECT_DOUBLE_EQ(scale_bar_metres(4.9), 2.0);
  EXPECT_DOUBLE_EQ(scale_bar_metres(0.7), 0.5);
  EXPECT_DOUBLE_EQ(scale_bar_metres(12.0), 10.0);
}

}  // namespace
}  // namespace plexus::sinks
