// collision_predictor_stage_test.cpp — the collision_predictor stage as a pipeline loads it,
// through StageHarness: ports, parameters and their check, results and errors.
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::trackers {
namespace {

using plexus::testing::StageHarness;
namespace cat = plexus::robot_category;

plexus::SphereModel spheres() {
  plexus::SphereModel m;
  m.frame_id = "camera";
  m.stamp = 7.0;
  for (const float y : {0.5f, -0.5f}) {
    plexus::SphereChain c;
    c.name = y > 0 ? "left" : "right";
    c.centres = {{0, y, 1}};
    c.radii = {0.05f};
    c.link = {0};
    c.movable = {1};
    c.support = {30};
    m.chains.push_back(c);
  }
  return m;
}

void set_inputs(StageHarness& stage, std::size_t extra_labels = 0) {
  plexus::Cloud cloud;
  cloud.frame_id = "camera";
  cloud.points.push_back(pcl::PointXYZ(0, 0.65f, 1));  // clearance 0.1 to the left sphere
  plexus::Labels categories;
  categories.frame_id = "camera";
  categories.values = {cat::obstacle_left};
  categories.values.resize(1 + extra_labels, cat::other);
  stage.set_input("cloud", cloud);
  stage.set_input("categories", categories);
  stage.set_input("spheres", spheres());
}

TEST(CollisionPredictorStage, ReportsEachArmWithTheVelocityOfEq16) {
  StageHarness stage("collision_predictor", "{d_o: 0.3, d_c: 0.1, v_max: 0.5}");
  set_inputs(stage);
  stage.run();
  const auto out = stage.output<plexus::CollisionPoints>("collisions");
  ASSERT_EQ(out->arms.size(), 2u);
  ASSERT_TRUE(out->arm("left")->nearest);
  EXPECT_NEAR(out->arm("left")->nearest->distance, 0.1f, 1e-5);
  EXPECT_TRUE(out->arm("left")->nearest->velocity.isApprox(Eigen::Vector3f(0, -0.5f, 0), 1e-5));
  EXPECT_FALSE(out->arm("right")->nearest);
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 7.0);
  EXPECT_EQ(stage.results().counters().at("left_frames_with_obstacle"), 1);
  EXPECT_NEAR(stage.results().series().at("left_distance").values()[0], 0.1, 1e-5);
}

TEST(CollisionPredictorStage, DcAtOrAboveDoIsAParameterError) {
  const std::string e = plexus::testing::params_error("collision_predictor", "{d_o: 0.1, d_c: 0.1}");
  EXPECT_NE(e.find("d_c"), std::string::npos) << e;
  EXPECT_NE(e.find("must be below d_o"), std::string::npos) << e;
}

TEST(CollisionPredictorStage, RefusesMisalignedCategories) {
  StageHarness stage("collision_predictor");
  set_inputs(stage, 2);
  try {
    stage.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'categories' has 3 labels but input 'cloud' has 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plexus::trackers
