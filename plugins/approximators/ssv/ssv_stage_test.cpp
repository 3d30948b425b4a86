// ssv_stage_test.cpp — the ssv stage as a pipeline loads it, through StageHarness.
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"
#include "ssv_test_shapes.hpp"

namespace plexus::approximators {
namespace {

using plexus::testing::StageHarness;

std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("ssv", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

std::string run_error(StageHarness& stage) {
  try {
    stage.run();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

plexus::Pose pose_at(const Eigen::Vector3d& position) {
  plexus::Pose p;
  p.world_from_sensor = Eigen::Translation3d(position) * Eigen::Isometry3d::Identity();
  p.sensor_frame_id = "camera";
  return p;
}

// Three clusters: a near box (split), a rod (one line-SSV), a ball (one point-SSV).
plexus::Clusters scene(const std::string& frame = plexus::kWorldFrame) {
  auto cloud = std::make_shared<plexus::Cloud>();
  cloud->frame_id = frame;
  cloud->stamp = 4.5;
  plexus::Clusters c;
  c.indices.push_back(ssv_shapes::add_visible_box(cloud->points, {1.0, 0.0, 0.15},
                                                  {0.5, 0.4, 0.3}, {0, 0, 1.6}, 0.01));
  c.indices.push_back(ssv_shapes::add_rod(cloud->points, {1.2, 0.8, 0.5}, {0, 0, 1}, 1.0, 0.02,
                                          500));
  c.indices.push_back(ssv_shapes::add_sphere(cloud->points, {1.0, -0.8, 0.2}, 0.2, 1000));
  c.cloud = cloud;
  c.frame_id = frame;
  c.stamp = 4.5;
  return c;
}

TEST(SsvStage, OneObstaclePerClusterInTheWorldFrame) {
  StageHarness stage("ssv");
  stage.set_input("clusters", scene());
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));
  stage.run();
  const auto out = stage.output<plexus::Obstacles>("obstacles");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->frame_id, plexus::kWorldFrame);
  EXPECT_EQ(out->stamp, 4.5);
  ASSERT_EQ(out->objects.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(out->objects[k].id, static_cast<std::int64_t>(k));
    EXPECT_EQ(out->objects[k].state, plexus::ObstacleState::phantom);
    EXPECT_EQ(out->objects[k].velocity, Eigen::Vector3d::Zero());
  }
  EXPECT_GE(out->objects[0].point_ssvs.size() + out->objects[0].line_ssvs.size(), 2u);
  EXPECT_EQ(out->objects[1].line_ssvs.size(), 1u);
  EXPECT_TRUE(out->objects[1].point_ssvs.empty());
  EXPECT_EQ(out->objects[2].point_ssvs.size(), 1u);
  EXPECT_TRUE(out->objects[2].line_ssvs.empty());
  EXPECT_NEAR((out->objects[2].centroid - Eigen::Vector3d(1.0, -0.8, 0.2)).norm(), 0.0, 1e-3);

  const auto& series = stage.results().series();
  ASSERT_EQ(series.at("objects").values().size(), 1u);
  EXPECT_EQ(series.at("objects").values()[0], 3.0);
  EXPECT_EQ(series.at("line_ssvs").values()[0],
            static_cast<double>(out->objects[0].line_ssvs.size() + 1));
  EXPECT_EQ(series.at("point_ssvs").values()[0],
            static_cast<double>(out->objects[0].point_ssvs.size() + 1));
}

TEST(SsvStage, ThePosePositionIsTheRobotReferencePoint) {
  StageHarness stage("ssv");
  stage.set_input("clusters", scene());
  stage.set_input("pose", pose_at({-1.0, 0.0, 1.6}));  // the box is 2 m away on the ground
  stage.run();
  const auto& box = stage.output<plexus::Obstacles>("obstacles")->objects[0];
  EXPECT_EQ(box.point_ssvs.size() + box.line_ssvs.size(), 1u);
}

TEST(SsvStage, ParametersReachTheApproximator) {
  StageHarness stage("ssv", "{n_steps: 0}");
  stage.set_input("clusters", scene());
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));
  stage.run();
  const auto& box = stage.output<plexus::Obstacles>("obstacles")->objects[0];
  EXPECT_EQ(box.point_ssvs.size() + box.line_ssvs.size(), 1u);
}

TEST(SsvStage, EmptyClustersGiveEmptyObstacles) {
  StageHarness stage("ssv");
  plexus::Clusters none;
  auto cloud = std::make_shared<plexus::Cloud>();
  cloud->frame_id = plexus::kWorldFrame;
  none.cloud = cloud;
  none.stamp = 2.0;
  stage.set_input("clusters", none);
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));
  stage.run();
  const auto out = stage.output<plexus::Obstacles>("obstacles");
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->objects.empty());
  EXPECT_EQ(out->stamp, 2.0);
  EXPECT_EQ(stage.results().series().at("objects").values()[0], 0.0);
}

TEST(SsvStage, CameraFrameClustersAreRefused) {
  StageHarness stage("ssv");
  stage.set_input("clusters", scene("camera"));
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));
  EXPECT_NE(run_error(stage).find("needs a cloud in frame 'world' but got one in frame 'camera'"),
            std::string::npos);
}

TEST(SsvStage, BadInputIsAnError) {
  StageHarness stage("ssv");
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));

  plexus::Clusters no_cloud;
  stage.set_input("clusters", no_cloud);
  EXPECT_EQ(run_error(stage), "ssv: the clusters carry no cloud");

  plexus::Clusters bad = scene();
  bad.indices[1].push_back(1000000);
  stage.set_input("clusters", bad);
  EXPECT_NE(run_error(stage).find("ssv: cluster 1: point index 1000000 is outside the cloud"),
            std::string::npos);

  plexus::Clusters empty_cluster = scene();
  empty_cluster.indices[2].clear();
  stage.set_input("clusters", empty_cluster);
  EXPECT_EQ(run_error(stage), "ssv: cluster 2: the cluster holds no points");

  plexus::Clusters mislabelled = scene();
  mislabelled.frame_id = "camera";
  stage.set_input("clusters", mislabelled);
  EXPECT_NE(run_error(stage).find("clusters are in frame 'camera'"), std::string::npos);

  stage.set_input("clusters", scene());
  plexus::Pose nan_pose = pose_at({0.0, 0.0, 1.6});
  nan_pose.world_from_sensor.translation().x() = std::nan("");
  stage.set_input("pose", nan_pose);
  EXPECT_NE(run_error(stage).find("ssv: the pose holds NaN"), std::string::npos);

  plexus::Pose odom_pose = pose_at({0.0, 0.0, 1.6});
  odom_pose.frame_id = "odom";
  stage.set_input("pose", odom_pose);
  EXPECT_NE(run_error(stage).find("parent frame is 'odom'"), std::string::npos);
}

TEST(SsvStage, ParametersAreValidated) {
  EXPECT_EQ(params_error("{}"), "");
  EXPECT_EQ(params_error("{xi1_point: 0.7, xi2_point: 0.1, xi2_line: 0.2, d_min: 2, "
                         "v_min: 0.001, n_steps: 3, split_axis: min, min_part_points: 5}"),
            "");
  EXPECT_NE(params_error("{xi1_point: 1.5}").find("xi1_point"), std::string::npos);
  EXPECT_NE(params_error("{xi2_line: -0.1}").find("xi2_line"), std::string::npos);
  EXPECT_NE(params_error("{d_min: -1}").find("d_min"), std::string::npos);
  EXPECT_NE(params_error("{v_min: -1}").find("v_min"), std::string::npos);
  EXPECT_NE(params_error("{n_steps: -1}").find("n_steps"), std::string::npos);
  EXPECT_NE(params_error("{n_steps: 1.5}").find("n_steps"), std::string::npos);
  EXPECT_NE(params_error("{split_axis: middle}").find("split_axis"), std::string::npos);
  EXPECT_NE(params_error("{min_part_points: 0}").find("min_part_points"), std::string::npos);
  EXPECT_NE(params_error("{leaf: 0.01}").find("unknown parameter 'leaf'"), std::string::npos);
}

TEST(SsvStage, PortsAreThoseOfTheContract) {
  StageHarness stage("ssv");
  EXPECT_THROW(stage.set_input("cloud", plexus::Cloud{}), std::logic_error);
  EXPECT_THROW(stage.set_input("clusters", plexus::Cloud{}), std::logic_error);
  stage.set_input("clusters", scene());
  stage.set_input("pose", pose_at({0.0, 0.0, 1.6}));
  stage.run();
  EXPECT_TRUE(stage.has_output("obstacles"));
}

}  // namespace
}  // namespace plexus::approximators
