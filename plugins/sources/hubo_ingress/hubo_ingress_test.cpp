// hubo_ingress_test.cpp — tests of seed 002's ingress scene (hubo_ingress.hpp) and of the
// `hubo_ingress` source stage as a pipeline loads it: determinism, the ground and the vehicle
// floor where the rays meet them in both cameras, textured and registered colour, the
// unicycle under a Twist, a contact at a box, the truth outputs and the target zone.
//   build/tests/hubo_ingress_test
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "hubo_ingress.hpp"
#include "modal_walker.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/modal_command.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

using plexus::testing::StageHarness;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Twist command(double v, double w) {
  Twist t;
  t.linear.x() = v;
  t.angular.z() = w;
  return t;
}

bool same_mat(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(HuboIngress, SameSeedGivesIdenticalOutputs) {
  const std::string params = "{seed: 5}";
  StageHarness a("hubo_ingress", params), b("hubo_ingress", params);
  for (int k = 0; k < 6; ++k) {
    for (StageHarness* h : {&a, &b}) {
      h->set_input("cmd_vel", command(0.5, 0.1));
      h->run();
    }
    for (const char* n : {"0", "1"}) {
      EXPECT_TRUE(same_mat(a.output<DepthImage>(std::string("depth_") + n)->depth,
                           b.output<DepthImage>(std::string("depth_") + n)->depth));
      EXPECT_TRUE(same_mat(a.output<ColorImage>(std::string("color_") + n)->image,
                           b.output<ColorImage>(std::string("color_") + n)->image));
      const auto ca = a.output<Cloud>(std::string("cloud_") + n);
      const auto cb = b.output<Cloud>(std::string("cloud_") + n);
      ASSERT_EQ(ca->size(), cb->size());
      EXPECT_EQ(std::memcmp(ca->points.points.data(), cb->points.points.data(),
                            ca->size() * sizeof(pcl::PointXYZ)), 0);
    }
    EXPECT_TRUE(a.output<Odometry>("truth")->samples[0].pose.matrix() ==
                b.output<Odometry>("truth")->samples[0].pose.matrix());
  }
  StageHarness other("hubo_ingress", "{seed: 6}"), same("hubo_ingress", "{seed: 5}");
  other.run();
  same.run();
  EXPECT_FALSE(same_mat(other.output<ColorImage>("color_0")->image,
                        same.output<ColorImage>("color_0")->image));
  EXPECT_FALSE(same_mat(other.output<DepthImage>("depth_1")->depth,
                        same.output<DepthImage>("depth_1")->depth));
}

// Where the ray of pixel (u, v) meets the plane z = height, as a depth (optical z), and the
// point it meets.
double plane_depth(const Eigen::Isometry3d& camera, const PixelRays& rays, int u, int v,
                   double height, Eigen::Vector3d* at) {
  const Eigen::Vector3d d = camera.linear() * rays.direction(u, v);
  const double s = (height - camera.translation().z()) / d.z();
  *at = camera.translation() + s * d;
  return s;
}

// Counts the pixels of camera `index` whose depth is the ray's meeting with z = height inside
// the (world) rectangle x in [x0, x1], y in [y0, y1], checking each against the geometry.
int pixels_on_plane(const HuboIngress& scene, int index, double height, double x0, double x1,
                    double y0, double y1) {
  HuboCameraFrame frame;
  scene.render(index, 0, frame);
  const PixelRays rays(scene.config().camera);
  const Eigen::Isometry3d camera = scene.world_from_optical(index);
  int matched = 0;
  for (int v = 0; v < rays.height(); v += 4) {
    for (int u = 0; u < rays.width(); u += 4) {
      const int surface = frame.surface[static_cast<std::size_t>(v) * rays.width() + u];
      Eigen::Vector3d at;
      const double expected = plane_depth(camera, rays, u, v, height, &at);
      if (expected <= 0.0 || at.x() < x0 || at.x() > x1 || at.y() < y0 || at.y() > y1)
        continue;
      const float z = frame.cloud.at(u, v).z;
      if (surface != (height == 0.0 ? 0 : 1) || !std::isfinite(z)) continue;
      EXPECT_NEAR(z, expected, 1e-4) << index << ": " << u << ", " << v;
      EXPECT_EQ(frame.depth.at<std::uint16_t>(v, u), std::lround(z * 1000.0));
      ++matched;
    }
  }
  return matched;
}

HuboIngressConfig exact_config() {
  HuboIngressConfig c;
  c.depth.noise_k = 0.0;
  c.depth.resolution = 0.0;
  return c;
}

TEST(HuboIngress, GroundAndVehicleFloorWhereTheRaysMeetThem) {
  for (const double floor : {0.25, 0.35}) {
    HuboIngressConfig c = exact_config();
    c.floor_height = floor;
    HuboIngress start(c);
    // From the start both cameras see the ground between the robot and the vehicle.
    EXPECT_GT(pixels_on_plane(start, 0, 0.0, -1.0, 3.3, -3.0, 3.0), 300);
    EXPECT_GT(pixels_on_plane(start, 1, 0.0, -1.0, 3.3, -3.0, 3.0), 1000);
    // At P_entry, facing in, both see the floor: world x in [3.4, 4.6], y in [-0.5, 0.1].
    const Eigen::Isometry3d entry = start.entry_pose();
    c.start_x = entry.translation().x();
    c.start_y = entry.translation().y();
    c.start_yaw = 0.0;
    HuboIngress docked(c);
    EXPECT_GT(pixels_on_plane(docked, 1, floor, 3.42, 4.2, -0.48, 0.08), 500) << floor;
    // The upper camera (7.5° down) sees it from further back.
    c.obstacles.clear();
    c.start_x = 1.9;
    HuboIngress back(c);
    EXPECT_GT(pixels_on_plane(back, 0, floor, 3.42, 4.5, -0.48, 0.08), 100) << floor;
    // The lower camera's optical axis meets the vehicle floor at its centre pixel.
    HuboCameraFrame frame;
    docked.render(1, 0, frame);
    Eigen::Vector3d at;
    const PixelRays rays(c.camera);
    const double expected =
        plane_depth(docked.world_from_optical(1), rays, 159, 119, floor, &at);
    EXPECT_NEAR(frame.cloud.at(159, 119).z, expected, 1e-4);
    EXPECT_NEAR(at.y(), -0.2, 0.01);
    EXPECT_GT(at.x(), 3.4);
  }
}

TEST(HuboIngress, CamerasAreMountedAsTheSeedSays) {
  const HuboIngress scene{HuboIngressConfig{}};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Isometry3d camera = scene.world_from_optical(i);
    const Eigen::Vector3d axis = camera.linear().col(2);
    const double down = -std::asin(axis.z()) / kDeg;
    EXPECT_NEAR(down, i == 0 ? 7.5 : 52.5, 1e-6);
    EXPECT_NEAR(camera.translation().z(), 1.2 + (i == 0 ? 0.03 : -0.03), 1e-9);
  }
  const PinholeCamera& k = scene.config().camera;
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_NEAR(2.0 * std::atan(0.5 * k.width / k.fx) / kDeg, 60.0, 1e-9);
}

TEST(HuboIngress, ColourIsTexturedAndRegistered) {
  StageHarness sim("hubo_ingress", "{}");
  sim.run();
  for (const char* n : {"0", "1"}) {
    const auto depth = sim.output<DepthImage>(std::string("depth_") + n);
    const auto color = sim.output<ColorImage>(std::string("color_") + n);
    ASSERT_EQ(color->image.type(), CV_8UC3);
    EXPECT_EQ(color->image.size(), depth->depth.size());
    EXPECT_EQ(depth->depth.type(), CV_16UC1);
    EXPECT_EQ(color->intrinsics.fx, depth->intrinsics.fx);
    EXPECT_EQ(color->intrinsics.cy, depth->intrinsics.cy);
    cv::Mat grey;
    cv::cvtColor(color->image, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(grey, corners, 500, 0.01, 5.0);
    EXPECT_GT(corners.size(), 150u) << n;
    const auto cloud = sim.output<Cloud>(std::string("cloud_") + n);
    EXPECT_EQ(cloud->points.width, static_cast<std::uint32_t>(depth->depth.cols));
  }
}

TEST(HuboIngress, ASidestepMovesAlongTheBodysLeftAxis) {
  HuboIngressConfig c;
  c.obstacles.clear();
  c.start_yaw = 0.5;
  HuboIngress scene(c);
  scene.advance(2.0, 0.0, 0.1, 0.0);
  EXPECT_NEAR(scene.x(), -0.2 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(scene.y(), 0.2 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(scene.yaw(), 0.5, 1e-12);
  // With a turn: the exact integral of R(yaw(s)) (vx, vy), against fine Euler steps.
  HuboIngress arc(c), euler(c);
  arc.advance(1.0, 0.3, -0.1, 0.4);
  double x = euler.x(), y = euler.y(), yaw = euler.yaw();
  for (int k = 0; k < 1000000; ++k) {
    const double h = 1e-6, mid = yaw + 0.4 * h / 2;
    x += h * (0.3 * std::cos(mid) + 0.1 * std::sin(mid));
    y += h * (0.3 * std::sin(mid) - 0.1 * std::cos(mid));
    yaw += 0.4 * h;
  }
  EXPECT_NEAR(arc.x(), x, 1e-9);
  EXPECT_NEAR(arc.y(), y, 1e-9);
  EXPECT_NEAR(arc.yaw(), 0.9, 1e-12);
}

TEST(ModalWalker, RunsEachDirectiveToItsEndOneAtATime) {
  HuboIngressConfig c;
  c.obstacles.clear();
  HuboIngress scene(c);
  ModalWalkerConfig w;
  w.scale_error = 0.0;
  w.yaw_drift = 0.0;
  ModalWalker walker(w, 1);
  ASSERT_TRUE(walker.command({ModalKind::step_forward, 0.6}));  // 1.2 s at 0.5 m/s
  EXPECT_FALSE(walker.command({ModalKind::turn_left, 1.0}));    // busy: ignored
  EXPECT_EQ(walker.ignored(), 1);
  for (int k = 0; k < 30; ++k) walker.advance(scene, 1.0 / 30);
  EXPECT_TRUE(walker.busy());
  EXPECT_NEAR(scene.x(), 0.5, 1e-9);
  for (int k = 0; k < 30; ++k) walker.advance(scene, 1.0 / 30);
  EXPECT_FALSE(walker.busy());
  EXPECT_NEAR(scene.x(), 0.6, 1e-9);  // stopped at 0.6, stood for the rest
  EXPECT_NEAR(scene.y(), 0.0, 1e-12);
  ASSERT_TRUE(walker.command({ModalKind::turn_left, M_PI / 2}));
  walker.advance(scene, 4.0);
  EXPECT_NEAR(scene.yaw(), M_PI / 2, 1e-9);
  ASSERT_TRUE(walker.command({ModalKind::sidestep_right, 0.15}));  // 1 s at 0.15 m/s
  walker.advance(scene, 2.0);
  EXPECT_NEAR(scene.x(), 0.75, 1e-9);  // facing +y, its right is +x
  EXPECT_NEAR(scene.y(), 0.0, 1e-9);
  ASSERT_TRUE(walker.command({ModalKind::step_backward, 0.2}));
  walker.advance(scene, 0.1);
  ASSERT_TRUE(walker.command({ModalKind::stop, 0.0}));  // ends it at once
  EXPECT_FALSE(walker.busy());
  walker.advance(scene, 1.0);
  EXPECT_NEAR(scene.y(), -0.05, 1e-9);
  EXPECT_EQ(walker.directives(), 4);
  EXPECT_THROW(walker.command({ModalKind::step_forward, -0.1}), Error);
  EXPECT_THROW(walker.command({ModalKind::turn_left, std::nan("")}), Error);
}

TEST(ModalWalker, OpenLoopErrorsAreDrawnPerDirectiveAndRepeatForASeed) {
  HuboIngressConfig c;
  c.obstacles.clear();
  const auto walk = [&](std::uint64_t seed) {
    HuboIngress scene(c);
    ModalWalker walker(ModalWalkerConfig{}, seed);
    for (int i = 0; i < 4; ++i) {
      walker.command({ModalKind::step_forward, 0.5});
      walker.advance(scene, 2.0);
    }
    return Eigen::Vector3d(scene.x(), scene.y(), scene.yaw());
  };
  const Eigen::Vector3d a = walk(3), b = walk(3), other = walk(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  // 4 x 0.5 m with 3 % per directive and 1 deg/m slip: near 2 m, not exactly.
  EXPECT_NEAR(a.x(), 2.0, 0.2);
  EXPECT_GT(std::abs(a.x() - 2.0), 1e-6);
  EXPECT_GT(std::abs(a.z()), 1e-6);
  EXPECT_LT(std::abs(a.z()), 0.3);
}

TEST(HuboIngress, TheStageTakesModalDirectivesAndEndsOnAReachedGoal) {
  StageHarness sim("hubo_ingress",
                   "{obstacles: [], step_scale_error: 0, walk_yaw_drift: 0, rate_hz: 10}");
  sim.run();  // frame 0 at t = 0
  sim.set_input("command", ModalCommand{ModalKind::step_forward, 0.2});
  sim.run();  // t = 0.1: 0.05 m walked
  sim.clear_inputs();
  for (int k = 0; k < 5; ++k) sim.run();
  const auto truth = sim.output<Odometry>("truth");
  EXPECT_NEAR(truth->samples.back().pose.translation().x(), 0.2, 0.03 + 1e-9);  // the sway
  EXPECT_EQ(sim.results().summaries().at("directives"), Results::Summary(1.0));
  sim.set_input("command", ModalCommand{ModalKind::step_forward, 0.2});
  sim.set_input("cmd_vel", command(0.1, 0.0));
  EXPECT_THROW(sim.run(), Error);
  sim.clear_inputs();
  Goal done;
  done.all_reached = true;
  sim.set_input("goal", done);
  sim.run();
  EXPECT_TRUE(sim.ended());
}

TEST(HuboIngress, FollowsATwistAsAUnicycle) {
  HuboIngressConfig c;
  c.obstacles.clear();
  HuboIngress scene(c);
  const double v = 0.4, w = 0.3;
  for (int k = 0; k < 90; ++k) scene.advance(1.0 / 30.0, {v, w});
  const double t = 3.0;
  EXPECT_NEAR(scene.x(), v / w * std::sin(w * t), 1e-9);
  EXPECT_NEAR(scene.y(), v / w * (1.0 - std::cos(w * t)), 1e-9);
  EXPECT_NEAR(scene.yaw(), w * t, 1e-9);
  EXPECT_NEAR(scene.distance_walked(), v * t, 1e-6);
  EXPECT_GT(scene.sway_amplitude(), 0.99);

  StageHarness sim("hubo_ingress", "{obstacles: []}");
  double lateral = 0.0;
  for (int k = 0; k <= 90; ++k) {  // 3 s at 30 Hz
    sim.set_input("cmd_vel", command(v, w));
    sim.run();
    const Eigen::Vector3d p = sim.output<Odometry>("truth")->samples[0].pose.translation();
    const double tk = k / 30.0;
    const Eigen::Vector2d ideal(v / w * std::sin(w * tk), v / w * (1.0 - std::cos(w * tk)));
    lateral = std::max(lateral, (p.head<2>() - ideal).norm());
  }
  EXPECT_LT(lateral, 0.0301);  // the sway: at most 3 cm off the unicycle
  EXPECT_GT(lateral, 0.02);
  EXPECT_NEAR(std::get<double>(sim.results().summaries().at("distance_walked")), v * 3.0, 1e-6);
}

TEST(HuboIngress, StopsAtABoxAndCountsAContact) {
  StageHarness sim("hubo_ingress", "{obstacles: [1.5, 0.0, 0, 0.4, 0.4, 0.5]}");
  for (int k = 0; k <= 120; ++k) {  // 4 s at 0.5 m/s toward the box's face at x = 1.3
    sim.set_input("cmd_vel", command(0.5, 0.0));
    sim.run();
  }
  const Eigen::Isometry3d pose = sim.output<Odometry>("truth")->samples[0].pose;
  EXPECT_NEAR(pose.translation().x(), 1.3 - 0.2, 0.01);
  EXPECT_EQ(sim.results().counters().at("contacts"), 1);
  EXPECT_NEAR(std::get<double>(sim.results().summaries().at("distance_walked")), 1.1, 0.01);
}

TEST(HuboIngress, TruthOutputsFollowTheParameters) {
  StageHarness sim("hubo_ingress",
                   "{vehicle: [5.0, 1.0, -90], floor_height: 0.3, standoff: 0.3, "
                   "start: [0.5, -0.5, 10]}");
  sim.run();
  const auto entry = sim.output<Goal>("truth_entry");
  EXPECT_NEAR(entry->pose.x, 5.0 - 0.6 - 0.3, 1e-9);
  EXPECT_NEAR(entry->pose.y, 1.0 - 0.2, 1e-9);
  EXPECT_NEAR(entry->pose.yaw, 0.0, 1e-9);
  const auto floor = sim.output<Path>("truth_floor");
  ASSERT_EQ(floor->poses.size(), 4u);
  EXPECT_NEAR(floor->poses[0].x, 4.4, 1e-9);  // the doorway edge: world x = 4.4
  EXPECT_NEAR(floor->poses[1].x, 4.4, 1e-9);
  EXPECT_NEAR(floor->poses[0].y, 1.1, 1e-9);
  EXPECT_NEAR(floor->poses[1].y, 0.5, 1e-9);
  EXPECT_NEAR(floor->poses[2].x, 5.6, 1e-9);
  EXPECT_NEAR(floor->length, 2 * (0.6 + 1.2), 1e-9);
  const auto truth = sim.output<Odometry>("truth");
  ASSERT_EQ(truth->samples.size(), 1u);
  EXPECT_EQ(truth->frame_id, "world");
  EXPECT_NEAR(truth->samples[0].pose.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(truth->samples[0].pose.translation().y(), -0.5, 1e-12);
  const Eigen::Matrix3d r = truth->samples[0].pose.linear();
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), 10.0 * kDeg, 1e-12);
  EXPECT_EQ(*sim.stamp(), 0.0);
  sim.run();
  EXPECT_EQ(*sim.stamp(), 1.0 / 30.0);
}

TEST(HuboIngress, InZoneOnlyWithinTheTargetZone) {
  // Default P_entry: (3.15, -0.2), facing +x.
  StageHarness at("hubo_ingress", "{start: [3.17, -0.17, 2]}");
  at.run();
  EXPECT_EQ(at.results().series().at("in_zone").values().back(), 1.0);
  for (const char* start : {"[3.09, -0.2, 0]", "[3.15, -0.26, 0]", "[3.15, -0.2, 3]"}) {
    StageHarness off("hubo_ingress", std::string("{start: ") + start + "}");
    off.run();
    EXPECT_EQ(off.results().series().at("in_zone").values().back(), 0.0) << start;
  }
}

TEST(HuboIngress, RefusesAStartInsideAnObstacle) {
  EXPECT_ANY_THROW(StageHarness("hubo_ingress", "{start: [1.6, -0.1, 0]}"));
  EXPECT_ANY_THROW(StageHarness("hubo_ingress", "{obstacles: [1, 2, 3]}"));
}

// The culled, tiled ray cast against the straightforward one: every output bit for bit.
void expect_render_matches_reference(const HuboIngress& scene, std::uint64_t frame,
                                     const std::string& what, int* primitive_pixels) {
  for (int index = 0; index < 2; ++index) {
    HuboCameraFrame fast, reference;
    scene.render(index, frame, fast);
    scene.render_reference(index, frame, reference);
    const std::string where = what + ", camera " + std::to_string(index);
    EXPECT_TRUE(same_mat(fast.depth, reference.depth)) << where;
    EXPECT_TRUE(same_mat(fast.color, reference.color)) << where;
    EXPECT_EQ(fast.surface, reference.surface) << where;
    ASSERT_EQ(fast.cloud.size(), reference.cloud.size()) << where;
    EXPECT_EQ(fast.cloud.width, reference.cloud.width) << where;
    EXPECT_EQ(fast.cloud.height, reference.cloud.height) << where;
    int differing = 0;
    for (std::size_t i = 0; i < fast.cloud.size(); ++i) {
      const pcl::PointXYZ& a = fast.cloud.points[i];
      const pcl::PointXYZ& b = reference.cloud.points[i];
      for (const auto& [x, y] : {std::pair{a.x, b.x}, {a.y, b.y}, {a.z, b.z}}) {
        if (std::isnan(x) != std::isnan(y) ||
            (!std::isnan(x) && std::memcmp(&x, &y, sizeof(float)) != 0))
          ++differing;
      }
    }
    EXPECT_EQ(differing, 0) << where;
    for (const int s : reference.surface) *primitive_pixels += s > 0 ? 1 : 0;
  }
}

TEST(HuboIngress, CulledRenderIsBitIdenticalToTheReference) {
  struct Case {
    std::string what;
    HuboIngressConfig config;
    double v, w;  // the walk between the compared frames
  };
  std::vector<Case> cases;
  const auto add = [&](const std::string& what, double v, double w, auto&& edit) {
    Case c{what, HuboIngressConfig{}, v, w};
    edit(c.config);
    cases.push_back(c);
  };
  add("walking from the start", 0.5, 0.05, [](HuboIngressConfig&) {});
  add("turning in place, seed 7", 0.0, 1.0, [](HuboIngressConfig& c) { c.depth.seed = 7; });
  add("near the doorway, floor 0.15", 0.3, -0.2, [](HuboIngressConfig& c) {
    c.floor_height = 0.15;
    c.start_x = 3.0;
    c.start_y = -0.2;
  });
  add("beside the vehicle, floor 0.40, seed 3", 0.2, 0.6, [](HuboIngressConfig& c) {
    c.floor_height = 0.40;
    c.depth.seed = 3;
    c.start_x = 4.0;
    c.start_y = -1.0;
    c.start_yaw = 1.2;
  });
  add("far, no obstacles", 1.0, 0.0, [](HuboIngressConfig& c) {
    c.obstacles.clear();
    c.start_x = -4.0;
    c.start_y = 1.5;
    c.start_yaw = -0.2;
  });
  add("facing away, seed 11", 0.5, 0.3, [](HuboIngressConfig& c) {
    c.depth.seed = 11;
    c.start_yaw = 3.0;
  });
  // Bounds that reach the camera's plane or hold the camera: a tall box just ahead, and the
  // robot standing inside another (its rays leave through the faces: the hit is the exit).
  add("a tall box just ahead", 0.0, 0.4, [](HuboIngressConfig& c) {
    c.obstacles = {{0.3, 0.0, 0.2, 0.2, 0.6, 2.5}, {-0.2, 0.6, 0.0, 0.3, 0.3, 1.5}};
  });
  add("inside a box", 0.0, 0.5, [](HuboIngressConfig& c) {
    c.obstacles = {{0.0, 0.0, 0.3, 1.0, 0.8, 2.0}};
  });
  add("on the vehicle floor", 0.0, 0.8, [](HuboIngressConfig& c) {
    c.start_x = 4.2;
    c.start_y = -0.2;
    c.start_yaw = 1.5707963267948966;
  });
  int primitive_pixels = 0;
  for (const Case& c : cases) {
    HuboIngress scene(c.config);
    for (std::uint64_t frame = 0; frame < 5; ++frame) {
      expect_render_matches_reference(scene, frame, c.what + ", frame " + std::to_string(frame),
                                       &primitive_pixels);
      scene.advance(0.4, {c.v, c.w});
    }
  }
  // Not vacuous: many rays met the vehicle and the boxes, not only the ground and the sky.
  EXPECT_GT(primitive_pixels, 200000);
}

}  // namespace
}  // namespace plexus::sources
