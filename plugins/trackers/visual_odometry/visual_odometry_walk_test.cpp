// visual_odometry_walk_test.cpp — visual_odometry on seed 002's embedded walk (plexus's
// hubo_ingress scene): Hubo 2+ walks ~3 m at 0.5 m/s with its gait sway (±3 cm, ±2° at 1.8 Hz),
// straight and with a turn in place, and one head camera feeds VisualOdometry; the issue's
// target is a drift of at most 2 % of the distance walked.
//
//   ctest --test-dir build -R VisualOdometryWalk --output-on-failure
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "hubo_ingress.hpp"
#include "visual_odometry.hpp"

namespace plexus::trackers {
namespace {

using plexus::sources::HuboCameraFrame;
using plexus::sources::HuboIngress;
using plexus::sources::HuboIngressConfig;

struct Leg {
  double seconds, v, w;  // a command held this long: m/s, rad/s
};

struct WalkResult {
  double distance = 0;           // m walked (the unicycle's path)
  double translation_error = 0;  // m, the end camera position against the truth
  double rotation_error = 0;     // deg
  int failures = 0, keyframes = 0, frames = 0;
  std::int64_t contacts = 0;
};

// The robot starts at (0, 0.45) heading +x, clear of the boxes and the vehicle on both paths.
WalkResult walk(int camera, const std::vector<Leg>& legs) {
  HuboIngressConfig config;
  config.start_y = 0.45;
  HuboIngress scene(config);
  const PinholeIntrinsics k{config.camera.fx, config.camera.fy, config.camera.cx,
                            config.camera.cy};
  VisualOdometry vo{VisualOdometryParams{}};
  WalkResult out;
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity(), estimate = first;
  std::uint64_t frame = 0;
  const auto step = [&] {
    HuboCameraFrame f;
    scene.render(camera, frame, f);
    cv::Mat gray, metres;
    cv::cvtColor(f.color, gray, cv::COLOR_BGR2GRAY);
    f.depth.convertTo(metres, CV_32F, 0.001);  // mm; 0 (no return) stays 0
    const VoFrame r = vo.process(gray, metres, k);
    if (frame == 0) first = scene.world_from_optical(camera);
    estimate = r.odom_from_camera;
    out.failures += r.failed ? 1 : 0;
    out.keyframes += r.new_keyframe ? 1 : 0;
    ++frame;
  };
  step();
  for (const Leg& leg : legs)
    for (int i = 0; i < int(std::lround(leg.seconds * 30)); ++i) {
      scene.advance(1.0 / 30, {leg.v, leg.w});
      step();
    }
  const Eigen::Isometry3d truth = first.inverse() * scene.world_from_optical(camera);
  const Eigen::Isometry3d error = truth.inverse() * estimate;
  out.distance = scene.distance_walked();
  out.translation_error = (estimate.translation() - truth.translation()).norm();
  out.rotation_error = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
  out.frames = int(frame);
  out.contacts = scene.contacts();
  std::cout << "camera " << camera << ": " << out.frames << " frames, " << out.distance
            << " m walked, end error " << out.translation_error * 100 << " cm ("
            << 100 * out.translation_error / out.distance << " %), " << out.rotation_error
            << " deg; keyframes " << out.keyframes << ", failures " << out.failures << "\n";
  return out;
}

const std::vector<Leg> kStraight{{6.0, 0.5, 0.0}};
// 1.5 m, a quarter turn to the left in place, 1.5 m
const std::vector<Leg> kTurn{{3.0, 0.5, 0.0}, {M_PI, 0.0, 0.5}, {3.0, 0.5, 0.0}};

// The lower camera (1) sees the textured ground near: measured 0.24 % straight and 0.41 % with
// the turn, bounded at 0.5 %. The upper one (0) sees the scene farther off and keeps fewer
// tracks: measured 1.01 % and 1.60 %, bounded at the 2 %.
void expect_drift_within_target(const std::vector<Leg>& legs) {
  for (int camera : {0, 1}) {
    const WalkResult r = walk(camera, legs);
    EXPECT_EQ(r.contacts, 0);
    EXPECT_NEAR(r.distance, 3.0, 0.05);
    EXPECT_EQ(r.failures, 0) << "camera " << camera;
    EXPECT_LE(r.translation_error, (camera == 1 ? 0.005 : 0.02) * r.distance)
        << "camera " << camera;
  }
}

TEST(VisualOdometryWalk, DriftsAtMostTwoPercentWalkingStraight) {
  expect_drift_within_target(kStraight);
}

TEST(VisualOdometryWalk, DriftsAtMostTwoPercentWithATurnInPlace) {
  expect_drift_within_target(kTurn);
}

}  // namespace
}  // namespace plexus::trackers
