// self_identification_stage_test.cpp — the self_identification stage as a pipeline loads it,
// through StageHarness: ports, frame and stamp, results, parameters, and the errors for inputs
// from different clouds or frames.
#include <memory>

#include "../common/test_arms.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"

namespace plexus::segmenters {
namespace {

using Eigen::Vector3f;
using plexus::testing::StageHarness;
namespace cat = plexus::robot_category;

// Two one-link movable arms along +x at y = ±0.2 m, z = 1; end-effectors at x = 0.5.
plexus::Skeleton skeleton() {
  plexus::Skeleton s = straight_arms(0.2f, 1.0f, 6, 0.1f, false);
  s.frame_id = "camera";
  return s;
}

struct Inputs {
  std::shared_ptr<plexus::Cloud> cloud = std::make_shared<plexus::Cloud>();
  plexus::PointScalars distance;
  std::vector<std::vector<int>> superpixels;

  Inputs() {
    cloud->frame_id = distance.frame_id = "camera";
    cloud->stamp = distance.stamp = 2.5;
    distance.unit = "m";
    add({{0.2f, 0.2f, 1.03f}, {0.2f, 0.2f, 1.2f}}, {0.03f, 0.2f});  // robot (one near point)
    add({{0.1f, 0.45f, 1}}, {0.25f});                               // obstacle of the left arm
    add({{3, 3, 3}}, {3.0f});                                       // other
  }
  void add(const std::vector<Vector3f>& points, const std::vector<float>& d) {
    std::vector<int> indices;
    for (std::size_t i = 0; i < points.size(); ++i) {
      indices.push_back(static_cast<int>(cloud->size()));
      cloud->points.push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
      distance.values.push_back(d[i]);
    }
    superpixels.push_back(indices);
  }
  void set(StageHarness& stage, const plexus::Skeleton& s = skeleton()) const {
    stage.set_input<plexus::Cloud>("cloud", cloud);
    stage.set_input("clusters", plexus::Clusters::of(cloud, superpixels));
    stage.set_input("distance", distance);
    stage.set_input("skeleton", s);
  }
};

std::string error_of(StageHarness& stage) {
  try {
    stage.run();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SelfIdentificationStage, LabelsTheRoiCloudAndCountsTheCategories) {
  StageHarness stage("self_identification");
  Inputs in;
  in.set(stage);
  stage.run();
  const auto categories = stage.output<plexus::Labels>("categories");
  EXPECT_EQ(categories->values,
            (std::vector<std::uint32_t>{cat::robot, cat::robot, cat::obstacle_left, cat::other}));
  EXPECT_EQ(categories->frame_id, "camera");
  EXPECT_EQ(categories->stamp, 2.5);
  const auto& series = stage.results().series();
  EXPECT_EQ(series.at("robot_points").values(), std::vector<double>{2});
  EXPECT_EQ(series.at("obstacle_left_points").values(), std::vector<double>{1});
  EXPECT_EQ(series.at("other_points").values(), std::vector<double>{1});
  EXPECT_EQ(series.at("robot_superpixels").values(), std::vector<double>{1});
}

TEST(SelfIdentificationStage, ThresholdsComeFromTheParameters) {
  StageHarness stage("self_identification", "{d_th: 0.01, d_obs: 0.2}");
  Inputs in;
  in.set(stage);
  stage.run();
  // d(p) = 0.03 no longer makes robot; 0.25 m is beyond d_obs; the first superpixel's mean
  // (0.2, 0.2, 1.115) is 0.115 m from the left links: obstacle.
  EXPECT_EQ(stage.output<plexus::Labels>("categories")->values,
            (std::vector<std::uint32_t>{cat::obstacle_left, cat::obstacle_left, cat::other,
                                        cat::other}));
}

TEST(SelfIdentificationStage, RefusesSuperpixelsOfAnotherCloud) {
  StageHarness stage("self_identification");
  Inputs in;
  in.set(stage);
  auto other = std::make_shared<plexus::Cloud>(*in.cloud);
  other->points.push_back(pcl::PointXYZ(0, 0, 0));
  stage.set_input("clusters", plexus::Clusters::of(other, in.superpixels));
  const std::string e = error_of(stage);
  EXPECT_NE(e.find("segments a cloud of 5 points but input 'cloud' has 4"), std::string::npos)
      << e;
}

TEST(SelfIdentificationStage, RefusesInputsInAnotherFrame) {
  StageHarness stage("self_identification");
  Inputs in;
  plexus::Skeleton s = skeleton();
  s.frame_id = "base";
  in.set(stage, s);
  const std::string e = error_of(stage);
  EXPECT_NE(e.find("'skeleton' is in frame 'base' but input 'cloud' is in frame 'camera'"),
            std::string::npos)
      << e;
}

TEST(SelfIdentificationStage, RefusesAMisalignedDistance) {
  StageHarness stage("self_identification");
  Inputs in;
  in.distance.values.push_back(1.0f);
  in.set(stage);
  EXPECT_NE(error_of(stage).find("'distance' has 5 values"), std::string::npos);
}

TEST(SelfIdentificationStage, RefusesANegativeThreshold) {
  EXPECT_NE(plexus::testing::params_error("self_identification", "{d_th: -0.1}").find("d_th"),
            std::string::npos);
}

}  // namespace
}  // namespace plexus::segmenters
