// depth_map_test.cpp — the depth_map segmenter on synthetic depth images (depth jumps, touching
// boxes, concave and convex creases, NaN pixels, size limits), its refusal of unorganized
// clouds, its score on the mosd_learn scenes, and the stage's contract.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "../common/test_scenes.hpp"
#include "depth_segmentation.hpp"
#include "mosd_score.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/labels.hpp"

namespace plexus::segmenters {
namespace {

using plexus::segmenters::DepthSegmentationOptions;
using plexus::segmenters::segment_depth_map;
using plexus::segmenters::testing::Slab;
using plexus::testing::StageHarness;
using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr float kFocal = 150.f;  // pixels; a pinhole camera at the origin looking along +z

const plexus::segmenters::testing::Scene kScene{kWidth, kHeight, kFocal};

PointCloud depth_image(const std::vector<Slab>& slabs) { return kScene.depth_image(slabs); }
std::vector<int> pixels(const Slab& s) { return kScene.pixels(s); }

// A fold 200 × 60 points 5 mm apart: concave (a box meeting another) or convex (a box's edge).
PointCloud fold(bool concave) {
  return plexus::segmenters::testing::fold(200, 60, 0.005f, concave ? 1.5f : 1.2f, concave);
}

TEST(DepthSegmentation, SeparatesBoxesSideBySideByTheirDepthJump) {
  const Slab near{80, 120, 40, 90, 1.2f}, far{30, 80, 40, 90, 1.5f};  // touching in the image
  const PointCloud cloud = depth_image({near, far});
  const auto out = segment_depth_map(cloud, {});
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.clusters[0], pixels(far)) << "the larger box first";
  EXPECT_EQ(out.clusters[1], pixels(near));
  ASSERT_EQ(out.planes.size(), 1u) << "the wall";
  EXPECT_NEAR(out.planes[0][2], -1.0, 1e-6) << "unit normal towards the sensor";
  EXPECT_NEAR(out.planes[0][3], 2.0, 1e-5);
  EXPECT_EQ(out.plane_points[0], static_cast<std::size_t>(kWidth * kHeight - 4500));
}

TEST(DepthSegmentation, MergesTouchingBoxesAtTheSameDepth) {
  // Flat fronts meeting at the same depth: neither a jump nor a crease between them.
  const Slab left{30, 80, 40, 90, 1.5f}, right{80, 120, 40, 90, 1.5f};
  const auto out = segment_depth_map(depth_image({left, right}), {});
  ASSERT_EQ(out.clusters.size(), 1u);
  EXPECT_EQ(out.clusters[0], pixels({30, 120, 40, 90, 1.5f}));
}

TEST(DepthSegmentation, SplitsAtConcaveCreasesOnlyWhenAsked) {
  DepthSegmentationOptions o;
  o.max_planes = 0;  // the fold's halves would be removed as planes
  const PointCloud concave = fold(true);
  const auto split = segment_depth_map(concave, o);
  ASSERT_EQ(split.clusters.size(), 2u);
  for (const auto& cluster : split.clusters) {
    // Each half, less a strip along the crease (cut off, narrower than min_points).
    EXPECT_GT(cluster.size(), 90u * 60u);
    const bool left = concave[cluster[0]].x < 0.f;
    for (int i : cluster) ASSERT_EQ(concave[i].x < 0.f, left) << "one side of the crease";
  }
  o.max_angle = 0.0;
  EXPECT_EQ(segment_depth_map(concave, o).clusters.size(), 1u) << "without the angle criterion";
  o.max_angle = DepthSegmentationOptions().max_angle;
  const auto ridge = segment_depth_map(fold(false), o);
  ASSERT_EQ(ridge.clusters.size(), 1u) << "a convex edge keeps one object whole";
  EXPECT_EQ(ridge.clusters[0].size(), 200u * 60u);
}

TEST(DepthSegmentation, NanPixelsNeverJoin) {
  const Slab box{30, 80, 40, 90, 1.5f};
  PointCloud cloud = depth_image({box});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::set<int> holes;
  for (int r = 40; r < 90; r += 3)
    for (int c = 30 + r % 7; c < 80; c += 5) {
      cloud.at(c, r) = pcl::PointXYZ(nan, nan, nan);
      holes.insert(r * kWidth + c);
    }
  // A NaN column cutting the box in two halves of 25 × 50 pixels.
  for (int r = 40; r < 90; ++r) {
    cloud.at(55, r) = pcl::PointXYZ(nan, nan, nan);
    holes.insert(r * kWidth + 55);
  }
  const auto out = segment_depth_map(cloud, {});
  ASSERT_EQ(out.clusters.size(), 2u) << "the NaN column separates the halves";
  std::size_t points = 0;
  for (const auto& cluster : out.clusters) {
    points += cluster.size();
    for (int i : cluster) {
      ASSERT_EQ(holes.count(i), 0u) << "NaN pixel " << i;
      ASSERT_TRUE(std::isfinite(cloud[i].z));
    }
  }
  EXPECT_EQ(points, 2500u - holes.size());

  const PointCloud nothing(kWidth, kHeight, pcl::PointXYZ(nan, nan, nan));
  const auto none = segment_depth_map(nothing, {});
  EXPECT_TRUE(none.clusters.empty());
  EXPECT_TRUE(none.planes.empty());
}

TEST(DepthSegmentation, DropsComponentsOutsideMinAndMaxPoints) {
  const Slab big{20, 70, 30, 90, 1.5f}, small{100, 108, 30, 38, 1.2f},
      medium{100, 130, 60, 90, 1.3f};
  const PointCloud cloud = depth_image({big, small, medium});
  DepthSegmentationOptions o;
  o.min_points = 100;  // the 8 × 8 blob has 64
  auto out = segment_depth_map(cloud, o);
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.clusters[0], pixels(big));
  EXPECT_EQ(out.clusters[1], pixels(medium));
  o.min_points = 10;
  EXPECT_EQ(segment_depth_map(cloud, o).clusters.size(), 3u);
  o.max_points = 2000;  // drops the 3000-point box
  out = segment_depth_map(cloud, o);
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.clusters[0], pixels(medium));
  EXPECT_EQ(out.clusters[1], pixels(small));
}

TEST(DepthSegmentation, RefusesUnorganizedClouds) {
  PointCloud cloud = depth_image({});
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  try {
    segment_depth_map(cloud, {});
    FAIL() << "an unorganized cloud was accepted";
  } catch (const plexus::Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("organized"), std::string::npos) << message;
    EXPECT_NE(message.find("before any voxelization"), std::string::npos) << message;
  }
}

// Fold B of the cross-validation (bench/tune_segmenters.py, docs/segmenters.md), held out:
// segmented with the parameters tuned on fold A, mean F1 0.911 (segmentation_eval and this
// test's scorer agree here). The stacked boxes learn17 and learn24 lose a box or gain a
// fragment; every other scene is found whole.
TEST(DepthSegmentation, KeepsItsScoreOnTheHeldOutFold) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  StageHarness segmenter("depth_map", "{depth_jump: 0.005, max_angle: 0.4, normal_step: 3}");
  double sum = 0.0;
  for (const char* scene : {"learn5", "learn17", "learn24", "learn28", "learn33", "learn44"}) {
    StageHarness source("pcd_sequence",
                        "{path: '" + (dir / (std::string(scene) + ".pcd")).string() + "'}");
    source.run();
    const auto cloud = source.output<plexus::Cloud>("cloud");
    const auto labels = source.output<plexus::Labels>("labels");
    ASSERT_TRUE(cloud && labels) << scene;
    segmenter.set_input<plexus::Cloud>("cloud", cloud);
    segmenter.run();
    const auto clusters = segmenter.output<plexus::Clusters>("clusters");
    ASSERT_TRUE(clusters);
    const double f1 = mosd_frame_f1(clusters->indices, labels->values);
    if (std::string(scene) != "learn17" && std::string(scene) != "learn24") {
      EXPECT_DOUBLE_EQ(f1, 1.0) << scene;
    }
    EXPECT_GE(f1, 0.6) << scene;
    sum += f1;
  }
  EXPECT_NEAR(sum / 6, 0.911, 0.001);
}

// ---- the stage ------------------------------------------------------------------------------

std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("depth_map", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(DepthMapStage, OutputsClustersIntoTheInputCloud) {
  StageHarness stage("depth_map");
  auto input = std::make_shared<plexus::Cloud>();
  input->points = depth_image({{80, 120, 40, 90, 1.2f}, {30, 80, 40, 90, 1.5f}});
  input->frame_id = "camera";
  input->stamp = 3.5;
  stage.set_input<plexus::Cloud>("cloud", input);
  stage.run();
  const auto out = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->cloud.get(), input.get()) << "the input cloud, shared, not a copy";
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 3.5);
  ASSERT_EQ(out->indices.size(), 2u);
  EXPECT_EQ(out->indices[0].size(), 2500u);
  EXPECT_EQ(out->planes.size(), 1u);
  const auto& series = stage.results().series();
  EXPECT_EQ(series.at("clusters").values(), std::vector<double>{2.0});
  EXPECT_EQ(series.at("planes").values(), std::vector<double>{1.0});
}

TEST(DepthMapStage, RefusesAnUnorganizedCloud) {
  StageHarness stage("depth_map");
  plexus::Cloud cloud;
  cloud.points = depth_image({});
  cloud.points.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.points.height = 1;
  stage.set_input("cloud", cloud);
  try {
    stage.run();
    FAIL() << "an unorganized cloud was accepted";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("before any voxelization"), std::string::npos)
        << e.what();
  }
}

TEST(DepthMapStage, ValidatesParameters) {
  EXPECT_EQ(params_error("{}"), "");
  EXPECT_EQ(params_error("{depth_jump: 0.02, max_angle: 0, max_planes: 2}"), "");
  EXPECT_NE(params_error("{depth_jump: 0}").find("depth_jump"), std::string::npos);
  EXPECT_NE(params_error("{plane_threshold: -1}").find("plane_threshold"), std::string::npos);
  EXPECT_NE(params_error("{max_angle: 4}").find("max_angle"), std::string::npos);
  EXPECT_NE(params_error("{normal_step: 0}").find("normal_step"), std::string::npos);
  EXPECT_NE(params_error("{min_points: 500, max_points: 100}").find("max_points"),
            std::string::npos);
  EXPECT_NE(params_error("{depth_jmp: 0.02}").find("depth_jmp"), std::string::npos);
}

}  // namespace
}  // namespace plexus::segmenters
