// vehicle_detector_bench.cpp — seed 002's per-frame cost of the vehicle detection: both
// 320 x 240 cameras of hubo_ingress's scene from the start (and after walking 1.5 m), in the
// world frame with the ground removed (|z| <= 0.05 m), one detect_vehicle() and the split.
//
//   ninja -C build vehicle_detector_bench && build/bench/vehicle_detector_bench
#include <cmath>

#include <benchmark/benchmark.h>

#include "../../sources/hubo_ingress/hubo_ingress.hpp"
#include "vehicle_detector.hpp"

namespace plexus::segmenters {
namespace {

pcl::PointCloud<pcl::PointXYZ> scene_obstacles(double walk) {
  sources::HuboIngress scene(sources::HuboIngressConfig{});
  for (int i = 0; i < int(std::lround(walk / 0.5 * 30)); ++i) scene.advance(1.0 / 30, {0.5, 0.0});
  pcl::PointCloud<pcl::PointXYZ> out;
  for (int i = 0; i < 2; ++i) {
    sources::HuboCameraFrame f;
    scene.render(i, 1, f);
    const Eigen::Isometry3d t = scene.world_from_optical(i);
    for (const auto& p : f.cloud.points) {
      if (!std::isfinite(p.z)) continue;
      const Eigen::Vector3d q = t * Eigen::Vector3d(p.x, p.y, p.z);
      if (std::abs(q.z()) > 0.05) out.push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
    }
  }
  return out;
}

void run(benchmark::State& state, double walk) {
  const pcl::PointCloud<pcl::PointXYZ> cloud = scene_obstacles(walk);
  const VehicleDetectorOptions options;
  VehicleDetection d;
  for (auto _ : state) {
    d = detect_vehicle(cloud, options);
    const std::vector<bool> in = vehicle_mask(cloud, d.world_from_vehicle, options);
    benchmark::DoNotOptimize(in);
  }
  state.counters["points"] = double(cloud.size());
  state.counters["found"] = d.found;
  state.counters["poses"] = double(d.poses_scored);
  state.counters["samples_read"] = double(d.samples_read);
  state.counters["x"] = d.x;
  state.counters["y"] = d.y;
  state.counters["yaw_deg"] = d.yaw * 180.0 / M_PI;
}

void BM_VehicleDetectorStart(benchmark::State& state) { run(state, 0.0); }
void BM_VehicleDetectorWalked1_5m(benchmark::State& state) { run(state, 1.5); }
BENCHMARK(BM_VehicleDetectorStart)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VehicleDetectorWalked1_5m)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::segmenters

BENCHMARK_MAIN();
