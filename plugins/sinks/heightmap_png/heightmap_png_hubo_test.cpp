// heightmap_png_hubo_test.cpp — the sink on seed 002's embedded scene: pipelines/hubo.yaml's
// own `picture` stage, run by the real CLI for the search and the first plan (21 frames, every
// 20th drawn); the picture holds the floor rectangle's blue outline and green inliers, the
// doorway edge, the path and its subgoals, P_entry at the scene's truth (3.15, -0.2) and the
// costmap with the vehicle's body.
//
//   ninja -C build heightmap_png_hubo_test plexus_cli && ctest --test-dir build -R HeightmapPngHubo
//   HEIGHTMAP_PNG_KEEP=/tmp/hubo.png ...   # to look at the picture
#include <cstdlib>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "heightmap_render.hpp"
#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace plexus::sinks {
namespace {

namespace fs = std::filesystem;

// The region drawn, 2 cm cells, 2 px a cell: P_entry's cell from these.
constexpr double kX0 = -1.0, kY0 = -2.5, kCell = 0.02;
constexpr int kScale = 2, kHeightCells = 250;
constexpr const char* kRegion = "picture.region=[-1.0, -2.5, 5.0, 2.5]";

int count(const cv::Mat& img, const cv::Rect& area, const cv::Vec3b& colour) {
  int n = 0;
  for (int r = area.y; r < area.y + area.height; ++r)
    for (int c = area.x; c < area.x + area.width; ++c) n += img.at<cv::Vec3b>(r, c) == colour;
  return n;
}

TEST(HeightmapPngHubo, TheSearchAndThePlanOnTheEmbeddedScene) {
  plexus::testing::ScratchDir dir;
  const auto r = test::run_process(
      {PLEXUS_EXE, "run", (fs::path(PLEXUS_TEST_SOURCE_DIR) / "pipelines" / "hubo.yaml").string(),
       "--out", (dir / "out").string(), "--frames", "21", "--quiet", "--set", "picture.every=20",
       "--set", kRegion});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "heightmap" / "frame_000000.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "heightmap" / "frame_000001.png"));
  const fs::path file = dir / "out" / "heightmap" / "frame_000020.png";
  if (const char* keep = std::getenv("HEIGHTMAP_PNG_KEEP"))
    fs::copy_file(file, keep, fs::copy_options::overwrite_existing);
  const cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const int panel = 300 * kScale;
  ASSERT_EQ(img.rows, kHeightCells * kScale);
  ASSERT_GT(img.cols, 2 * panel);  // the heightmap, the costmap, the colour bar
  const cv::Rect heightmap(0, 0, panel, img.rows), costmap(panel, 0, panel, img.rows);
  // The floor rectangle, ~0.5 x 1.2 m: its outline and the inliers inside.
  EXPECT_GT(count(img, heightmap, heightmap_colour::kRectangle), 500);
  EXPECT_GT(count(img, heightmap, heightmap_colour::kFloorInlier), 1000);
  EXPECT_GT(count(img, heightmap, heightmap_colour::kDoorwayEdge), 100);
  // The plan, on both panels.
  EXPECT_GT(count(img, heightmap, heightmap_colour::kPath), 100);
  EXPECT_GT(count(img, costmap, heightmap_colour::kPath), 100);
  EXPECT_GT(count(img, heightmap, heightmap_colour::kSubgoal), 20);
  // The vehicle's body is an obstacle on the costmap; far cells have no data.
  EXPECT_GT(count(img, costmap, heightmap_colour::kCostObstacle), 5000);
  EXPECT_GT(count(img, heightmap, heightmap_colour::kNoData), 10000);
  // P_entry's disc (the mission's, the median of 10 sightings) at the scene's truth (3.15,
  // -0.2): within 4 cm of it, the disc 6 cm.
  const int col = static_cast<int>((3.15 - kX0) / kCell) * kScale;
  const int row = (kHeightCells - 1 - static_cast<int>((-0.2 - kY0) / kCell)) * kScale;
  EXPECT_GT(count(img, cv::Rect(col - 4, row - 4, 9, 9), heightmap_colour::kEntry), 20);
}

}  // namespace
}  // namespace plexus::sinks
