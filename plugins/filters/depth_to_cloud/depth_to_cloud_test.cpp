// depth_to_cloud_test.cpp — back-projection values, invalid depths, and the stage's frame/stamp.
#include "depth_to_cloud.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include <plexus/error.hpp>
#include <plexus/testing/gtest.hpp>

namespace plexus::filters {
namespace {

plexus::DepthImage small_image() {
  plexus::DepthImage d;
  d.depth = cv::Mat(3, 4, CV_16UC1, cv::Scalar(2000));
  d.depth_scale = 1000;
  d.intrinsics = {500.0, 400.0, 1.5, 1.0};
  return d;
}

TEST(DepthToCloud, BackProjectsEquationOne) {
  plexus::DepthImage d = small_image();
  d.depth.at<std::uint16_t>(2, 3) = 1500;
  pcl::PointCloud<pcl::PointXYZ> pts;
  plexus::filters::back_project(d, 0.0, pts);
  ASSERT_EQ(pts.width, 4u);
  ASSERT_EQ(pts.height, 3u);
  const pcl::PointXYZ& p = pts.at(3, 2);  // (column u, row v)
  EXPECT_NEAR(p.z, 1.5, 1e-6);
  EXPECT_NEAR(p.x, (3 - 1.5) * 1.5 / 500.0, 1e-6);
  EXPECT_NEAR(p.y, (2 - 1.0) * 1.5 / 400.0, 1e-6);
  const pcl::PointXYZ& q = pts.at(0, 0);
  EXPECT_NEAR(q.x, (0 - 1.5) * 2.0 / 500.0, 1e-6);
  EXPECT_NEAR(q.y, (0 - 1.0) * 2.0 / 400.0, 1e-6);
}

TEST(DepthToCloud, InvalidDepthsBecomeNaN) {
  plexus::DepthImage d;
  d.depth = cv::Mat(1, 5, CV_32FC1);
  d.depth.at<float>(0, 0) = 0.0f;
  d.depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  d.depth.at<float>(0, 2) = -1.0f;
  d.depth.at<float>(0, 3) = 6.0f;  // beyond max_depth
  d.depth.at<float>(0, 4) = 4.0f;
  d.intrinsics = {500.0, 500.0, 2.0, 0.0};
  pcl::PointCloud<pcl::PointXYZ> pts;
  plexus::filters::back_project(d, 5.0, pts);
  for (int u = 0; u < 4; ++u) EXPECT_TRUE(std::isnan(pts[u].z)) << "pixel " << u;
  EXPECT_FLOAT_EQ(pts[4].z, 4.0f);
  EXPECT_NEAR(pts[4].x, 2.0 * 4.0 / 500.0, 1e-6);
  plexus::filters::back_project(d, 0.0, pts);  // no limit
  EXPECT_FLOAT_EQ(pts[3].z, 6.0f);
}

TEST(DepthToCloud, RejectsBadImages) {
  pcl::PointCloud<pcl::PointXYZ> pts;
  plexus::DepthImage d = small_image();
  d.depth = cv::Mat(3, 4, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(plexus::filters::back_project(d, 0.0, pts), plexus::Error);
  d = small_image();
  d.intrinsics.fx = 0;
  EXPECT_THROW(plexus::filters::back_project(d, 0.0, pts), plexus::Error);
  d = small_image();
  d.depth = cv::Mat();
  EXPECT_THROW(plexus::filters::back_project(d, 0.0, pts), plexus::Error);
}

TEST(DepthToCloudStage, KeepsFrameAndStamp) {
  plexus::testing::StageHarness stage("depth_to_cloud", "{max_depth: 1.9}");
  plexus::DepthImage d = small_image();
  d.depth.at<std::uint16_t>(1, 1) = 1000;
  d.frame_id = "left_camera";
  d.stamp = 12.5;
  stage.set_input("depth", d);
  stage.run();
  auto cloud = stage.output<plexus::Cloud>("cloud");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->frame_id, "left_camera");
  EXPECT_EQ(cloud->stamp, 12.5);
  EXPECT_TRUE(cloud->organized());
  EXPECT_FLOAT_EQ(cloud->points.at(1, 1).z, 1.0f);
  EXPECT_TRUE(std::isnan(cloud->points.at(0, 0).z));  // 2 m > max_depth
}

}  // namespace
}  // namespace plexus::filters
