// ground_tracker_bench.cpp — seed 002's per-frame cost: two 320 x 240 depth views (the Xtions
// 7.5° and 52.5° down, seed 002, II) of a floor 1.2 m below the head with a box on it, 5 mm
// depth noise, merged by merge_clouds, then one ground_tracker step (RANSAC, Kalman update,
// rectification and ground removal as the stage does them).
//
//   ninja -C build ground_tracker_bench && build/bench/ground_tracker_bench
#include <cmath>
#include <limits>
#include <random>

#include <benchmark/benchmark.h>

#include "../../filters/merge_clouds/merge_clouds.hpp"
#include "ground_tracker.hpp"
#include "plexus/camera_mount.hpp"

namespace plexus::segmenters {
namespace {

// A pixel's ray hits the floor (z = -1.2 in the head frame) or the box (0.4 m cube, 1.5 m
// ahead), else NaN; depth gets N(0, 5 mm).
plexus::Cloud view(const Eigen::Isometry3d& head_from_camera, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.005);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  plexus::Cloud c;
  c.frame_id = "camera";
  c.points.width = 320;
  c.points.height = 240;
  c.points.resize(320 * 240);
  const double f = 285.0, cx = 159.5, cy = 119.5;
  const Eigen::Vector3d o = head_from_camera.translation();
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d ray((u - cx) / f, (v - cy) / f, 1.0);
      const Eigen::Vector3d dir = head_from_camera.linear() * ray;
      double t = dir.z() < 0 ? (-1.2 - o.z()) / dir.z() : -1;
      const double tb = dir.z() < 0 ? (-0.8 - o.z()) / dir.z() : -1;  // the box's top
      const Eigen::Vector3d top = o + tb * dir;
      if (tb > 0 && std::abs(top.x() - 1.5) < 0.2 && std::abs(top.y()) < 0.2) t = tb;
      auto& p = c.points.points[v * 320 + u];
      if (t > 0 && t * ray.norm() < 6.0) {
        const double z = t + noise(rng);
        p = pcl::PointXYZ(float(z * ray.x()), float(z * ray.y()), float(z));
      } else {
        p = pcl::PointXYZ(nan, nan, nan);
      }
    }
  return c;
}

struct Seed002 {
  Eigen::Isometry3d upper = plexus::camera_mount({0, 0, 0.03}, {0, 7.5, 0});
  Eigen::Isometry3d lower = plexus::camera_mount({0, 0, -0.03}, {0, 52.5, 0});
  plexus::Cloud c0, c1;
  Seed002() {
    std::mt19937 rng(2);
    c0 = view(upper, rng);
    c1 = view(lower, rng);
  }
  plexus::filters::MergedClouds merge() const {
    return plexus::filters::merge_clouds({{&c0, upper}, {&c1, lower}}, "head");
  }
};

void BM_MergeSeed002(benchmark::State& state) {
  const Seed002 scene;
  for (auto _ : state) benchmark::DoNotOptimize(scene.merge());
  state.counters["points"] = double(scene.merge().cloud.size());
}
BENCHMARK(BM_MergeSeed002)->Unit(benchmark::kMillisecond);

void BM_GroundTrackerSeed002(benchmark::State& state) {
  const Seed002 scene;
  const plexus::Cloud merged = scene.merge().cloud;
  GroundTracker tracker;
  tracker.step(merged);
  GroundStep last;
  std::size_t obstacles = 0;
  for (auto _ : state) {
    last = tracker.step(merged);
    const Eigen::Isometry3f t = rectification(last.plane).cast<float>();
    obstacles = 0;
    for (const auto& p : merged.points) {
      const Eigen::Vector3f q = t * Eigen::Vector3f(p.x, p.y, p.z);
      if (std::abs(q.z()) > 0.05f) ++obstacles;
    }
    benchmark::DoNotOptimize(obstacles);
  }
  state.counters["height_mm"] = last.plane.height * 1000;
  state.counters["accepted"] = last.accepted;
  state.counters["obstacles"] = double(obstacles);
}
BENCHMARK(BM_GroundTrackerSeed002)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::segmenters

BENCHMARK_MAIN();
