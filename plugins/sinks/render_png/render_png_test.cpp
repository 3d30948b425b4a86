// render_png_test.cpp — a hand-made scene (a point-SSV and a line-SSV in front of a camera at
// a known pose): picture size, the SSVs' colours where they must be in both panels, phantoms
// not filled, `every`, file names in frame order, frame errors.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"
#include "plexus/types/robot.hpp"
#include "render_png.hpp"
#include "robot_render.hpp"

namespace plexus::sinks {
namespace {

namespace fs = std::filesystem;
using plexus::testing::file_names;
using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

// The camera 1 m above the world origin, looking along world x (optical z = world x,
// optical x = world -y, optical y = world -z).
plexus::Pose camera_pose() {
  plexus::Pose pose;
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  pose.world_from_sensor.linear() = r;
  pose.world_from_sensor.translation() = Eigen::Vector3d(0, 0, 1);
  pose.sensor_frame_id = "camera";
  return pose;
}

// Id 3: a point-SSV 2 m ahead, 0.5 m to the left, at camera height. Id 4: a line-SSV 1.5 m
// ahead, from 0.5 to 1 m to the right.
plexus::Obstacles scene_obstacles(plexus::ObstacleState state) {
  plexus::Obstacles obstacles;
  plexus::Obstacle point;
  point.id = 3;
  point.state = state;
  point.centroid = Eigen::Vector3d(2, 0.5, 1);
  point.point_ssvs.push_back({point.centroid, 0.1});
  plexus::Obstacle line;
  line.id = 4;
  line.state = state;
  line.centroid = Eigen::Vector3d(1.5, -0.75, 1);
  line.line_ssvs.push_back({Eigen::Vector3d(1.5, -0.5, 1), Eigen::Vector3d(1.5, -1.0, 1), 0.05});
  obstacles.objects = {point, line};
  return obstacles;
}

plexus::DepthImage flat_depth() {
  plexus::DepthImage depth;
  depth.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(2000));
  depth.depth_scale = 1000;
  depth.intrinsics = {525, 525, 319.5, 239.5};
  return depth;
}

cv::Vec3b bgr(const cv::Scalar& c) {
  return cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                   static_cast<std::uint8_t>(c[2]));
}

// Seed 001's picture: a flat wall 2 m away, 64 x 48, its left half in the ROI as robot, the
// rest grey; a skeleton segment drawn in red across the picture; errors for a flat cloud.
TEST(RenderRobot, ColoursTheRoiByCategoryAndDrawsTheSkeleton) {
  plexus::Cloud cloud;
  cloud.points = pcl::PointCloud<pcl::PointXYZ>(64, 48);
  const PinholeIntrinsics k{50, 50, 31.5, 23.5};
  std::vector<std::int32_t> roi(64 * 48, -1);
  std::vector<std::uint32_t> categories;
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      const float z = 2.0f;
      cloud.points.at(u, v) = pcl::PointXYZ(float((u - k.cx) * z / k.fx), float((v - k.cy) * z / k.fy), z);
      if (u < 32) {
        roi[std::size_t(v * 64 + u)] = std::int32_t(categories.size());
        categories.push_back(robot_category::robot);
      }
    }
  plexus::Skeleton skeleton;
  skeleton.chains.resize(1);
  skeleton.chains[0].joints = {{-0.5f, 0.9f, 2.0f}, {0.5f, 0.9f, 2.0f}};  // row v = 46
  RobotScene scene{cloud};
  scene.categories = &categories;
  scene.roi_of_point = &roi;
  scene.skeleton = &skeleton;
  const cv::Mat img = render_robot(scene, k);
  ASSERT_EQ(img.cols, 64);
  ASSERT_EQ(img.rows, 48);
  const cv::Scalar robot = category_colour(robot_category::robot);
  EXPECT_EQ(img.at<cv::Vec3b>(30, 20), cv::Vec3b(uchar(robot[0]), uchar(robot[1]), uchar(robot[2])));
  const cv::Vec3b outside = img.at<cv::Vec3b>(30, 50);
  EXPECT_TRUE(outside[0] == outside[1] && outside[1] == outside[2] && outside[0] > 0) << outside;
  const cv::Vec3b line = img.at<cv::Vec3b>(46, 45);  // k.fy * 0.9 / 2 + 23.5 = 46
  EXPECT_GT(line[2], 150);
  EXPECT_LT(line[0], 80);

  plexus::Cloud flat;
  flat.points.resize(10);
  RobotScene bad{flat};
  EXPECT_THROW(render_robot(bad, k), plexus::Error);
  std::vector<std::int32_t> short_map(5, 0);
  RobotScene mismatched{cloud};
  mismatched.categories = &categories;
  mismatched.roi_of_point = &short_map;
  EXPECT_THROW(render_robot(mismatched, k), plexus::Error);
}

TEST(RenderPng, DrawsTheSsvsWhereTheyAreInBothPanels) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  StageHarness sink("render_png", "{path: out}", dir);
  sink.set_input("obstacles", scene_obstacles(plexus::ObstacleState::real));
  sink.set_input("pose", camera_pose());
  sink.set_input("depth", flat_depth());
  sink.run();
  sink.finish();
  EXPECT_EQ(sink.results().counters().at("pictures"), 1);
  EXPECT_EQ(std::get<std::string>(sink.results().summaries().at("path")), (dir / "out").string());
  ASSERT_EQ(file_names(dir / "out"), std::vector<std::string>{"frame_000000.png"})
      << "and no temporary file left";

  const cv::Mat picture = cv::imread((dir / "out" / "frame_000000.png").string());
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 640 + 480) << "the depth image, then a square top view";
  EXPECT_EQ(picture.rows, 480);

  const cv::Vec3b colour3 = bgr(plexus::sinks::id_colour(3));
  const cv::Vec3b colour4 = bgr(plexus::sinks::id_colour(4));
  EXPECT_NE(colour3, colour4);
  // Left: id 3 at camera (-0.5, 0, 2) -> u = 525 * -0.5 / 2 + 319.5 = 188.25, v = 239.5.
  EXPECT_EQ(picture.at<cv::Vec3b>(240, 188), colour3);
  // Top view (80 px/m, camera at its centre 240, 240): id 3 at world (2, 0.5) -> column
  // 240 - 0.5 * 80 = 200, row 240 - 2 * 80 = 80; id 4's middle (1.5, -0.75) -> 300, 120.
  EXPECT_EQ(picture.at<cv::Vec3b>(80, 640 + 200), colour3);
  EXPECT_EQ(picture.at<cv::Vec3b>(120, 640 + 300), colour4);
  // Left: id 4's outline, from u = 494.5 (1.5 m ahead, 0.5 m right) to the image's edge.
  int near4 = 0;
  for (int v = 200; v < 280; ++v)
    for (int u = 470; u < 640; ++u)
      if (cv::norm(picture.at<cv::Vec3b>(v, u), colour4, cv::NORM_L1) < 30) ++near4;
  EXPECT_GT(near4, 50);
}

// The top-view pixels around id 3 (world (2, 0.5), 0.1 m: 8 px at 80 px/m) of a picture of
// `obstacles` that differ from the same picture without any obstacle: its centre, and those of
// the lower left quarter of its rim (the id's label is drawn at the upper right).
struct TopViewChange {
  bool centre = false;
  int rim = 0;
};
TopViewChange top_view_change(const plexus::Obstacles& obstacles) {
  const ScratchDir scratch;
  cv::Mat pictures[2];
  for (int k = 0; k < 2; ++k) {
    StageHarness sink("render_png", "{path: out" + std::to_string(k) + "}", scratch.path());
    sink.set_input("obstacles", k == 0 ? obstacles : plexus::Obstacles{});
    sink.set_input("pose", camera_pose());
    sink.run();
    pictures[k] = cv::imread((scratch / ("out" + std::to_string(k)) / "frame_000000.png").string());
    EXPECT_FALSE(pictures[k].empty());
  }
  const auto differs = [&](int row, int col) {
    return pictures[0].at<cv::Vec3b>(row, 640 + col) != pictures[1].at<cv::Vec3b>(row, 640 + col);
  };
  TopViewChange change;
  change.centre = differs(80, 200);
  for (int row = 80; row <= 90; ++row)
    for (int col = 190; col <= 200; ++col) {
      const double r = std::hypot(row - 80, col - 200);
      change.rim += r >= 6.5 && r <= 9.5 && differs(row, col);
    }
  return change;
}

TEST(RenderPng, PhantomsAreOutlinedNotFilled) {
  const TopViewChange phantom = top_view_change(scene_obstacles(plexus::ObstacleState::phantom));
  EXPECT_FALSE(phantom.centre) << "a phantom is not filled";
  EXPECT_GE(phantom.rim, 3) << "but its dashed outline is drawn";
  const TopViewChange real = top_view_change(scene_obstacles(plexus::ObstacleState::real));
  EXPECT_TRUE(real.centre) << "a real obstacle is filled";
}

TEST(RenderPng, NoImageDrawsTheLeftPanelFromCxCy) {
  const ScratchDir scratch;
  StageHarness sink("render_png", "{path: out}", scratch.path());
  sink.set_input("obstacles", scene_obstacles(plexus::ObstacleState::phantom));
  sink.set_input("pose", camera_pose());
  sink.run();
  const cv::Mat picture = cv::imread((scratch / "out" / "frame_000000.png").string());
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 640 + 480) << "no image: the left panel from cx, cy";
}

// A run killed while writing a picture leaves its hidden temporary; the next run removes it.
TEST(RenderPng, TheNextRunRemovesATemporaryAKilledRunLeft) {
  const ScratchDir scratch;
  fs::create_directories(scratch / "pictures");
  std::ofstream(scratch / "pictures" / ".frame_000010.tmp.png") << "half a picture";
  std::ofstream(scratch / "pictures" / "frame_000009.png") << "an earlier picture";
  StageHarness sink("render_png", "{}", scratch.path());
  EXPECT_EQ(file_names(scratch / "pictures"), std::vector<std::string>{"frame_000009.png"});
}

TEST(RenderPng, DrawsEveryThirdFrameInNameOrder) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  StageHarness sink("render_png", "{every: 3}", dir);
  for (int frame = 0; frame < 8; ++frame) {
    sink.set_input("obstacles", scene_obstacles(plexus::ObstacleState::real));
    sink.set_input("pose", camera_pose());
    sink.run();
  }
  sink.finish();
  EXPECT_EQ(sink.results().counters().at("pictures"), 3);
  EXPECT_EQ(file_names(dir / "pictures"),
            (std::vector<std::string>{"frame_000000.png", "frame_000003.png", "frame_000006.png"}))
      << "the default folder is `pictures`";
}

TEST(RenderPng, AnOrganizedCloudIsTheBackgroundWhenNoImageIs) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  auto cloud = std::make_shared<plexus::Cloud>();
  cloud->points = pcl::PointCloud<pcl::PointXYZ>(320, 240);
  for (auto& p : cloud->points) p = pcl::PointXYZ(0, 0, 2);
  cloud->points[0].z = 4;  // the far corner: the other end of the false-colour scale
  cloud->frame_id = "camera";
  StageHarness sink("render_png", "{path: out, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5}", dir);
  sink.set_input("obstacles", scene_obstacles(plexus::ObstacleState::real));
  sink.set_input("pose", camera_pose());
  sink.set_input<plexus::Cloud>("cloud", cloud);
  sink.run();
  const cv::Mat picture = cv::imread((dir / "out" / "frame_000000.png").string());
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 320 + 240);
  EXPECT_EQ(picture.rows, 240);
  EXPECT_NE(picture.at<cv::Vec3b>(200, 10), picture.at<cv::Vec3b>(0, 0))
      << "near and far in different false colours";
  // id 3 at u = 262.5 * -0.5 / 2 + 159.5 = 93.9, v = 119.5.
  EXPECT_EQ(picture.at<cv::Vec3b>(120, 94), bgr(plexus::sinks::id_colour(3)));

  auto flat = std::make_shared<plexus::Cloud>(*cloud);
  flat->points.width = static_cast<std::uint32_t>(flat->points.size());
  flat->points.height = 1;
  sink.set_input("obstacles", scene_obstacles(plexus::ObstacleState::real));
  sink.set_input("pose", camera_pose());
  sink.set_input<plexus::Cloud>("cloud", flat);
  EXPECT_THROW(sink.run(), plexus::Error) << "an unorganized cloud has no picture";
}

TEST(RenderPng, ObstaclesOutsideTheWorldFrameAreAnError) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  StageHarness sink("render_png", "{}", dir);
  plexus::Obstacles obstacles = scene_obstacles(plexus::ObstacleState::real);
  obstacles.frame_id = "camera";
  sink.set_input("obstacles", obstacles);
  sink.set_input("pose", camera_pose());
  EXPECT_THROW(sink.run(), plexus::Error);
}


// Every outline point's ray of sight just touches the ball: its distance from the ball's
// centre is the radius. The ball is off the optical axis, so its image is an ellipse stretched
// away from the principal point, not the circle of radius fx r / z.
TEST(RenderPngBallOutline, EveryRayOfTheOutlineTouchesTheBall) {
  const plexus::PinholeIntrinsics k{525, 500, 319.5, 239.5};
  const Eigen::Vector3d centre(1.2, -0.5, 2.5);
  const double radius = 0.3;
  const auto outline = plexus::sinks::ball_outline(centre, radius, k, 0.05, 64);
  ASSERT_EQ(outline.size(), 64u);
  const Eigen::Vector2d middle(k.fx * centre.x() / centre.z() + k.cx,
                               k.fy * centre.y() / centre.z() + k.cy);
  double nearest = 1e9, farthest = 0;
  for (const Eigen::Vector2d& p : outline) {
    const Eigen::Vector3d ray =
        Eigen::Vector3d((p.x() - k.cx) / k.fx, (p.y() - k.cy) / k.fy, 1.0).normalized();
    EXPECT_NEAR((centre - centre.dot(ray) * ray).norm(), radius, 1e-9);
    nearest = std::min(nearest, (p - middle).norm());
    farthest = std::max(farthest, (p - middle).norm());
  }
  EXPECT_GT(farthest / nearest, 1.1) << "an ellipse, longer along the line from the centre";
}

TEST(RenderPngBallOutline, NothingWhenTheCameraIsInsideOrTheBallReachesBehindIt) {
  const plexus::PinholeIntrinsics k{525, 525, 319.5, 239.5};
  EXPECT_TRUE(plexus::sinks::ball_outline({0.1, 0, 0.2}, 0.5, k, 0.05, 32).empty());
  EXPECT_TRUE(plexus::sinks::ball_outline({1.0, 0, 0.1}, 0.3, k, 0.05, 32).empty());
  EXPECT_EQ(plexus::sinks::ball_outline({0, 0, 2.0}, 0.3, k, 0.05, 32).size(), 32u);
}

}  // namespace
}  // namespace plexus::sinks
