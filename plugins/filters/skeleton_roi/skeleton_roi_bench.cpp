// skeleton_roi_bench.cpp — the grid method against the brute force of eq. 6 on a VGA-sized
// synthetic scene (300 000 points, 3 chains, 71 x_k, r_ROI = 0.4 m as in seed 001).
//
//   build/bench/skeleton_roi_bench     # the two BM_ lines, then the medians and their ratio
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scene.hpp"
#include "skeleton_roi.hpp"

namespace plexus::filters {
namespace {

constexpr float kRRoi = 0.4f;

struct Scene {
  std::vector<Eigen::Vector3f> x;
  pcl::PointCloud<pcl::PointXYZ> cloud;
};

const Scene& scene() {
  static const Scene s = [] {
    const auto skeleton = plexus::bench::bench_skeleton();
    return Scene{skeleton_points(skeleton), plexus::bench::bench_cloud(skeleton)};
  }();
  return s;
}

void BM_SkeletonRoiGrid(benchmark::State& state) {
  SkeletonRoi roi(kRRoi);
  RoiPoints out;
  for (auto _ : state) {
    roi.select(scene().cloud, scene().x, out);
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["roi_points"] = static_cast<double>(out.points.size());
  state.counters["x_k"] = static_cast<double>(scene().x.size());
  state.counters["cells"] = static_cast<double>(roi.cells());
  state.counters["candidates_per_cell"] = roi.mean_candidates();
}
BENCHMARK(BM_SkeletonRoiGrid)->Unit(benchmark::kMillisecond);

void BM_SkeletonRoiBruteForce(benchmark::State& state) {
  RoiPoints out;
  for (auto _ : state) {
    skeleton_roi_brute_force(scene().cloud, scene().x, kRRoi, out);
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["roi_points"] = static_cast<double>(out.points.size());
}
BENCHMARK(BM_SkeletonRoiBruteForce)->Unit(benchmark::kMillisecond);

template <class F>
double median_ms(int runs, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + runs / 2, ms.end());
  return ms[runs / 2];
}

void print_ratio() {
  SkeletonRoi roi(kRRoi);
  RoiPoints fast, brute;
  const double grid = median_ms(51, [&] { roi.select(scene().cloud, scene().x, fast); });
  const double reference = median_ms(11, [&] {
    skeleton_roi_brute_force(scene().cloud, scene().x, kRRoi, brute);
  });
  const bool same = fast.index_of == brute.index_of && fast.distance == brute.distance;
  std::printf("skeleton_roi, %zu points, %zu x_k, r_roi %.2f m: ROI %zu points (%.1f %%), "
              "%s as the brute force\n",
              scene().cloud.size(), scene().x.size(), kRRoi, fast.points.size(),
              100.0 * fast.points.size() / fast.finite, same ? "the same" : "NOT the same");
  std::printf("median: grid %.3f ms, brute force %.3f ms, ratio %.1fx\n", grid, reference,
              reference / grid);
}

}  // namespace
}  // namespace plexus::filters

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  plexus::filters::print_ratio();
  return 0;
}
