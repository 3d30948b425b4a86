// sphere_skeleton_stage_test.cpp — the sphere_skeleton stage as a pipeline loads it, through
// StageHarness: the model across frames, parameters, results and errors.
#include <cmath>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::approximators {
namespace {

using plexus::testing::StageHarness;

plexus::Skeleton skeleton() {
  plexus::Skeleton s;
  plexus::SkeletonChain left;
  left.name = "left";
  left.joints = {{0, 0, 1}, {1, 0, 1}};
  left.link_movable = {1};
  left.points = {{0, 0, 1}, {1, 0, 1}};
  left.point_link = {0, 0};
  s.chains = {left};
  s.frame_id = "camera";
  return s;
}

// 24 robot points 0.1 m around x_1 and 4 "other" points far away.
void set_inputs(StageHarness& stage, const std::string& labels_frame = "camera") {
  plexus::Cloud cloud;
  cloud.frame_id = "camera";
  plexus::Labels categories;
  categories.frame_id = labels_frame;
  for (int i = 0; i < 24; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / 24;
    cloud.points.push_back(pcl::PointXYZ(1 + 0.1f * std::cos(a), 0.1f * std::sin(a), 1));
    categories.values.push_back(plexus::robot_category::robot);
  }
  for (int i = 0; i < 4; ++i) {
    cloud.points.push_back(pcl::PointXYZ(5, 5, static_cast<float>(i)));
    categories.values.push_back(plexus::robot_category::other);
  }
  stage.set_input("cloud", cloud);
  stage.set_input("categories", categories);
  stage.set_input("skeleton", skeleton());
}

// The previous method's model: every x_k a sphere of the one radius, movable as its link.
TEST(FixedSpheresStage, PutsTheRadiusAtEveryInterpolationPoint) {
  plexus::Skeleton s = skeleton();
  plexus::SkeletonChain torso;
  torso.name = "torso";
  torso.joints = {{0, 0, 0}, {0, 0, 0.5}};
  torso.link_movable = {0};
  torso.points = {{0, 0, 0}, {0, 0, 0.5}};
  torso.point_link = {0, 0};
  s.chains.push_back(torso);
  StageHarness stage("fixed_spheres", "{radius: 0.12}");
  stage.set_input("skeleton", s);
  stage.run();
  const auto spheres = stage.output<plexus::SphereModel>("spheres");
  ASSERT_EQ(spheres->chains.size(), 2u);
  EXPECT_EQ(spheres->frame_id, "camera");
  EXPECT_EQ(spheres->chains[0].centres, s.chains[0].points);
  EXPECT_EQ(spheres->chains[0].radii, (std::vector<float>{0.12f, 0.12f}));
  EXPECT_EQ(spheres->chains[0].movable, (std::vector<std::uint8_t>{1, 1}));
  EXPECT_EQ(spheres->chains[1].movable, (std::vector<std::uint8_t>{0, 0}));
  EXPECT_THROW(StageHarness("fixed_spheres", "{}"), plexus::Error);  // radius is required
}

TEST(SphereSkeletonStage, LearnsTheRadiiOverFrames) {
  StageHarness stage("sphere_skeleton", "{k_fr: 0.5}");
  set_inputs(stage);
  stage.run();
  EXPECT_NEAR(stage.output<plexus::SphereModel>("spheres")->chains[0].radii[1], 0.05f, 1e-6);
  set_inputs(stage);
  stage.run();
  const auto spheres = stage.output<plexus::SphereModel>("spheres");
  EXPECT_NEAR(spheres->chains[0].radii[1], 0.075f, 1e-6);
  EXPECT_EQ(spheres->chains[0].radii[0], 0.0f);
  EXPECT_EQ(spheres->chains[0].support, (std::vector<std::uint32_t>{0, 24}));
  EXPECT_EQ(spheres->frame_id, "camera");
  EXPECT_EQ(stage.results().series().at("robot_points").values(), (std::vector<double>{24, 24}));
  EXPECT_NEAR(stage.results().series().at("left_max_radius").values()[1], 0.075, 1e-6);
}

TEST(SphereSkeletonStage, MinPointsGatesTheUpdate) {
  StageHarness stage("sphere_skeleton", "{min_points: 25}");
  set_inputs(stage);
  stage.run();
  EXPECT_EQ(stage.output<plexus::SphereModel>("spheres")->chains[0].radii[1], 0.0f);
}

TEST(SphereSkeletonStage, RefusesCategoriesInAnotherFrame) {
  StageHarness stage("sphere_skeleton");
  set_inputs(stage, "base");
  try {
    stage.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'categories' is in frame 'base'"), std::string::npos)
        << e.what();
  }
}

TEST(SphereSkeletonStage, RefusesAFilterFactorOfOne) {
  EXPECT_NE(plexus::testing::params_error("sphere_skeleton", "{k_fr: 1}").find("k_fr"),
            std::string::npos);
}

}  // namespace
}  // namespace plexus::approximators
