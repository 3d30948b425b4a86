// organized_multiplane_test.cpp — PCL's organized multi-plane + connected-component segmenter
// on depth images the test renders (a wall with box fronts before it), its refusal of
// unorganized clouds, and the stage's contract.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../common/test_scenes.hpp"
#include "organized_multiplane.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"

namespace {

using plexus::segmenters::MultiplaneOptions;
using plexus::segmenters::segment_organized_multiplane;
using plexus::segmenters::testing::Slab;
using plexus::testing::StageHarness;
using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr int kWidth = 200;
constexpr int kHeight = 150;
constexpr float kFocal = 190.f;  // pixels; a pinhole camera at the origin looking along +z

const plexus::segmenters::testing::Scene kScene{kWidth, kHeight, kFocal};

PointCloud depth_image(const std::vector<Slab>& slabs) { return kScene.depth_image(slabs); }
std::vector<int> pixels(const Slab& s) { return kScene.pixels(s); }

double iou(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  return static_cast<double>(both.size()) / static_cast<double>(a.size() + b.size() - both.size());
}

const Slab kNear{110, 150, 50, 100, 1.2f}, kFar{50, 100, 50, 100, 1.5f};

TEST(OrganizedMultiplane, RemovesTheWallAndFindsEachBoxFront) {
  const PointCloud cloud = depth_image({kNear, kFar});
  const auto out = segment_organized_multiplane(cloud, {});
  ASSERT_EQ(out.planes.size(), 1u) << "the wall; the box fronts are under min_plane_points";
  EXPECT_NEAR(out.planes[0][2], -1.0, 1e-3) << "unit normal towards the sensor";
  EXPECT_NEAR(out.planes[0][3], 2.0, 1e-2);
  EXPECT_GT(out.plane_points, 20000u);
  // Each front is one cluster; nothing mixes the two.
  for (const Slab& s : {kNear, kFar}) {
    const auto truth = pixels(s);
    const bool found = std::any_of(out.clusters.begin(), out.clusters.end(),
                                   [&](const auto& c) { return iou(c, truth) > 0.9; });
    EXPECT_TRUE(found) << "the front at z = " << s.z;
  }
  for (const auto& c : out.clusters) {
    EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
    EXPECT_FALSE(iou(c, pixels(kNear)) > 0.0 && iou(c, pixels(kFar)) > 0.0);
  }
  for (std::size_t k = 1; k < out.clusters.size(); ++k)
    EXPECT_GE(out.clusters[k - 1].size(), out.clusters[k].size()) << "largest first";
}

TEST(OrganizedMultiplane, ClusterDistanceDecidesWhatJoins) {
  // Two fronts 2 cm apart in depth, touching in the image: apart at a fixed 1 cm, one at 5 cm
  // and at 1 cm × z² (2.25 cm at z = 1.5 m).
  const Slab left{50, 100, 50, 100, 1.50f}, right{100, 150, 50, 100, 1.52f};
  const PointCloud cloud = depth_image({left, right});
  MultiplaneOptions o;
  o.depth_dependent = false;
  const auto apart = segment_organized_multiplane(cloud, o);
  o.cluster_distance = 0.05;
  const auto joined = segment_organized_multiplane(cloud, o);
  o.cluster_distance = 0.01;
  o.depth_dependent = true;
  const auto joined_by_depth = segment_organized_multiplane(cloud, o);
  auto matches = [](const auto& clusters, const std::vector<int>& truth) {
    return std::count_if(clusters.begin(), clusters.end(),
                         [&](const auto& c) { return iou(c, truth) > 0.9; });
  };
  EXPECT_EQ(matches(apart.clusters, pixels(left)), 1);
  EXPECT_EQ(matches(apart.clusters, pixels(right)), 1);
  EXPECT_EQ(matches(joined.clusters, pixels({50, 150, 50, 100, 1.5f})), 1);
  EXPECT_EQ(matches(joined_by_depth.clusters, pixels({50, 150, 50, 100, 1.5f})), 1);
}

TEST(OrganizedMultiplane, NanPixelsNeverJoinAndAnEmptyViewGivesNothing) {
  PointCloud cloud = depth_image({kNear, kFar});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // A NaN column through the near front: its halves come out as two clusters.
  for (int r = 0; r < kHeight; ++r) cloud.at(130, r) = pcl::PointXYZ(nan, nan, nan);
  const auto out = segment_organized_multiplane(cloud, {});
  const auto halves = [&](int c0, int c1) { return pixels({c0, c1, 50, 100, 1.2f}); };
  for (const auto& truth : {halves(110, 130), halves(131, 150)}) {
    const bool found = std::any_of(out.clusters.begin(), out.clusters.end(),
                                   [&](const auto& c) { return iou(c, truth) > 0.9; });
    EXPECT_TRUE(found);
  }
  for (const auto& c : out.clusters)
    for (int i : c) ASSERT_TRUE(std::isfinite(cloud[i].z)) << "NaN pixel " << i;

  const PointCloud nothing(kWidth, kHeight, pcl::PointXYZ(nan, nan, nan));
  const auto none = segment_organized_multiplane(nothing, {});
  EXPECT_TRUE(none.clusters.empty());
  EXPECT_TRUE(none.planes.empty());
}

TEST(OrganizedMultiplane, RefusesUnorganizedClouds) {
  PointCloud cloud = depth_image({});
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  try {
    segment_organized_multiplane(cloud, {});
    FAIL() << "an unorganized cloud was accepted";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("before any voxelization"), std::string::npos)
        << e.what();
  }
}

TEST(OrganizedMultiplaneStage, OutputsClustersIntoTheInputCloud) {
  StageHarness stage("organized_multiplane");
  auto input = std::make_shared<plexus::Cloud>();
  input->points = depth_image({kNear, kFar});
  input->frame_id = "camera";
  input->stamp = 2.5;
  stage.set_input<plexus::Cloud>("cloud", input);
  stage.run();
  const auto out = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->cloud.get(), input.get()) << "the input cloud, shared, not a copy";
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 2.5);
  EXPECT_GE(out->indices.size(), 2u);
  EXPECT_EQ(out->planes.size(), 1u);
  EXPECT_EQ(stage.results().series().at("planes").values(), std::vector<double>{1.0});
}

std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("organized_multiplane", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(OrganizedMultiplaneStage, ValidatesParameters) {
  EXPECT_EQ(params_error("{}"), "");
  EXPECT_EQ(params_error("{cluster_distance: 0.02, depth_dependent: true}"), "");
  EXPECT_NE(params_error("{cluster_distance: 0}").find("cluster_distance"), std::string::npos);
  EXPECT_NE(params_error("{angular_threshold: 2}").find("angular_threshold"), std::string::npos);
  EXPECT_NE(params_error("{min_points: 500, max_points: 100}").find("max_points"),
            std::string::npos);
  EXPECT_NE(params_error("{min_plane_pts: 10}").find("min_plane_pts"), std::string::npos);
}

}  // namespace
