// voxel_grid_stage_test.cpp — the voxel_grid stage as a pipeline loads it, through StageHarness.
#include <limits>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

// The message of the error constructing the stage with these parameters throws, or "".
std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("voxel_grid", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

// Three points in voxel (0,0,0) of a 1 cm grid, one in voxel (5,0,0), one NaN.
plexus::Cloud small_cloud() {
  plexus::Cloud c;
  c.frame_id = plexus::kWorldFrame;
  c.stamp = 4.25;
  for (float x : {0.001f, 0.002f, 0.006f, 0.055f})
    c.points.push_back(pcl::PointXYZ(x, 0.001f, 0.001f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points.push_back(pcl::PointXYZ(nan, nan, nan));
  return c;
}

plexus::Labels small_labels() {
  plexus::Labels l;
  l.values = {2, 8, 8, 5, 1};
  return l;
}

TEST(VoxelGridStage, DownsamplesWithTheDefaultCentimetreLeaf) {
  StageHarness stage("voxel_grid");
  stage.set_input("cloud", small_cloud());
  stage.run();
  const auto cloud = stage.output<plexus::Cloud>("cloud");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->size(), 2u);
  EXPECT_EQ(cloud->frame_id, plexus::kWorldFrame);
  EXPECT_EQ(cloud->stamp, 4.25);
  EXPECT_FALSE(cloud->organized());
  const auto voxel_of = stage.output<plexus::IndexMap>("voxel_of");
  ASSERT_TRUE(voxel_of);
  EXPECT_EQ(voxel_of->target, (std::vector<std::int32_t>{0, 0, 0, 1, -1}));
  EXPECT_EQ(voxel_of->target_size, 2u);
  EXPECT_FALSE(stage.has_output("labels"));
}

TEST(VoxelGridStage, CarriesLabelsWhenGiven) {
  StageHarness stage("voxel_grid");
  stage.set_input("cloud", small_cloud());
  stage.set_input("labels", small_labels());
  stage.run();
  const auto labels = stage.output<plexus::Labels>("labels");
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->values, (std::vector<std::uint32_t>{8, 5}));
  EXPECT_EQ(labels->frame_id, plexus::kWorldFrame);  // the cloud's, not the labels' own ""
  EXPECT_EQ(labels->stamp, 4.25);
}

TEST(VoxelGridStage, HonoursLeaf) {
  StageHarness stage("voxel_grid", "{leaf: 0.1}");
  stage.set_input("cloud", small_cloud());
  stage.run();
  EXPECT_EQ(stage.output<plexus::Cloud>("cloud")->size(), 1u);  // all four in one 10 cm voxel
  EXPECT_EQ(stage.output<plexus::IndexMap>("voxel_of")->target,
            (std::vector<std::int32_t>{0, 0, 0, 0, -1}));
}

// Voxel (0,0,0) holds three points, voxel (5,0,0) one: a minimum of 2 drops the lone voxel
// (its point maps to -1, its label goes with it) and keeps the other; 4 drops both.
TEST(VoxelGridStage, MinPointsPerVoxelDropsTheSparseVoxel) {
  StageHarness stage("voxel_grid", "{min_points_per_voxel: 2}");
  stage.set_input("cloud", small_cloud());
  stage.set_input("labels", small_labels());
  stage.run();
  const auto cloud = stage.output<plexus::Cloud>("cloud");
  ASSERT_EQ(cloud->size(), 1u);
  EXPECT_NEAR(cloud->points[0].x, 0.003, 1e-7) << "the centroid of the three points";
  const auto voxel_of = stage.output<plexus::IndexMap>("voxel_of");
  EXPECT_EQ(voxel_of->target, (std::vector<std::int32_t>{0, 0, 0, -1, -1}));
  EXPECT_EQ(voxel_of->target_size, 1u);
  EXPECT_EQ(stage.output<plexus::Labels>("labels")->values, std::vector<std::uint32_t>{8});
  EXPECT_EQ(stage.results().series().at("voxels").values(), std::vector<double>{1.0});

  StageHarness strict("voxel_grid", "{min_points_per_voxel: 4}");
  strict.set_input("cloud", small_cloud());
  strict.run();
  EXPECT_EQ(strict.output<plexus::Cloud>("cloud")->size(), 0u);
  EXPECT_EQ(strict.output<plexus::IndexMap>("voxel_of")->target,
            std::vector<std::int32_t>(5, -1));
}

TEST(VoxelGridStage, RefusesParametersOutsideTheirRange) {
  EXPECT_NE(params_error("{leaf: 0}").find("'leaf' = 0 is out of range"), std::string::npos);
  EXPECT_NE(params_error("{leaf: 1000}").find("'leaf' = 1000 is out of range"), std::string::npos);
  EXPECT_NE(params_error("{min_points_per_voxel: 0}").find("'min_points_per_voxel'"),
            std::string::npos);
  EXPECT_NE(params_error("{leaf_size: 0.01}").find("unknown parameter 'leaf_size'"),
            std::string::npos);
  EXPECT_EQ(params_error("{leaf: 0.02, min_points_per_voxel: 3}"), "");
}

TEST(VoxelGridStage, MisalignedLabelsAreAnError) {
  StageHarness stage("voxel_grid");
  stage.set_input("cloud", small_cloud());
  plexus::Labels labels;
  labels.values = {1, 2};
  stage.set_input("labels", labels);
  try {
    stage.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 values"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 points"), std::string::npos) << e.what();
  }
}

TEST(VoxelGridStage, AnAllNaNCloudIsAnError) {
  StageHarness stage("voxel_grid");
  plexus::Cloud c;
  c.frame_id = "camera";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points.push_back(pcl::PointXYZ(nan, nan, nan));
  stage.set_input("cloud", c);
  try {
    stage.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no finite points"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plexus::filters
