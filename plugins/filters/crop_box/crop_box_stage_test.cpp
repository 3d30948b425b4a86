// crop_box_stage_test.cpp — the crop_box stage as a pipeline loads it, through StageHarness.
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
    StageHarness stage("crop_box", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

plexus::Cloud three_points() {
  plexus::Cloud c;
  c.frame_id = "camera";
  c.stamp = 2.0;
  c.points.push_back(pcl::PointXYZ(0.0f, 0.0f, 1.0f));
  c.points.push_back(pcl::PointXYZ(0.0f, 0.0f, 5.0f));
  c.points.push_back(pcl::PointXYZ(0.2f, -0.1f, 2.0f));
  return c;
}

constexpr const char* kBox = "{min: [-1, -1, 0.5], max: [1, 1, 3]}";

TEST(CropBoxStage, KeepsThePointsInsideInTheCloudsFrame) {
  StageHarness stage("crop_box", kBox);
  stage.set_input("cloud", three_points());
  stage.run();
  const auto cloud = stage.output<plexus::Cloud>("cloud");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->size(), 2u);
  EXPECT_EQ(cloud->frame_id, "camera");
  EXPECT_EQ(cloud->stamp, 2.0);
  const auto kept = stage.output<plexus::IndexMap>("kept");
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->target, (std::vector<std::int32_t>{0, -1, 1}));
  EXPECT_EQ(kept->target_size, 2u);
  EXPECT_FALSE(stage.has_output("labels"));
}

TEST(CropBoxStage, NegativeRemovesThePointsInsideAndCarriesLabels) {
  StageHarness stage("crop_box", "{min: [-1, -1, 0.5], max: [1, 1, 3], negative: true}");
  stage.set_input("cloud", three_points());
  plexus::Labels labels;
  labels.values = {7, 8, 9};
  stage.set_input("labels", labels);
  stage.run();
  EXPECT_EQ(stage.output<plexus::Cloud>("cloud")->size(), 1u);
  EXPECT_EQ(stage.output<plexus::IndexMap>("kept")->target,
            (std::vector<std::int32_t>{-1, 0, -1}));
  const auto out_labels = stage.output<plexus::Labels>("labels");
  EXPECT_EQ(out_labels->values, (std::vector<std::uint32_t>{8}));
  EXPECT_EQ(out_labels->frame_id, "camera") << "the cloud's frame, not the labels' own \"\"";
  EXPECT_EQ(out_labels->stamp, 2.0);
}

TEST(CropBoxStage, MinNotBelowMaxIsAParamError) {
  const std::string msg = params_error("{min: [0, 0, 0], max: [1, -1, 1]}");
  EXPECT_NE(msg.find("min must be below max"), std::string::npos) << msg;
  EXPECT_NE(msg.find("on y"), std::string::npos) << msg;
  EXPECT_NE(params_error("{min: [0, 0, 2], max: [1, 1, 2]}").find("on z"), std::string::npos);
}

TEST(CropBoxStage, RefusesAMissingOrMisshapenBox) {
  EXPECT_NE(params_error("{}").find("'min'"), std::string::npos);
  EXPECT_NE(params_error("{}").find("'max'"), std::string::npos);
  EXPECT_NE(params_error("{min: [0, 0], max: [1, 1, 1]}").find("'min' must have 3 elements"),
            std::string::npos);
  EXPECT_NE(params_error("{min: [0, 0, 0], max: [1, 1, 1], negative: 3}").find("'negative'"),
            std::string::npos);
  EXPECT_EQ(params_error(kBox), "");
}

}  // namespace
}  // namespace plexus::filters
