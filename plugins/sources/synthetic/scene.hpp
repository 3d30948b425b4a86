// scene.hpp — synthetic scenes and a ray caster that renders them as a noisy depth camera would.
//
// No stage code here: the `synthetic` source (synthetic_source.cpp) wraps this, and tests and
// benchmarks use it directly.
//
//   using namespace plexus::sources;
//   const Scene scene = lola_walk_scene(0.3);                 // crossing object at 0.3 m/s
//   RayCaster caster(PinholeCamera{});                        // 640×480, f = 525
//   const Eigen::Isometry3d pose = walking_camera_pose(1.75, 40.0 * M_PI / 180, 0.4 * t);
//   pcl::PointCloud<pcl::PointXYZ> cloud;
//   std::vector<std::uint32_t> labels;
//   caster.render(scene.objects_at(t), scene.floor, pose, DepthModel{}, frame, cloud, labels);
//
// The camera, its depth model and the intersections are depth_camera.hpp's (shared with
// baxter_scene). The world (seed 000, IV-A) is x forward, y left, z up.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "depth_camera.hpp"
#include "scene_objects.hpp"

namespace plexus::sources {

struct Scene {
  bool floor = true;                 // the plane z = 0 of the world
  std::vector<SceneObject> objects;  // their state at t = 0; labels 1..N

  // The objects at time t (seconds): each centre moved by velocity · t.
  std::vector<SceneObject> objects_at(double t) const;
};

// Seed 000's setting, in small: a walk over a floor with boxes, vertical cylinders and spheres
// of 0.1–0.6 m spread 1.5–6 m ahead and up to 1.6 m to either side, and one cylinder (the last
// object) crossing the path in −y at `crossing_speed` m/s, on the path (y = 0, 4.5 m ahead of
// the start) at t = kCrossingTime.
inline constexpr double kCrossingTime = 5.0;  // s
Scene lola_walk_scene(double crossing_speed);
// The floor alone: what a ground-plane remover should leave nothing of.
Scene empty_floor_scene();

// World from camera for a camera `height` m above the floor at (x, 0), looking along +x and
// pitched down by `pitch` rad (0 = horizontal, π/2 = straight down).
Eigen::Isometry3d walking_camera_pose(double height, double pitch, double x);

class RayCaster {
 public:
  explicit RayCaster(const PinholeCamera& camera);

  // Renders one frame into `cloud` (organized width × height, camera frame, NaN where no hit
  // lies within max_range) and `labels` (one per pixel: the label of the object hit, 0 for
  // the floor or nothing). Both are resized as needed; their storage is reused otherwise.
  // The result depends only on the arguments: `frame` seeds the noise together with
  // depth.seed, so frame f is the same whatever was rendered before.
  void render(const std::vector<SceneObject>& objects, bool floor,
              const Eigen::Isometry3d& world_from_camera, const DepthModel& depth,
              std::uint64_t frame, pcl::PointCloud<pcl::PointXYZ>& cloud,
              std::vector<std::uint32_t>& labels);

  const PinholeCamera& camera() const { return rays_.camera(); }

 private:
  PixelRays rays_;
  std::vector<double> depth_;  // per pixel, the nearest hit so far (scratch)
};

}  // namespace plexus::sources
