// plugins/approximators/doorway/doorway_hubo_test.cpp — the doorway stage on seed 002's
// embedded scene (plexus::sources::HuboIngress) against its truth: both cameras rendered, their
// clouds moved into the world by the cameras' true poses, the ground (z ≤ 0.05 m) dropped,
// cropped to the vehicle's footprint + 0.2 m, and the stage run with the vehicle's pose on
// input `vehicle` (the axis) and the robot's on `robot`.
//
//   ninja -C build doorway_hubo_test && PLEXUS_PLUGIN_PATH=build/lib/plexus/plugins \
//       build/tests/doorway_hubo_test     # prints one line per configuration
//
// Seed 002 §III: the floor rectangle is "accurate when the whole floor region is visible, and
// conservative when it is not": every edge within 5 cm of the truth from standpoints that see
// the whole floor, inside it (to 2 cm) from those that do not. min_fill (0.25) was chosen on
// the configurations of TunedOn and the tuned heights of FromTheStartOverNoiseFrames; the
// others were looked at only once it was fixed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <plexus/testing/gtest.hpp>
#include <plexus/types/cloud.hpp>
#include <plexus/types/navigation.hpp>
#include <plexus/types/pose.hpp>

#include "doorway.hpp"
#include "hubo_ingress.hpp"

namespace plexus::approximators {
namespace {

using plexus::sources::HuboCameraFrame;
using plexus::sources::HuboIngress;
using plexus::sources::HuboIngressConfig;

constexpr double kDeg = M_PI / 180.0;
constexpr int kChassis = 1;  // HuboCameraFrame::surface of the chassis, whose top is the floor

struct Capture {
  plexus::Cloud cloud;
  double coverage = 0.0;  // share of the floor's 10 cm blocks (the pedals' excluded) seen
  // Shares of the 2 cm cells seen in the pedals' band x_v [0.38, 0.46] (their footprints
  // excluded) and in a band as long in the floor's middle, x_v [0.1, 0.18].
  double pedal_band = 0.0, middle_band = 0.0;
};

// Both cameras' clouds in the world, ground dropped, cropped to the vehicle's footprint +
// 0.2 m and below the roof; and how much of the true floor the cameras see.
Capture capture(const HuboIngress& scene, std::uint64_t noise_frame) {
  Capture c;
  c.cloud.frame_id = "world";
  const Eigen::Isometry3d vehicle_from_world = scene.world_from_vehicle().inverse();
  const double h = scene.config().floor_height;
  constexpr double kBlock = 0.1;
  const int nx = int(std::lround((HuboIngress::kFloorX1 - HuboIngress::kFloorX0) / kBlock));
  const int ny = int(std::lround(2 * HuboIngress::kHalfWidth / kBlock));
  std::vector<char> seen(std::size_t(nx * ny), 0);
  std::vector<char> fine(4 * 60, 0);  // [band][x cell 0..3][y cell 0..59]: pedal, middle
  std::vector<char> fine_middle(4 * 60, 0);
  for (int i = 0; i < 2; ++i) {
    HuboCameraFrame frame;
    scene.render(i, noise_frame, frame);
    const Eigen::Isometry3d world_from_optical = scene.world_from_optical(i);
    for (std::size_t k = 0; k < frame.cloud.size(); ++k) {
      const auto& p = frame.cloud[k];
      if (!std::isfinite(p.z)) continue;
      const Eigen::Vector3d w = world_from_optical * Eigen::Vector3d(p.x, p.y, p.z);
      const Eigen::Vector3d v = vehicle_from_world * w;
      const int bx = int(std::floor((v.x() - HuboIngress::kFloorX0) / kBlock));
      const int by = int(std::floor((v.y() + HuboIngress::kHalfWidth) / kBlock));
      if (frame.surface[k] == kChassis && std::abs(v.z() - h) < 0.01 && bx >= 0 && bx < nx &&
          by >= 0 && by < ny)
        seen[std::size_t(by * nx + bx)] = 1;
      if (frame.surface[k] == kChassis && std::abs(v.z() - h) < 0.01 &&
          std::abs(v.y()) < HuboIngress::kHalfWidth) {
        const int cy = int(std::floor((v.y() + HuboIngress::kHalfWidth) / 0.02));
        if (v.x() >= 0.38 && v.x() < 0.46) fine[std::size_t(int((v.x() - 0.38) / 0.02) * 60 + cy)] = 1;
        if (v.x() >= 0.10 && v.x() < 0.18)
          fine_middle[std::size_t(int((v.x() - 0.10) / 0.02) * 60 + cy)] = 1;
      }
      if (w.z() <= 0.05 || w.z() > 1.8) continue;
      if (std::abs(v.x()) > HuboIngress::kHalfLength + 0.2 ||
          std::abs(v.y()) > HuboIngress::kHalfWidth + 0.2)
        continue;
      c.cloud.points.push_back(pcl::PointXYZ(float(w.x()), float(w.y()), float(w.z())));
    }
  }
  // The pedals stand on the floor at x_v [0.38, 0.46], y_v [0.12, 0.38] and hide what is under
  // and behind them from every standpoint: their blocks do not count.
  int blocks = 0, seen_blocks = 0;
  for (int by = 0; by < ny; ++by)
    for (int bx = 0; bx < nx; ++bx) {
      const double x = HuboIngress::kFloorX0 + bx * kBlock;
      const double y = -HuboIngress::kHalfWidth + by * kBlock;
      if (x < 0.46 && x + kBlock > 0.38 && y < 0.38 && y + kBlock > 0.12) continue;
      ++blocks;
      seen_blocks += seen[std::size_t(by * nx + bx)];
    }
  c.coverage = double(seen_blocks) / blocks;
  int band = 0, band_seen = 0, middle_seen = 0;
  for (int cx = 0; cx < 4; ++cx)
    for (int cy = 0; cy < 60; ++cy) {
      const double y = -HuboIngress::kHalfWidth + (cy + 0.5) * 0.02;
      middle_seen += fine_middle[std::size_t(cx * 60 + cy)];
      if ((y > 0.12 && y < 0.22) || (y > 0.28 && y < 0.38)) continue;
      ++band;
      band_seen += fine[std::size_t(cx * 60 + cy)];
    }
  c.pedal_band = double(band_seen) / band;
  c.middle_band = middle_seen / 240.0;
  return c;
}

struct Outcome {
  bool found = false;
  double coverage = 0.0;
  // Per edge (seat x_v0, dashboard x_v1, doorway y_v0, far side y_v1): how far the rectangle's
  // edge lies outside the truth (negative: inside), m.
  std::array<double, 4> outside{};
  double worst = 0.0;        // largest |outside|
  double entry_xy = 0.0, entry_yaw_deg = 0.0;
  double length = 0.0;
  double pedal_band = 0.0, middle_band = 0.0;
};

struct Standpoint {
  double x, y, yaw_deg;
};

Outcome run_doorway(HuboIngressConfig config, const Standpoint& at,
                    const std::string& params = "", std::uint64_t noise_frame = 0) {
  config.start_x = at.x;
  config.start_y = at.y;
  config.start_yaw = at.yaw_deg * kDeg;
  const HuboIngress scene(config);
  Capture cap = capture(scene, noise_frame);
  plexus::Pose vehicle, robot;
  vehicle.world_from_sensor = scene.world_from_vehicle();
  robot.world_from_sensor = scene.world_from_base();
  plexus::testing::StageHarness door(
      "doorway", "{mode: axis_known, vehicle_width: 1.2, along_range: [-1.2, 1.2], "
                 "length_range: [0.4, 0.8]" + params + "}");
  door.set_input("cloud", cap.cloud);
  door.set_input("vehicle", vehicle);
  door.set_input("robot", robot);
  door.run();
  const auto r = door.output<FloorRectangle>("floor");
  Outcome o;
  o.coverage = cap.coverage;
  o.pedal_band = cap.pedal_band;
  o.middle_band = cap.middle_band;
  if (!r || !r->found) return o;
  o.found = true;
  o.length = r->length;
  const Eigen::Isometry3d vehicle_from_world = scene.world_from_vehicle().inverse();
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& k : r->corners) {
    const Eigen::Vector3d v = vehicle_from_world * Eigen::Vector3d(k.x(), k.y(), 0.0);
    x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
  }
  o.outside = {HuboIngress::kFloorX0 - x0, x1 - HuboIngress::kFloorX1,
               -HuboIngress::kHalfWidth - y0, y1 - HuboIngress::kHalfWidth};
  for (double e : o.outside) o.worst = std::max(o.worst, std::abs(e));
  const Eigen::Isometry3d truth = scene.entry_pose();
  const auto entry = door.output<plexus::Goal>("entry");
  o.entry_xy = std::hypot(entry->pose.x - truth.translation().x(),
                          entry->pose.y - truth.translation().y());
  const double truth_yaw = std::atan2(truth.linear()(1, 0), truth.linear()(0, 0));
  o.entry_yaw_deg = std::abs(std::remainder(entry->pose.yaw - truth_yaw, 2 * M_PI)) / kDeg;
  return o;
}

void print(const char* label, const HuboIngressConfig& c, const Standpoint& at, const Outcome& o) {
  std::printf("%-9s h %.2f vehicle (%.2f, %.2f, %6.1f) robot (%5.2f, %5.2f, %6.1f): coverage "
              "%.2f (pedal band %.2f, middle %.2f), edges outside seat %+.3f dash %+.3f door %+.3f far %+.3f, worst %.3f, "
              "P_entry %.3f m %.2f deg\n",
              label, c.floor_height, c.vehicle_x, c.vehicle_y, c.vehicle_yaw / kDeg, at.x, at.y,
              at.yaw_deg, o.coverage, o.pedal_band, o.middle_band, o.outside[0], o.outside[1], o.outside[2], o.outside[3],
              o.worst, o.entry_xy, o.entry_yaw_deg);
}

HuboIngressConfig scene_config(double floor_height, double vx, double vy, double vyaw_deg) {
  HuboIngressConfig c;
  c.floor_height = floor_height;
  c.vehicle_x = vx;
  c.vehicle_y = vy;
  c.vehicle_yaw = vyaw_deg * kDeg;
  c.obstacles.clear();  // they stand on the default approach; other vehicle poses move it
  return c;
}

// A standpoint `back` m behind P_entry (along its heading), `side` m to its left, turned by
// `turn` deg: near P_entry the lower camera sees the whole floor.
Standpoint near_entry(const HuboIngressConfig& c, double back, double side, double turn) {
  const HuboIngress scene(c);
  const Eigen::Isometry3d e = scene.entry_pose();
  const double yaw = std::atan2(e.linear()(1, 0), e.linear()(0, 0));
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
  const Eigen::Vector2d p = e.translation().head<2>() - back * u + side * v;
  return {p.x(), p.y(), yaw / kDeg + turn};
}

void expect_accurate(const char* label, const HuboIngressConfig& c, const Standpoint& at) {
  const Outcome o = run_doorway(c, at);
  print(label, c, at, o);
  ASSERT_TRUE(o.found);
  // The premise: this standpoint sees the whole floor (a block or two behind the pedals aside).
  EXPECT_GE(o.coverage, 0.95);
  EXPECT_LE(o.worst, 0.05);  // seed 002's target
  EXPECT_LE(o.entry_xy, 0.03);
  EXPECT_LE(o.entry_yaw_deg, 2.5);
}

// `max_coverage`: the premise, how much of the floor this standpoint sees at most.
void expect_conservative(const char* label, const HuboIngressConfig& c, const Standpoint& at,
                         double max_coverage = 1.0) {
  const Outcome o = run_doorway(c, at);
  print(label, c, at, o);
  ASSERT_TRUE(o.found);
  EXPECT_LE(o.coverage, max_coverage);
  for (double e : o.outside) EXPECT_LE(e, 0.02) << "an edge beyond the truth by more than noise";
}

// The configurations min_fill was chosen on: the default vehicle, three floor heights, from
// P_entry (whole floor seen), 0.55 m behind it, and from the start (3.4 m away, which sees the
// floor from end to end but sparsely: its pixel rows are 3-4 cm apart on it).
TEST(DoorwayHubo, TunedOn) {
  for (double h : {0.15, 0.25, 0.40}) {
    HuboIngressConfig c = scene_config(h, 4.0, 0.0, -90.0);
    expect_accurate("entry", c, {3.15, -0.2, 0.0});
    expect_accurate("back", c, {2.6, -0.2, 0.0});
    expect_accurate("start", c, {0.0, 0.0, 0.0});
  }
}

// Held out: other floor heights, vehicle poses and standpoints near P_entry (turned, offset
// along the door), accurate; far away and obliquely, conservative.
TEST(DoorwayHubo, HeldOutFullyVisibleFloorIsAccurate) {
  const std::vector<std::array<double, 4>> scenes = {
      {0.20, 4.0, 0.0, -90.0}, {0.33, 4.6, 0.5, -75.0}, {0.38, 3.8, -0.6, -105.0},
      {0.18, 4.2, 0.3, -98.0}};
  for (const auto& s : scenes) {
    const HuboIngressConfig c = scene_config(s[0], s[1], s[2], s[3]);
    expect_accurate("at entry", c, near_entry(c, 0.0, 0.0, 0.0));
    expect_accurate("behind", c, near_entry(c, 0.3, 0.1, 8.0));
    expect_accurate("turned", c, near_entry(c, 0.1, -0.1, -10.0));
  }
}

TEST(DoorwayHubo, HeldOutPartlyVisibleFloorIsConservative) {
  const std::vector<std::array<double, 4>> scenes = {
      {0.20, 4.0, 0.0, -90.0}, {0.33, 4.6, 0.5, -75.0}, {0.38, 3.8, -0.6, -105.0}};
  for (const auto& s : scenes) {
    const HuboIngressConfig c = scene_config(s[0], s[1], s[2], s[3]);
    expect_conservative("far", c, near_entry(c, 3.6, 0.0, 0.0));
    // Obliquely through the doorway the seat or the dashboard hides a third of the floor.
    expect_conservative("oblique", c, near_entry(c, 1.2, 1.0, -35.0), 0.85);
    expect_conservative("other", c, near_entry(c, 1.2, -1.0, 35.0), 0.85);
  }
}

// From the start, over 10 frames of depth noise: seen from 3.4 m the floor's pixel rows are
// 3-4 cm apart on it, and the pedals' shadows (0.4 m long at that range) hide most of the
// floor behind them: the pedal band is not fully seen and the rectangle may stop before it —
// inside the truth, the seed's conservative case. Heights 0.15, 0.25 and 0.40 were tuned on,
// 0.20 and 0.33 held out.
TEST(DoorwayHubo, FromTheStartOverNoiseFramesIsConservative) {
  for (double h : {0.15, 0.25, 0.40, 0.20, 0.33}) {
    double worst = 0.0, outside = -1.0, entry = 0.0, band = 1.0, middle = 1.0;
    HuboIngressConfig c = scene_config(h, 4.0, 0.0, -90.0);
    c.obstacles = HuboIngressConfig{}.obstacles;
    for (std::uint64_t f = 0; f < 10; ++f) {
      const Outcome o = run_doorway(c, {0.0, 0.0, 0.0}, "", f);
      ASSERT_TRUE(o.found);
      worst = std::max(worst, o.worst);
      for (double e : o.outside) outside = std::max(outside, e);
      entry = std::max(entry, o.entry_xy);
      band = std::min(band, o.pedal_band);
      middle = std::min(middle, o.middle_band);
    }
    std::printf("start, 10 frames, h %.2f: 2 cm cells seen in the pedal band %.2f, in the "
                "middle %.2f; worst edge %.3f m, farthest outside %+.3f m, P_entry %.3f m\n",
                h, band, middle, worst, outside, entry);
    EXPECT_LE(outside, 0.02) << h;
    EXPECT_LE(worst, 0.12) << h;  // the pedal band at most
  }
}

}  // namespace
}  // namespace plexus::approximators
