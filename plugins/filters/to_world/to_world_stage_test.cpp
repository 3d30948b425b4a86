// to_world_stage_test.cpp — the to_world stage as a pipeline loads it, through StageHarness.
#include <Eigen/Geometry>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

// The message of the error constructing the stage with these parameters throws, or "".
std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("to_world", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

plexus::Cloud one_point_cloud(const std::string& frame) {
  plexus::Cloud c;
  c.frame_id = frame;
  c.stamp = 3.0;
  c.points.push_back(pcl::PointXYZ(1.0f, 2.0f, 3.0f));
  return c;
}

plexus::Pose shifted_pose() {
  plexus::Pose p;
  p.world_from_sensor = Eigen::Translation3d(0.5, 0.0, -1.0) * Eigen::Isometry3d::Identity();
  p.sensor_frame_id = "camera";
  return p;
}

TEST(ToWorldStage, OutputsTheCloudInTheWorldFrame) {
  StageHarness stage("to_world");
  stage.set_input("cloud", one_point_cloud("camera"));
  stage.set_input("pose", shifted_pose());
  stage.run();
  const auto out = stage.output<plexus::Cloud>("cloud");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->frame_id, plexus::kWorldFrame);
  EXPECT_EQ(out->stamp, 3.0);
  ASSERT_EQ(out->size(), 1u);
  EXPECT_FLOAT_EQ(out->points[0].x, 1.5f);
  EXPECT_FLOAT_EQ(out->points[0].z, 2.0f);
}

TEST(ToWorldStage, AWorldFrameCloudIsAnError) {
  StageHarness stage("to_world");
  stage.set_input("cloud", one_point_cloud(plexus::kWorldFrame));
  stage.set_input("pose", shifted_pose());
  try {
    stage.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("already in frame 'world'"), std::string::npos)
        << e.what();
  }
}

TEST(ToWorldStage, HasNoParameters) {
  EXPECT_NE(params_error("{leaf: 0.01}").find("unknown parameter 'leaf'"), std::string::npos);
  EXPECT_EQ(params_error("{}"), "");
}

}  // namespace
}  // namespace plexus::filters
