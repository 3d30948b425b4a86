// heightmap_png_test.cpp — the heightmap picture read back with cv::imread: a point's cell in
// the colour scale's value for its height, no-data white, the floor rectangle's outline blue,
// its inliers green, an impingement red, the path green, a subgoal yellow, P_entry teal, the
// costmap panel's obstacle white and inflation grey; every `every`-th frame written; inputs in
// another frame, an unwritable folder and bad parameters refused.
#include "heightmap_render.hpp"

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "plexus/error.hpp"
#include "plexus/frame_files.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sinks {
namespace {

using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

// Region [0, 4] x [0, 2] m in 0.1 m cells (40 x 20), 4 px a cell.
constexpr double kCell = 0.1;
constexpr int kScale = 4, kWidth = 40, kHeight = 20;
const char* kParams = "{cell: 0.1, scale: 4, region: [0, 0, 4, 2], z_min: 0, z_max: 1, marker_radius: 0.12}";

std::string text(const cv::Vec3b& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         ")";
}

// The colour at the centre of cell (x, y) of the panel `panel` (0 heightmap, 1 costmap).
cv::Vec3b at_cell(const cv::Mat& img, int x, int y, int panel = 0) {
  return img.at<cv::Vec3b>((kHeight - 1 - y) * kScale + kScale / 2,
                           panel * kWidth * kScale + x * kScale + kScale / 2);
}
// A cell's centre, m.
double centre(int i) { return (i + 0.5) * kCell; }

#define EXPECT_COLOUR(img, x, y, colour, ...)                                     \
  EXPECT_EQ(text(at_cell(img, x, y, ##__VA_ARGS__)), text(colour)) << "cell (" << (x) << ", " \
                                                                   << (y) << ")"

void add(plexus::Cloud& c, double x, double y, double z) {
  c.points.push_back(pcl::PointXYZ(float(x), float(y), float(z)));
}

// Ground points (z 0) on row 3, a point 0.6 m up at cell (5, 15), two heights in cell (8, 15)
// (the higher one counts), the floor 0.25 m up over cells 20..29 x 5..14.
plexus::Cloud scene_cloud() {
  plexus::Cloud c;
  c.frame_id = "ground";
  for (int x = 0; x < 10; ++x) add(c, centre(x), centre(3), 0.0);
  add(c, centre(5), centre(15), 0.6);
  add(c, centre(8), centre(15), 0.2);
  add(c, centre(8) + 0.02, centre(15), 0.8);
  for (int x = 20; x < 30; ++x)
    for (int y = 5; y < 15; ++y) add(c, centre(x), centre(y), 0.25);
  return c;
}

plexus::approximators::FloorRectangle floor_rectangle() {
  plexus::approximators::FloorRectangle f;
  f.found = true;
  f.cx = 2.5, f.cy = 1.0, f.yaw = 0.0, f.length = 1.0, f.width = 1.0, f.height = 0.25;
  f.plane = Eigen::Vector4d(0, 0, 1, -0.25);
  // Counter-clockwise from (+length/2, -width/2), as rectangle_corners gives them.
  f.corners = {Eigen::Vector2d(3.0, 0.5), Eigen::Vector2d(3.0, 1.5), Eigen::Vector2d(2.0, 1.5),
               Eigen::Vector2d(2.0, 0.5)};
  f.edge = 2;  // the side x = 2.0, facing the robot at smaller x
  f.edge_a = f.corners[2];
  f.edge_b = f.corners[3];
  f.frame_id = "ground";
  return f;
}

plexus::Path path_along_row(int row, const std::string& frame = "ground") {
  plexus::Path p;
  p.frame_id = frame;
  p.poses = {{centre(2), centre(row), 0.0}, {centre(15), centre(row), 0.0}};
  return p;
}

cv::Mat read(const std::filesystem::path& file) {
  return cv::imread(file.string(), cv::IMREAD_COLOR);
}

TEST(HeightmapPngStage, HeightsNoDataAndTheOverlays) {
  ScratchDir dir;
  StageHarness sink("heightmap_png", kParams, dir.path());
  sink.set_input("cloud", scene_cloud());
  sink.set_input("floor", floor_rectangle());
  plexus::Cloud impinging;
  impinging.frame_id = "ground";
  add(impinging, centre(27), centre(12), 0.5);
  sink.set_input("impingements", impinging);
  sink.set_input("path", path_along_row(8));
  plexus::Path subgoals;
  subgoals.frame_id = "ground";
  subgoals.poses = {{centre(12), centre(13), 0.0}};  // below the caption
  sink.set_input("subgoals", subgoals);
  plexus::Goal entry;
  entry.frame_id = "ground";
  entry.pose = {centre(14), centre(12), 0.0};
  sink.set_input("entry", entry);
  sink.run();
  sink.finish();
  const cv::Mat img = read(dir / "heightmap" / "frame_000000.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, kHeight * kScale);
  EXPECT_GT(img.cols, kWidth * kScale);  // the colour bar beside the map
  EXPECT_COLOUR(img, 5, 3, height_colour(0.0, 0, 1));
  EXPECT_COLOUR(img, 5, 15, height_colour(0.6, 0, 1));
  EXPECT_COLOUR(img, 8, 15, height_colour(0.8, 0, 1));  // the cell's highest point
  EXPECT_NE(text(height_colour(0.6, 0, 1)), text(height_colour(0.0, 0, 1)));
  EXPECT_COLOUR(img, 35, 3, heightmap_colour::kNoData);
  EXPECT_COLOUR(img, 24, 10, heightmap_colour::kFloorInlier);
  EXPECT_COLOUR(img, 27, 12, heightmap_colour::kImpingement);
  // The outline runs along cell boundaries y = 0.5 and 1.5 m: the pixel on the line x = 2.5 m.
  EXPECT_EQ(text(img.at<cv::Vec3b>((kHeight - 5) * kScale, 25 * kScale)),
            text(heightmap_colour::kRectangle));
  EXPECT_EQ(text(img.at<cv::Vec3b>((kHeight - 8) * kScale, 20 * kScale)),
            text(heightmap_colour::kDoorwayEdge));  // x = 2.0 m, the doorway side
  EXPECT_COLOUR(img, 10, 8, heightmap_colour::kPath);
  EXPECT_COLOUR(img, 12, 13, heightmap_colour::kSubgoal);
  EXPECT_COLOUR(img, 14, 12, heightmap_colour::kEntry);
  EXPECT_EQ(sink.results().counters().at("pictures"), 1);
}

TEST(HeightmapPngStage, TheCostmapPanel) {
  ScratchDir dir;
  StageHarness sink("heightmap_png", kParams, dir.path());
  sink.set_input("cloud", scene_cloud());
  plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(40, 20, 0.1, 0.0, 0.0);
  g.frame_id = "ground";
  g.cells.assign(g.cells.size(), 0);
  g.cost.assign(g.cells.size(), plexus::cost::kFree);
  g.cells[g.index(30, 4)] = 100;
  g.cost[g.index(30, 4)] = plexus::cost::kLethal;
  g.cost[g.index(31, 4)] = 100;
  sink.set_input("grid", g);
  sink.set_input("path", path_along_row(8));
  sink.run();
  const cv::Mat img = read(dir / "heightmap" / "frame_000000.png");
  ASSERT_FALSE(img.empty());
  EXPECT_GE(img.cols, 2 * kWidth * kScale);
  EXPECT_COLOUR(img, 30, 4, heightmap_colour::kCostObstacle, 1);
  EXPECT_COLOUR(img, 31, 4, heightmap_colour::kCostInflated, 1);
  EXPECT_COLOUR(img, 33, 4, heightmap_colour::kCostFree, 1);
  EXPECT_COLOUR(img, 10, 8, heightmap_colour::kPath, 1);  // overlays on both panels
  EXPECT_COLOUR(img, 10, 8, heightmap_colour::kPath, 0);
}

TEST(HeightmapPngStage, EveryNthFrame) {
  ScratchDir dir;
  StageHarness sink("heightmap_png", "{every: 3, path: pictures}", dir.path());
  for (int i = 0; i < 7; ++i) {
    sink.set_input("cloud", scene_cloud());
    sink.run();
  }
  sink.finish();
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(std::filesystem::exists(dir / "pictures" / plexus::frame_file_name(i, "png")),
              i % 3 == 0)
        << "frame " << i;
  EXPECT_EQ(sink.results().counters().at("pictures"), 3);
}

TEST(HeightmapPngStage, TheAutomaticRegionCoversTheCloud) {
  ScratchDir dir;
  StageHarness sink("heightmap_png", "{cell: 0.1, margin: 0, scale: 1}", dir.path());
  plexus::Cloud c;
  c.frame_id = "ground";
  add(c, 0.0, 0.0, 0.0);
  add(c, 3.0, 1.0, 0.0);
  sink.set_input("cloud", c);
  sink.run();
  const cv::Mat img = read(dir / "heightmap" / "frame_000000.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, 10);
}

TEST(HeightmapPngStage, AnInputInAnotherFrameIsRefused) {
  ScratchDir dir;
  StageHarness sink("heightmap_png", kParams, dir.path());
  sink.set_input("cloud", scene_cloud());
  sink.set_input("path", path_along_row(8, "world"));
  try {
    sink.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'path' is in frame 'world' but the cloud is in "
                                         "'ground'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "heightmap" / "frame_000000.png"));
}

TEST(HeightmapPngStage, AnUnwritableFolderIsAClearError) {
  ScratchDir dir;
  // A file where the folder should be: configure cannot create it.
  std::ofstream(dir / "taken") << "x";
  EXPECT_THROW(StageHarness("heightmap_png", "{path: taken/pictures}", dir.path()),
               plexus::ParamError);
  // The folder gone after configure (replaced by a file): the write fails, naming the file.
  StageHarness sink("heightmap_png", "{path: pictures}", dir.path());
  std::filesystem::remove_all(dir / "pictures");
  std::ofstream(dir / "pictures") << "x";
  sink.set_input("cloud", scene_cloud());
  try {
    sink.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("heightmap_png"), std::string::npos) << what;
    EXPECT_NE(what.find("frame_000000"), std::string::npos) << what;
  }
}

TEST(HeightmapPngStage, BadParametersAreRefused) {
  ScratchDir dir;
  EXPECT_THROW(StageHarness("heightmap_png", "{region: [0, 0, 1]}", dir.path()),
               plexus::ParamError);
  EXPECT_THROW(StageHarness("heightmap_png", "{region: [1, 0, 0, 1]}", dir.path()),
               plexus::ParamError);
  EXPECT_THROW(StageHarness("heightmap_png", "{z_min: 1, z_max: 1}", dir.path()),
               plexus::ParamError);
}

TEST(HeightmapRender, ARegionOverMaxCellsIsAnError) {
  plexus::Cloud c;
  add(c, 0, 0, 0);
  add(c, 100, 0, 0);
  HeightmapScene scene(c);
  HeightmapOptions o;  // 2 cm cells, 2000 a side at most: 100 m is 5000
  EXPECT_THROW(heightmap_region(scene, o), plexus::Error);
  plexus::Cloud empty;
  EXPECT_THROW(heightmap_region(HeightmapScene(empty), o), plexus::Error);
}

}  // namespace
}  // namespace plexus::sinks
