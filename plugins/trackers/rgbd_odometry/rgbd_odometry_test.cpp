// rgbd_odometry_test.cpp — the rgbd_odometry stage (OpenCV's RgbdOdometry) on a rendered
// textured room with a known camera motion, a frame without depth, and its refusals.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "../common/textured_room.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/pose.hpp"

namespace {

using plexus::ColorImage;
using plexus::DepthImage;
using plexus::PinholeIntrinsics;
using plexus::Pose;
using plexus::testing::StageHarness;

double angle_deg(const Eigen::Matrix3d& r) {
  return std::abs(Eigen::AngleAxisd(r).angle()) * 180 / M_PI;
}

using plexus::trackers::testing::TexturedRoom;

const PinholeIntrinsics kK{525, 525, 319.5, 239.5};  // 640x480

Eigen::Isometry3d motion(int i) {  // forward 1 cm, right 0.3 cm, yaw 0.4° per frame
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.003 * i, 0.0, 0.01 * i);
  t.linear() = Eigen::AngleAxisd(0.4 * M_PI / 180 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return t;
}

void feed(StageHarness& h, const TexturedRoom& room, const Eigen::Isometry3d& camera, double t,
          bool blank_depth = false) {
  ColorImage color;
  DepthImage depth;
  room.render(camera, kK, 640, 480, color, depth);
  if (blank_depth) depth.depth.setTo(0.0f);
  color.stamp = depth.stamp = t;
  h.set_input("color", color);
  h.set_input("depth", depth);
  h.run();
}

std::int64_t counter(StageHarness& h, const std::string& name) {
  const auto& c = h.results().counters();
  return c.count(name) ? c.at(name) : 0;
}

// Measured on this room: frame to frame 2.4 cm, 0.39° at worst over 12 frames (the small
// steps' errors add up); against keyframes 0.3 cm, 0.04°.
void follows_the_motion(const std::string& params, double max_t, double max_r) {
  TexturedRoom room;
  StageHarness odo("rgbd_odometry", params);
  double worst_t = 0, worst_r = 0;
  for (int i = 0; i < 12; ++i) {
    feed(odo, room, motion(i), i / 30.0);
    const auto pose = odo.output<Pose>("pose");
    EXPECT_EQ(pose->frame_id, "odom");
    EXPECT_EQ(pose->sensor_frame_id, "camera");
    EXPECT_EQ(pose->stamp, i / 30.0);
    const Eigen::Isometry3d e = motion(i).inverse() * pose->world_from_sensor;
    if (i == 0) {
      EXPECT_TRUE(e.isApprox(Eigen::Isometry3d::Identity())) << "starts at identity";
    }
    worst_t = std::max(worst_t, e.translation().norm());
    worst_r = std::max(worst_r, angle_deg(e.linear()));
  }
  std::cout << params << ": max error " << worst_t << " m, " << worst_r << " deg, keyframes "
            << counter(odo, "keyframes") << "\n";
  EXPECT_LT(worst_t, max_t);
  EXPECT_LT(worst_r, max_r);
  EXPECT_EQ(counter(odo, "failures"), 0);
}

TEST(RgbdOdometry, FollowsAKnownMotionFrameToFrame) { follows_the_motion("{}", 0.03, 0.5); }

TEST(RgbdOdometry, FollowsAKnownMotionAgainstKeyframes) {
  follows_the_motion("{mode: keyframe, keyframe_translation: 0.04}", 0.01, 0.2);
}

TEST(RgbdOdometry, AFrameWithoutDepthKeepsTheLastPoseAndCountsAFailure) {
  TexturedRoom room;
  StageHarness odo("rgbd_odometry", "{failures_reported_after: 1}");
  feed(odo, room, motion(0), 0.0);
  feed(odo, room, motion(1), 0.1);
  const Eigen::Isometry3d before = odo.output<Pose>("pose")->world_from_sensor;
  feed(odo, room, motion(2), 0.2, true);
  EXPECT_TRUE(odo.output<Pose>("pose")->world_from_sensor.isApprox(before));
  EXPECT_EQ(counter(odo, "failures"), 1);
  EXPECT_EQ(counter(odo, "failure_runs"), 1);
}

TEST(RgbdOdometry, RefusesADepthNotRegisteredToTheColour) {
  TexturedRoom room;
  StageHarness odo("rgbd_odometry");
  ColorImage color;
  DepthImage depth;
  room.render(motion(0), kK, 640, 480, color, depth);
  depth.intrinsics.fx = 300;
  odo.set_input("color", color);
  odo.set_input("depth", depth);
  EXPECT_THROW(odo.run(), plexus::Error);
}

TEST(RgbdOdometry, RefusesContradictoryParameters) {
  EXPECT_THROW(StageHarness("rgbd_odometry", "{min_depth: 5, max_depth: 4}"), std::exception);
}

}  // namespace
