// ground_tracker_test.cpp — the Kalman filter against hand-computed numbers, and the stage on
// scenes built here: ground removal on a floor and a box, the vehicle floor of seed 002, V
// gated, re-acquisition after N frames, the walking sway tracked.
//
//   ninja -C build ground_tracker_test && ctest --test-dir build -R GroundTracker
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ground_kalman.hpp"
#include "ground_plane.hpp"
#include "ground_tracker.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::segmenters {
namespace {

using plexus::testing::StageHarness;

constexpr double kDeg = M_PI / 180.0;

TEST(GroundKalman, PredictAndUpdateMatchTheHandComputedNumbers) {
  GroundKalmanOptions o;
  o.process_sigma = {0.01, 0.02, 0.1};       // Q = diag(1e-4, 4e-4, 1e-2)
  o.measurement_sigma = {0.03, 0.04, 0.2};   // R = diag(9e-4, 1.6e-3, 4e-2)
  o.max_prediction_sigma = {1.0, 1.0, 1.0};  // the cap out of reach here: the next test's
  GroundKalman kf(o);
  kf.reset({0.0, 0.0, 1.0});                 // P = R
  kf.predict();                              // P = diag(1e-3, 2e-3, 5e-2)
  EXPECT_NEAR(kf.covariance()(0, 0), 1e-3, 1e-12);
  EXPECT_NEAR(kf.covariance()(1, 1), 2e-3, 1e-12);
  EXPECT_NEAR(kf.covariance()(2, 2), 5e-2, 1e-12);
  const Eigen::Vector3d z(0.01, -0.02, 1.1);
  // S = P + R = diag(1.9e-3, 3.6e-3, 9e-2); y = (0.01, -0.02, 0.1):
  // y' S^-1 y = 1e-4 / 1.9e-3 + 4e-4 / 3.6e-3 + 1e-2 / 9e-2 = 0.0526316 + 0.1111111 + 0.1111111
  EXPECT_NEAR(kf.mahalanobis2(z), 0.2748538, 1e-6);
  ASSERT_TRUE(kf.update(z));
  // K = P S^-1 = diag(10/19, 5/9, 5/9); x = K y; P = (I - K) P.
  EXPECT_NEAR(kf.state().x(), 0.01 * 10 / 19, 1e-12);
  EXPECT_NEAR(kf.state().y(), -0.02 * 5 / 9, 1e-12);
  EXPECT_NEAR(kf.state().z(), 1.0 + 0.1 * 5 / 9, 1e-12);
  EXPECT_NEAR(kf.covariance()(0, 0), 1e-3 * 9 / 19, 1e-12);
  EXPECT_NEAR(kf.covariance()(1, 1), 2e-3 * 4 / 9, 1e-12);
  EXPECT_NEAR(kf.covariance()(2, 2), 5e-2 * 4 / 9, 1e-12);
}

TEST(GroundKalman, GatesAHeightJumpAndKeepsItsState) {
  GroundKalman kf;  // the defaults: sway 0.5°, 0.5°, 5 mm; measurement 1°, 1°, 2 cm; gate 11.34
  kf.reset({0.0, 0.0, 1.2});
  for (int i = 0; i < 30; ++i) {
    kf.predict();
    ASSERT_TRUE(kf.update({0.0, 0.0, 1.2}));
  }
  kf.predict();
  // A vehicle floor 0.15 m up: the lowest of seed 002's floor heights.
  EXPECT_GT(kf.mahalanobis2({0.0, 0.0, 1.05}), 11.34);
  EXPECT_FALSE(kf.update({0.0, 0.0, 1.05}));
  EXPECT_DOUBLE_EQ(kf.state().z(), 1.2);
  EXPECT_TRUE(kf.update({0.0, 0.0, 1.19}));
}

TEST(GroundKalman, ThePredictionStopsWideningWithTheGroundOutOfView) {
  // Ten seconds at 30 fps without a measurement (the robot standing before the vehicle floor):
  // P's diagonal stops at max_prediction_sigma^2 and the vehicle floor 0.15 m up stays gated.
  GroundKalman kf;
  kf.reset({0.0, 0.0, 1.2});
  for (int i = 0; i < 300; ++i) kf.predict();
  EXPECT_NEAR(kf.covariance()(2, 2), 0.03 * 0.03, 1e-12);
  EXPECT_NEAR(kf.covariance()(0, 0), 0.02625 * 0.02625, 1e-12);
  EXPECT_GT(kf.mahalanobis2({0.0, 0.0, 1.05}), 11.34);
  EXPECT_LT(kf.mahalanobis2({0.0, 0.0, 1.12}), 11.34);  // an 8 cm step still passes
}

TEST(GroundKalman, PlaneStatePointsTheNormalUp) {
  const Eigen::Vector3d n = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                            Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = plane_state(n, 1.5), down = plane_state(-2.0 * n, -3.0);
  EXPECT_NEAR(up.x(), 0.1, 1e-12);
  EXPECT_NEAR(up.y(), 0.0, 1e-12);
  EXPECT_NEAR(up.z(), 1.5, 1e-12);
  EXPECT_TRUE(down.isApprox(up, 1e-12));
  EXPECT_TRUE(state_normal(up).isApprox(n, 1e-12));
}

// Points of the patch x in [x0, x1], y in [-w, w], every `step` m, at height z in frame
// `head` (z up, the sensor at the origin); `input_from_level` tilts the scene.
void add_patch(plexus::Cloud& c, double x0, double x1, double w, double z, double step = 0.03,
               const Eigen::Isometry3d& input_from_level = Eigen::Isometry3d::Identity()) {
  for (double x = x0; x <= x1 + 1e-9; x += step)
    for (double y = -w; y <= w + 1e-9; y += step) {
      const Eigen::Vector3d p = input_from_level * Eigen::Vector3d(x, y, z);
      c.points.push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
    }
}

plexus::Cloud head_cloud(double stamp = 0.0) {
  plexus::Cloud c;
  c.frame_id = "head";
  c.stamp = stamp;
  return c;
}

// The ground 1.2 m below the head (Hubo 2+'s sensor head), from 0.5 to 2.5 m ahead.
plexus::Cloud ground_scene(double height = 1.2, double stamp = 0.0) {
  plexus::Cloud c = head_cloud(stamp);
  add_patch(c, 0.5, 2.5, 1.0, -height);
  return c;
}

std::vector<double> series(StageHarness& s, const std::string& name) {
  return s.results().series().at(name).values();
}

TEST(GroundTracker, RemovesTheFloorUnderABoxAndRectifies) {
  StageHarness tracker("ground_tracker");
  // The head pitched 5° and rolled 3° above a floor 1.2 m down; a box of 11 x 11 x 4 points
  // 0.1 to 0.4 m above the floor.
  const Eigen::Isometry3d tilt(Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d::UnitX()));
  plexus::Cloud c = head_cloud(2.0);
  add_patch(c, 0.5, 2.5, 1.0, -1.2, 0.03, tilt);
  const std::size_t floor_points = c.size();
  for (double h : {0.1, 0.2, 0.3, 0.4}) add_patch(c, 1.35, 1.65, 0.15, -1.2 + h, 0.03, tilt);
  const std::size_t box_points = c.size() - floor_points;
  ASSERT_EQ(box_points, 4u * 11u * 11u);
  tracker.set_input("cloud", c);
  tracker.run();
  const auto ground = tracker.output<GroundPlane>("ground");
  EXPECT_TRUE(ground->accepted);
  EXPECT_NEAR(ground->height, 1.2, 1e-3);
  EXPECT_NEAR(ground->normal.dot(tilt.linear() * Eigen::Vector3d::UnitZ()), 1.0, 1e-6);
  const auto obstacles = tracker.output<plexus::Cloud>("obstacles");
  EXPECT_EQ(obstacles->size(), box_points);
  EXPECT_EQ(series(tracker, "ground_points"), std::vector<double>{double(floor_points)});
  for (const auto& p : obstacles->points) EXPECT_GT(p.z, 0.09);
  const auto rectified = tracker.output<plexus::Cloud>("cloud");
  ASSERT_EQ(rectified->size(), c.size());
  EXPECT_EQ(rectified->frame_id, "ground");
  EXPECT_EQ(rectified->stamp, 2.0);
  for (std::size_t i = 0; i < floor_points; ++i) ASSERT_NEAR(rectified->points[i].z, 0.0, 1e-3);
  const auto pose = tracker.output<plexus::Pose>("rectification");
  EXPECT_EQ(pose->frame_id, "ground");
  EXPECT_EQ(pose->sensor_frame_id, "head");
  const Eigen::Vector3d on_floor = tilt * Eigen::Vector3d(1.0, 0.5, -1.2);
  EXPECT_NEAR((pose->world_from_sensor * on_floor).z(), 0.0, 1e-3);
  EXPECT_NEAR((pose->world_from_sensor * Eigen::Vector3d::Zero()).z(), 1.2, 1e-3);
}

// Seed 002, V: docking beside the vehicle, the nearest large plane is its floor 0.25 m above
// the ground (1.2 x 1.6 m of it, 0.5 to 1.7 m ahead); the ground shows beyond it.
plexus::Cloud vehicle_scene(double stamp) {
  plexus::Cloud c = head_cloud(stamp);
  add_patch(c, 0.5, 1.7, 0.8, -1.2 + 0.25);
  add_patch(c, 1.8, 2.5, 1.0, -1.2);
  return c;
}

TEST(GroundTracker, TheBandAndTheGateKeepTheGroundBesideAVehicleFloor) {
  // The default: the vehicle floor 0.25 m up is outside track_band (0.1 m) of the prediction,
  // never a candidate; without the band the gate rejects it; without both the tracker locks
  // onto it (seed 002, V's failure).
  enum Mode { band, gate_only, neither };
  for (Mode mode : {band, gate_only, neither}) {
    StageHarness tracker("ground_tracker", mode == band        ? "{}"
                                           : mode == gate_only ? "{track_band: 0}"
                                                               : "{track_band: 0, gate: 1e9}");
    for (int f = 0; f < 10; ++f) {
      tracker.set_input("cloud", ground_scene(1.2, f / 30.0));
      tracker.run();
    }
    for (int f = 10; f < 40; ++f) {
      tracker.set_input("cloud", vehicle_scene(f / 30.0));
      tracker.run();
    }
    const auto ground = tracker.output<GroundPlane>("ground");
    const auto& counters = tracker.results().counters();
    if (mode == neither) {
      EXPECT_NEAR(ground->height, 0.95, 0.01);
      EXPECT_EQ(counters.at("gated"), 0);
      continue;
    }
    EXPECT_NEAR(ground->height, 1.2, 0.005) << mode;
    EXPECT_TRUE(ground->accepted) << mode;  // on the ground beyond the vehicle
    EXPECT_EQ(counters.at("gated"), mode == gate_only ? 30 : 0);
    EXPECT_EQ(counters.at("reacquired"), 0);
    // The vehicle floor is an obstacle: 41 x 54 points (0.03 m apart), 0.25 m up.
    EXPECT_EQ(tracker.output<plexus::Cloud>("obstacles")->size(), 41u * 54u);
    if (mode == band) {  // ... and outside the band on each vehicle frame
      const auto outside = series(tracker, "outside_band_points");
      EXPECT_EQ(outside.back(), 41.0 * 54.0);
    }
  }
}

TEST(GroundTracker, ReacquiresAfterNFramesWithoutAnAcceptedFit) {
  // A window wider than the 0.3 m step (the default 0.1 m refuses it: the next test).
  // No track_band either: the step's plane reaches the gate.
  StageHarness tracker("ground_tracker",
                       "{reacquire_after: 5, reacquire_window: 0.5, track_band: 0}");
  for (int f = 0; f < 3; ++f) {
    tracker.set_input("cloud", ground_scene(1.2, f / 30.0));
    tracker.run();
  }
  // The ground is 0.3 m nearer from now on (the robot stood on a platform): gated 4 frames,
  // then on the 5th the miss count reaches reacquire_after and the nearest patch wins.
  for (int f = 3; f < 9; ++f) {
    tracker.set_input("cloud", ground_scene(0.9, f / 30.0));
    tracker.run();
    const auto ground = tracker.output<GroundPlane>("ground");
    EXPECT_NEAR(ground->height, f < 7 ? 1.2 : 0.9, 0.005) << "frame " << f;
  }
  EXPECT_EQ(series(tracker, "accepted"), (std::vector<double>{1, 1, 1, 0, 0, 0, 0, 1, 1}));
  const auto& counters = tracker.results().counters();
  EXPECT_EQ(counters.at("acquired"), 1);
  EXPECT_EQ(counters.at("reacquired"), 1);
  EXPECT_EQ(counters.at("gated"), 5);
}

TEST(GroundTracker, ReacquisitionStaysWithinItsWindow) {
  // The same 0.3 m step with the default reacquire_window (0.1 m): the tracker keeps its
  // prediction, every frame a miss, the step's plane gated by the gate and by the window.
  StageHarness tracker("ground_tracker", "{reacquire_after: 5, track_band: 0}");
  for (int f = 0; f < 3; ++f) {
    tracker.set_input("cloud", ground_scene(1.2, f / 30.0));
    tracker.run();
  }
  for (int f = 3; f < 20; ++f) {
    tracker.set_input("cloud", ground_scene(0.9, f / 30.0));
    tracker.run();
    EXPECT_NEAR(tracker.output<GroundPlane>("ground")->height, 1.2, 0.005) << "frame " << f;
  }
  const auto& counters = tracker.results().counters();
  EXPECT_EQ(counters.at("reacquired"), 0);
  EXPECT_GE(counters.at("gated"), 17);
}

TEST(GroundTracker, NoGroundInViewAfterAcquisitionIsACountedFrame) {
  // Acquired, then 20 frames of only a wall 1.5 m ahead (the robot facing the vehicle's side
  // up close): every frame a miss (accepted 0, the wall too_tilted), the prediction held and
  // published, never re-acquired on the wall.
  StageHarness tracker("ground_tracker", "{reacquire_after: 5}");
  for (int f = 0; f < 3; ++f) {
    tracker.set_input("cloud", ground_scene(1.2, f / 30.0));
    tracker.run();
  }
  for (int f = 3; f < 23; ++f) {
    plexus::Cloud wall = head_cloud(f / 30.0);
    for (double y = -1.0; y <= 1.0; y += 0.03)
      for (double z = -1.1; z <= 0.5; z += 0.03)
        wall.points.push_back(pcl::PointXYZ(1.5f, float(y), float(z)));
    tracker.set_input("cloud", wall);
    tracker.run();
    EXPECT_NEAR(tracker.output<GroundPlane>("ground")->height, 1.2, 0.005) << "frame " << f;
    EXPECT_FALSE(tracker.output<GroundPlane>("ground")->accepted) << "frame " << f;
  }
  const auto accepted = series(tracker, "accepted");
  EXPECT_EQ(std::count(accepted.begin(), accepted.end(), 0.0), 20);
  const auto& counters = tracker.results().counters();
  EXPECT_EQ(counters.at("reacquired"), 0);
  EXPECT_GE(counters.at("too_tilted"), 16);  // the wall, on each re-acquisition attempt
}

TEST(GroundTracker, FollowsTheWalkingSway) {
  StageHarness tracker("ground_tracker");
  // 2 s of walking at 30 fps: the head sways ±3° forward and ±2° sideways at 1 Hz and bobs
  // ±1 cm at 2 Hz.
  double worst = 0.0;
  for (int f = 0; f < 60; ++f) {
    const double t = f / 30.0;
    const double pitch = 3 * kDeg * std::sin(2 * M_PI * t), roll = 2 * kDeg * std::cos(2 * M_PI * t);
    const double height = 1.2 + 0.01 * std::sin(4 * M_PI * t);
    const Eigen::Isometry3d sway(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
    plexus::Cloud c = head_cloud(t);
    add_patch(c, 0.5, 2.5, 1.0, -height, 0.03, sway);
    tracker.set_input("cloud", c);
    tracker.run();
    const auto g = tracker.output<GroundPlane>("ground");
    const Eigen::Vector3d truth = sway.linear() * Eigen::Vector3d::UnitZ();
    worst = std::max(worst, std::acos(std::min(1.0, g->normal.dot(truth))) / kDeg);
  }
  EXPECT_EQ(tracker.results().counters().at("gated"), 0);
  for (double a : series(tracker, "accepted")) EXPECT_EQ(a, 1.0);
  EXPECT_LT(worst, 1.0) << "worst tilt error " << worst << "°";
}

TEST(GroundTracker, AFrameBeforeAnyGroundIsAnError) {
  StageHarness tracker("ground_tracker");
  plexus::Cloud wall = head_cloud();
  for (double y = -1; y <= 1; y += 0.03)
    for (double z = -1; z <= 1; z += 0.03)
      wall.points.push_back(pcl::PointXYZ(1.0f, float(y), float(z)));
  tracker.set_input("cloud", wall);
  try {
    tracker.run();
    FAIL() << "a wall was taken for the ground";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no ground acquired yet"), std::string::npos);
  }
  EXPECT_EQ(tracker.results().counters().at("too_tilted"), 1);
}

TEST(GroundTracker, RefusesMoreInliersThanSampledPoints) {
  const std::string e = plexus::testing::params_error("ground_tracker",
                                                      "{max_points: 200, min_inliers: 300}");
  EXPECT_NE(e.find("min_inliers exceeds max_points"), std::string::npos) << e;
}

}  // namespace
}  // namespace plexus::segmenters
