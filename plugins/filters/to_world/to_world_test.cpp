// to_world_test.cpp — the transform and the frame/pose checks of to_world, called directly.
#include "to_world.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plexus/error.hpp"

namespace plexus::filters {
namespace {

using plexus::Cloud;
using plexus::Pose;
using plexus::filters::transform_to_world;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 4 × 3 organized camera cloud with one NaN pixel.
Cloud organized_camera_cloud() {
  Cloud c;
  c.frame_id = "camera";
  c.stamp = 12.5;
  c.points.resize(12);
  c.points.width = 4;
  c.points.height = 3;
  c.points.is_dense = false;
  for (std::size_t i = 0; i < c.points.size(); ++i)
    c.points[i] = pcl::PointXYZ(0.1f * i, -0.2f * i, 1.0f + 0.05f * i);
  c.points[5] = pcl::PointXYZ(kNaN, 0.3f, 2.0f);  // NaN in x only: the whole point must go NaN
  return c;
}

// The optical camera (x right, y down, z forward) 1.5 m above the world origin, looking
// along world x: world x = camera z, world y = -camera x, world z = -camera y.
Pose camera_pose() {
  Pose p;
  Eigen::Matrix3d r;
  r << 0, 0, 1,
      -1, 0, 0,
      0, -1, 0;
  p.world_from_sensor.linear() = r;
  p.world_from_sensor.translation() = Eigen::Vector3d(0.2, -0.1, 1.5);
  p.sensor_frame_id = "camera";
  return p;
}

std::string message_of(const Cloud& cloud, const Pose& pose) {
  try {
    transform_to_world(cloud, pose);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ToWorld, MovesEveryPointByThePoseAndKeepsTheLayout) {
  const Cloud in = organized_camera_cloud();
  const Pose pose = camera_pose();
  const Cloud out = transform_to_world(in, pose);

  EXPECT_EQ(out.frame_id, plexus::kWorldFrame);
  EXPECT_EQ(out.points.header.frame_id, plexus::kWorldFrame);
  EXPECT_EQ(out.stamp, 12.5);
  EXPECT_EQ(out.points.width, 4u);
  EXPECT_EQ(out.points.height, 3u);
  EXPECT_FALSE(out.points.is_dense);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (i == 5) continue;
    const Eigen::Vector3d c = in.points[i].getVector3fMap().cast<double>();
    const Eigen::Vector3d expected(c.z() + 0.2, -c.x() - 0.1, -c.y() + 1.5);
    EXPECT_NEAR(out.points[i].x, expected.x(), 1e-6) << "point " << i;
    EXPECT_NEAR(out.points[i].y, expected.y(), 1e-6) << "point " << i;
    EXPECT_NEAR(out.points[i].z, expected.z(), 1e-6) << "point " << i;
  }
  EXPECT_TRUE(std::isnan(out.points[5].x));
  EXPECT_TRUE(std::isnan(out.points[5].y));
  EXPECT_TRUE(std::isnan(out.points[5].z));
}

TEST(ToWorld, SensorOriginBecomesThePoseTranslation) {
  const Cloud out = transform_to_world(organized_camera_cloud(), camera_pose());
  EXPECT_NEAR(out.points.sensor_origin_.x(), 0.2, 1e-6);
  EXPECT_NEAR(out.points.sensor_origin_.y(), -0.1, 1e-6);
  EXPECT_NEAR(out.points.sensor_origin_.z(), 1.5, 1e-6);
  const Eigen::Matrix3f r = out.points.sensor_orientation_.toRotationMatrix();
  EXPECT_TRUE(r.isApprox(camera_pose().world_from_sensor.linear().cast<float>(), 1e-6f));
}

TEST(ToWorld, AcceptsAPoseThatNamesNoSensorFrame) {
  Pose pose = camera_pose();
  pose.sensor_frame_id.clear();
  Cloud in = organized_camera_cloud();
  in.frame_id = "left_camera";
  EXPECT_EQ(transform_to_world(in, pose).frame_id, plexus::kWorldFrame);
}

TEST(ToWorld, RefusesACloudAlreadyInTheWorldNamingBothFrames) {
  Cloud in = organized_camera_cloud();
  in.frame_id = plexus::kWorldFrame;
  const std::string msg = message_of(in, camera_pose());
  EXPECT_NE(msg.find("already in frame 'world'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'camera'"), std::string::npos) << msg;
}

TEST(ToWorld, RefusesACloudOfAnotherSensorNamingBothFrames) {
  Cloud in = organized_camera_cloud();
  in.frame_id = "head_camera";
  const std::string msg = message_of(in, camera_pose());
  EXPECT_NE(msg.find("'head_camera'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'camera'"), std::string::npos) << msg;
}

TEST(ToWorld, RefusesAPoseIntoAnotherParentFrame) {
  Pose pose = camera_pose();
  pose.frame_id = "odom";
  const std::string msg = message_of(organized_camera_cloud(), pose);
  EXPECT_NE(msg.find("'odom'"), std::string::npos) << msg;
}

TEST(ToWorld, RefusesANaNPose) {
  Pose pose = camera_pose();
  pose.world_from_sensor.translation().y() = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = message_of(organized_camera_cloud(), pose);
  EXPECT_NE(msg.find("to_world"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
}

TEST(ToWorld, RefusesANonOrthonormalRotation) {
  Pose pose = camera_pose();
  pose.world_from_sensor.linear() *= 1.05;  // a scaled rotation, like an uncleaned R
  const std::string msg = message_of(organized_camera_cloud(), pose);
  EXPECT_NE(msg.find("orthonormal"), std::string::npos) << msg;
}

TEST(ToWorld, KeepsAnEmptyCloudEmpty) {
  Cloud in;
  in.frame_id = "camera";
  const Cloud out = transform_to_world(in, camera_pose());
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(out.frame_id, plexus::kWorldFrame);
}

}  // namespace
}  // namespace plexus::filters
