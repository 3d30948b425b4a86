// lccp_test.cpp — PCL's supervoxels + LCCP segmenter on clouds the test builds: a concave fold
// (two faces meeting as a box stands against another) is cut, a convex ridge (a box's own
// edge) is not, a supporting plane is removed first; and the stage's contract.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../common/test_scenes.hpp"
#include "lccp_segmentation.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"

namespace {

using plexus::segmenters::LccpOptions;
using plexus::segmenters::segment_lccp;
using plexus::testing::StageHarness;
using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

// A fold 120 × 60 points 4 mm apart: concave (a box meeting another) or convex (a box's edge).
PointCloud fold(bool concave) {
  return plexus::segmenters::testing::fold(120, 60, 0.004f, concave ? 1.3f : 1.0f, concave);
}

LccpOptions without_plane() {
  LccpOptions o;
  o.min_plane_fraction = 1.0;  // a fold's half would be removed as the plane
  return o;
}

TEST(Lccp, CutsAConcaveFoldAndKeepsAConvexRidgeWhole) {
  const PointCloud concave = fold(true);
  const auto split = segment_lccp(concave, without_plane());
  ASSERT_EQ(split.clusters.size(), 2u);
  EXPECT_GT(split.supervoxels, 2u);
  for (const auto& cluster : split.clusters) {
    EXPECT_GT(cluster.size(), 2500u) << "about one half of 7200 points";
    EXPECT_TRUE(std::is_sorted(cluster.begin(), cluster.end()));
    std::size_t left = 0;
    for (int i : cluster) left += concave[i].x < 0.f;
    const double share = static_cast<double>(left) / static_cast<double>(cluster.size());
    EXPECT_TRUE(share > 0.95 || share < 0.05) << "one side of the crease, got " << share;
  }
  const auto ridge = segment_lccp(fold(false), without_plane());
  ASSERT_EQ(ridge.clusters.size(), 1u) << "a convex edge keeps one object whole";
  EXPECT_GT(ridge.clusters[0].size(), 7000u);
}

TEST(Lccp, RemovesTheSupportingPlaneFirst) {
  // A floor at z = 2 (16 000 points) and a 40 × 40 block of points 10 cm before it.
  PointCloud cloud;
  for (int r = 0; r < 100; ++r)
    for (int c = 0; c < 160; ++c)
      cloud.push_back(pcl::PointXYZ((c - 80) * 0.01f, (r - 50) * 0.01f, 2.f));
  const std::size_t floor_points = cloud.size();
  for (int r = 0; r < 40; ++r)
    for (int c = 0; c < 40; ++c)
      cloud.push_back(pcl::PointXYZ((c - 20) * 0.005f, (r - 20) * 0.005f, 1.9f));
  const auto out = segment_lccp(cloud, {});
  ASSERT_EQ(out.planes.size(), 1u);
  EXPECT_NEAR(std::abs(out.planes[0][2]), 1.0, 1e-3);
  EXPECT_LT(out.planes[0][2], 0.0) << "unit normal towards the sensor at the origin";
  EXPECT_GE(out.plane_points, floor_points);
  ASSERT_EQ(out.clusters.size(), 1u);
  EXPECT_EQ(out.clusters[0].size(), 1600u);
  EXPECT_EQ(out.clusters[0].front(), static_cast<int>(floor_points)) << "indices of the input";
}

TEST(Lccp, NanPointsAndEmptyCloudsGiveNoClusters) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PointCloud nothing(50, 40, pcl::PointXYZ(nan, nan, nan));
  const auto out = segment_lccp(nothing, {});
  EXPECT_TRUE(out.clusters.empty());
  EXPECT_TRUE(out.planes.empty());
  EXPECT_TRUE(segment_lccp(PointCloud(), {}).clusters.empty());
}

TEST(LccpStage, OutputsClustersIntoTheInputCloud) {
  StageHarness stage("lccp", "{min_plane_fraction: 1.0}");
  auto input = std::make_shared<plexus::Cloud>();
  input->points = fold(true);
  input->frame_id = "camera";
  input->stamp = 1.5;
  stage.set_input<plexus::Cloud>("cloud", input);
  stage.run();
  const auto out = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->cloud.get(), input.get()) << "the input cloud, shared, not a copy";
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 1.5);
  EXPECT_EQ(out->indices.size(), 2u);
  EXPECT_EQ(stage.results().series().at("clusters").values(), std::vector<double>{2.0});
}

std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("lccp", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(LccpStage, ValidatesParameters) {
  EXPECT_EQ(params_error("{}"), "");
  EXPECT_EQ(params_error("{concavity_tolerance: 15, extended_convexity: true}"), "");
  EXPECT_NE(params_error("{voxel_resolution: 0.05, seed_resolution: 0.01}")
                .find("seed_resolution"),
            std::string::npos);
  EXPECT_NE(params_error("{concavity_tolerance: 120}").find("concavity_tolerance"),
            std::string::npos);
  EXPECT_NE(params_error("{min_points: 500, max_points: 100}").find("max_points"),
            std::string::npos);
  EXPECT_NE(params_error("{seed_res: 0.1}").find("seed_res"), std::string::npos);
}

}  // namespace
