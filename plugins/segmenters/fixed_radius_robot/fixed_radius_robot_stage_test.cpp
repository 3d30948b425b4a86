// fixed_radius_robot_stage_test.cpp — the previous method as a pipeline loads it, through
// StageHarness: the required radius, ports, frame and stamp, results, errors.
#include <memory>

#include "../common/test_arms.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"

namespace plexus::segmenters {
namespace {

using plexus::testing::StageHarness;
namespace cat = plexus::robot_category;

// Two one-link movable arms along +x at y = ±0.2 m, z = 1; end-effectors at x = 0.5.
plexus::Skeleton skeleton() {
  plexus::Skeleton s = straight_arms(0.2f, 1.0f, 6, 0.1f, false);
  s.frame_id = "camera";
  return s;
}

void set_inputs(StageHarness& stage, std::size_t extra_distances = 0,
                const std::string& skeleton_frame = "camera") {
  plexus::Cloud cloud;
  cloud.frame_id = "camera";
  cloud.stamp = 4.0;
  cloud.points.push_back(pcl::PointXYZ(0.3f, 0.25f, 1));   // d = 0.05
  cloud.points.push_back(pcl::PointXYZ(0.1f, -0.45f, 1));  // d = 0.25, near the right arm
  cloud.points.push_back(pcl::PointXYZ(0.2f, 0.9f, 1));    // d = 0.7
  plexus::PointScalars d;
  d.frame_id = "camera";
  d.values = {0.05f, 0.25f, 0.7f};
  d.values.resize(d.values.size() + extra_distances, 1.0f);
  plexus::Skeleton s = skeleton();
  s.frame_id = skeleton_frame;
  stage.set_input("cloud", cloud);
  stage.set_input("distance", d);
  stage.set_input("skeleton", s);
}

std::string error_of(StageHarness& stage) {
  try {
    stage.run();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(FixedRadiusRobotStage, LabelsTheRoiCloudWithTheGivenRadius) {
  StageHarness stage("fixed_radius_robot", "{radius: 0.06}");
  set_inputs(stage);
  stage.run();
  const auto categories = stage.output<plexus::Labels>("categories");
  EXPECT_EQ(categories->values,
            (std::vector<std::uint32_t>{cat::robot, cat::obstacle_right, cat::other}));
  EXPECT_EQ(categories->frame_id, "camera");
  EXPECT_EQ(categories->stamp, 4.0);
  EXPECT_EQ(stage.results().series().at("obstacle_right_points").values(),
            std::vector<double>{1});
}

TEST(FixedRadiusRobotStage, RadiusIsRequired) {
  EXPECT_NE(plexus::testing::params_error("fixed_radius_robot", "{}").find("radius"),
            std::string::npos);
}

TEST(FixedRadiusRobotStage, RefusesMisalignedOrForeignInputs) {
  StageHarness stage("fixed_radius_robot", "{radius: 0.06}");
  set_inputs(stage, 2);
  EXPECT_NE(error_of(stage).find("'distance' has 5 values but input 'cloud' has 3"),
            std::string::npos);
  set_inputs(stage, 0, "base");
  EXPECT_NE(error_of(stage).find("'skeleton' is in frame 'base'"), std::string::npos);
}

}  // namespace
}  // namespace plexus::segmenters
