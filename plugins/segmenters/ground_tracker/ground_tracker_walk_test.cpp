// ground_tracker_walk_test.cpp — the tracker on seed 002's walk (§III: the ground plane
// "smoothed over subsequent frames"; §V: the robot walks to the vehicle's doorway): the
// hubo_ingress scene ray-cast for both head cameras every 1/30 s tick, merged into the head
// frame as merge_clouds does, one tracker step per tick, and the plane compared with the truth
// from the scene's swaying head (±3 cm lateral, ±2° pitch at 1.8 Hz while walking at 0.5 m/s).
// The targets: height error ≤ 2 cm and normal error ≤ 1.5° on every frame after the
// acquisition, and never the vehicle floor (0.25 m, or 0.15 m: the nearest to the gate) as the
// robot stands before it.
//
//   ninja -C build ground_tracker_walk_test && ctest --test-dir build -R GroundTrackerWalk
//   GROUND_WALK_VERBOSE=1 build/tests/ground_tracker_walk_test   # the per-walk figures
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "../../filters/merge_clouds/merge_clouds.hpp"
#include "../../sources/hubo_ingress/hubo_ingress.hpp"
#include "ground_tracker.hpp"
#include "plexus/testing/gtest.hpp"

namespace plexus::segmenters {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTick = 1.0 / 30.0;

struct WalkFigures {
  int frames = 0;
  int acquired_at = -1;       // the first frame with an estimate
  double worst_height = 0.0;  // m, over the frames after acquisition
  double worst_normal = 0.0;  // rad
  int gated = 0;              // candidate planes gated, all frames
  int gated_at_vehicle = 0;   // ... in the frames near the vehicle (x > 2.9 m)
  double outside_band_at_vehicle = 0.0;  // points left out by track_band, per frame there
  int vehicle_frames = 0;
  int missed = 0;             // frames without an accepted fit after acquisition
  int reacquired = 0;
  double worst_height_at_vehicle = 0.0;  // m
  double worst_normal_at_vehicle = 0.0;  // rad
  std::string report() const {
    char text[320];
    std::snprintf(text, sizeof text,
                  "%d frames, acquired at %d; worst height %.1f mm, normal %.2f deg; gated %d "
                  "(%d at the vehicle), missed %d, reacquired %d; at the vehicle (%d frames) "
                  "worst height %.1f mm, normal %.2f deg, %.0f points outside the band",
                  frames, acquired_at, worst_height * 1e3, worst_normal / kDeg, gated,
                  gated_at_vehicle, missed, reacquired, vehicle_frames,
                  worst_height_at_vehicle * 1e3, worst_normal_at_vehicle / kDeg,
                  outside_band_at_vehicle);
    return text;
  }
};

// The head's ground plane from the scene: the world's z = 0 seen from the head frame, normal up.
struct TruePlane {
  Eigen::Vector3d normal;
  double d;
};
TruePlane truth(const sources::HuboIngress& scene) {
  const Eigen::Isometry3d w = scene.world_from_head();
  return {w.linear().transpose() * Eigen::Vector3d::UnitZ(), w.translation().z()};
}

// One tick's two views merged into the head frame (merge_clouds, the hubo pipeline's `merge`).
Cloud merged_view(const sources::HuboIngress& scene, std::uint64_t frame) {
  sources::HuboCameraFrame views[2];
  Cloud clouds[2];
  std::vector<filters::MergeSource> sources;
  const Eigen::Isometry3d head_from_world = scene.world_from_head().inverse();
  for (int i = 0; i < 2; ++i) {
    scene.render(i, frame, views[i]);
    clouds[i].points = std::move(views[i].cloud);
    clouds[i].frame_id = "camera_" + std::to_string(i);
    clouds[i].stamp = scene.now();
    sources.push_back({&clouds[i], head_from_world * scene.world_from_optical(i)});
  }
  return filters::merge_clouds(sources, "head").cloud;
}

// The hubo pipeline's tracker parameters (pipelines/hubo.yaml: range 3, reacquire_after 15).
GroundTrackerOptions pipeline_options() {
  GroundTrackerOptions o;
  o.range = 3.0;
  o.reacquire_after = 15;
  return o;
}

// Walks under `command(t)` for `walk_seconds`, then stands `stand_seconds` (the sway fading
// out), a tracker step on every tick. Frames count as "at the vehicle" once the robot is
// within `vehicle_near` of the vehicle's doorway edge in x (world x = 3.4 by default).
WalkFigures walk(const sources::HuboIngressConfig& config,
                 const std::function<Eigen::Vector2d(double)>& command, double walk_seconds,
                 double stand_seconds) {
  sources::HuboIngress scene(config);
  GroundTracker tracker(pipeline_options());
  WalkFigures f;
  const int walking = static_cast<int>(std::lround(walk_seconds / kTick));
  const int total = walking + static_cast<int>(std::lround(stand_seconds / kTick));
  for (int frame = 0; frame < total; ++frame) {
    if (frame > 0) scene.advance(kTick, frame <= walking ? command(scene.now()) : Eigen::Vector2d(0, 0));
    const GroundStep step = tracker.step(merged_view(scene, frame));
    ++f.frames;
    const bool at_vehicle = scene.x() > 2.9;
    f.gated += step.gated;
    if (at_vehicle) {
      f.gated_at_vehicle += step.gated;
      f.outside_band_at_vehicle += double(step.outside_band);
      ++f.vehicle_frames;
    }
    if (!step.has_ground) continue;
    if (f.acquired_at < 0) f.acquired_at = frame;
    if (!step.accepted) ++f.missed;
    if (step.reacquired) ++f.reacquired;
    const TruePlane t = truth(scene);
    const double height = std::abs(step.plane.d - t.d);
    const double normal =
        std::acos(std::clamp(step.plane.normal.dot(t.normal), -1.0, 1.0));
    f.worst_height = std::max(f.worst_height, height);
    f.worst_normal = std::max(f.worst_normal, normal);
    if (std::getenv("GROUND_WALK_FRAMES"))
      std::printf("frame %3d x %.2f accepted %d gated %d height %.1f mm normal %.2f deg\n", frame,
                  scene.x(), step.accepted, step.gated, height * 1e3, normal / kDeg);
    if (at_vehicle) {
      f.worst_height_at_vehicle = std::max(f.worst_height_at_vehicle, height);
      f.worst_normal_at_vehicle = std::max(f.worst_normal_at_vehicle, normal);
    }
  }
  if (f.vehicle_frames > 0) f.outside_band_at_vehicle /= f.vehicle_frames;
  if (std::getenv("GROUND_WALK_VERBOSE")) std::printf("%s\n", f.report().c_str());
  EXPECT_GE(scene.distance_walked(), 0.9 * 0.5 * walk_seconds) << "blocked on the way";
  EXPECT_EQ(scene.contacts(), 0);
  return f;
}

void expect_targets(const WalkFigures& f) {
  EXPECT_EQ(f.acquired_at, 0) << f.report();  // standing at the start, the ground fills the view
  EXPECT_LE(f.worst_height, 0.02) << f.report();
  EXPECT_LE(f.worst_normal, 1.5 * kDeg) << f.report();
  // The vehicle floor 0.15-0.25 m up: a lock onto it would be a 15-25 cm height error.
  EXPECT_LE(f.worst_height_at_vehicle, 0.02) << f.report();
  EXPECT_EQ(f.reacquired, 0) << f.report();
  // At the vehicle its floor fills the lower view and is kept out of the fits by track_band
  // (thousands of points a frame), not by luck.
  EXPECT_GT(f.vehicle_frames, 30) << f.report();
  EXPECT_GT(f.outside_band_at_vehicle, 1000) << f.report();
}

// Straight from (0, -0.2) to P_entry (3.15, -0.2, 0°) at 0.5 m/s: 6.3 s, stopping at P_entry,
// then standing 2 s before the doorway. The box on this line (hubo_ingress's first obstacle)
// is taken away so the walk reaches the vehicle.
sources::HuboIngressConfig straight_to_the_doorway(double floor_height) {
  sources::HuboIngressConfig c;
  c.start_y = -0.2;
  c.floor_height = floor_height;
  c.obstacles.erase(c.obstacles.begin());
  return c;
}

TEST(GroundTrackerWalk, StraightToTheDoorwayWithinTheTargets) {
  const WalkFigures f = walk(straight_to_the_doorway(0.25),
                             [](double) { return Eigen::Vector2d(0.5, 0.0); }, 6.3, 2.0);
  expect_targets(f);
}

TEST(GroundTrackerWalk, TheLowestVehicleFloorIsNeverTakenForTheGround) {
  // 0.15 m: seed 002's lowest floor height (§III), the nearest to the gate and to track_band.
  // From x = 1.3 m (the first half of the walk is the previous test's): 3.7 s to P_entry.
  sources::HuboIngressConfig c = straight_to_the_doorway(0.15);
  c.start_x = 1.3;
  const WalkFigures f =
      walk(c, [](double) { return Eigen::Vector2d(0.5, 0.0); }, 3.7, 2.0);
  expect_targets(f);
}

TEST(GroundTrackerWalk, ATurningWalkWithinTheTargets) {
  // From (0, 0.3) heading 20° left, turning right at 0.2 rad/s for 1.75 s (to heading 0) then
  // straight along y ≈ 0.45, between the default obstacles, to x ≈ 3 before the vehicle's side;
  // the turn adds yaw to the sway.
  sources::HuboIngressConfig c;
  c.start_y = 0.3;
  c.start_yaw = 20 * kDeg;
  const WalkFigures f = walk(
      c, [](double t) { return Eigen::Vector2d(0.5, t < 1.75 ? -0.2 : 0.0); }, 6.0, 1.0);
  expect_targets(f);
}

}  // namespace
}  // namespace plexus::segmenters
