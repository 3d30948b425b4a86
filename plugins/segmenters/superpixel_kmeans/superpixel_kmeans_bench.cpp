// superpixel_kmeans_bench.cpp — continuous k-means (k = 60, as pipelines/baxter.yaml has it) on
// the ROI of the skeleton_roi bench scene, the bounded loop against the textbook one, per frame
// of a moving arm.
//
//   build/bench/superpixel_kmeans_bench   # the BM_ lines, then the medians and their ratio
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scene.hpp"
#include "skeleton_roi.hpp"
#include "superpixel_kmeans.hpp"

namespace plexus::segmenters {
namespace {

// Two ROI clouds of consecutive frames: the scene, and the scene 1 cm to the right.
struct Frames {
  pcl::PointCloud<pcl::PointXYZ> roi[2];
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const auto skeleton = plexus::bench::bench_skeleton();
    const auto x = plexus::filters::skeleton_points(skeleton);
    auto cloud = plexus::bench::bench_cloud(skeleton);
    plexus::filters::SkeletonRoi roi(0.4f);
    plexus::filters::RoiPoints r;
    for (int i = 0; i < 2; ++i) {
      roi.select(cloud, x, r);
      out.roi[i] = r.points;
      for (auto& p : cloud) p.x += 0.01f;
    }
    return out;
  }();
  return f;
}

// pipelines/baxter.yaml's: k 60; 10 iterations and 1 mm, the stage's defaults.
KMeansOptions defaults() {
  KMeansOptions options;
  options.k = 60;
  return options;
}

// One steady-state frame: means inherited from the frame before.
void BM_KMeansFastFrame(benchmark::State& state) {
  ContinuousKMeans kmeans(defaults());
  std::vector<std::int32_t> of;
  KMeansOutcome outcome;
  int frame = 0;
  kmeans.run(frames().roi[0], of);
  for (auto _ : state) {
    outcome = kmeans.run(frames().roi[++frame % 2], of);
    benchmark::DoNotOptimize(of.data());
  }
  state.counters["points"] = static_cast<double>(frames().roi[0].size());
  state.counters["iterations"] = outcome.iterations;
  state.counters["rescanned"] = static_cast<double>(kmeans.rescanned());
}
BENCHMARK(BM_KMeansFastFrame)->Unit(benchmark::kMillisecond);

void BM_KMeansReferenceFrame(benchmark::State& state) {
  std::vector<Eigen::Vector3f> means;
  std::vector<std::int32_t> of;
  KMeansOutcome outcome;
  int frame = 0;
  kmeans_reference(frames().roi[0], defaults(), means, of);
  for (auto _ : state) {
    outcome = kmeans_reference(frames().roi[++frame % 2], defaults(), means, of);
    benchmark::DoNotOptimize(of.data());
  }
  state.counters["iterations"] = outcome.iterations;
}
BENCHMARK(BM_KMeansReferenceFrame)->Unit(benchmark::kMillisecond);

template <class F>
double median_ms(int runs, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f(i);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + runs / 2, ms.end());
  return ms[runs / 2];
}

void print_ratio() {
  ContinuousKMeans kmeans(defaults());
  std::vector<Eigen::Vector3f> means;
  std::vector<std::int32_t> fast_of, reference_of;
  kmeans.run(frames().roi[0], fast_of);
  kmeans_reference(frames().roi[0], defaults(), means, reference_of);
  KMeansOutcome fast_outcome, reference_outcome;
  int iterations = 0, frames_run = 0;
  const double fast = median_ms(41, [&](int i) {
    fast_outcome = kmeans.run(frames().roi[(i + 1) % 2], fast_of);
    iterations += fast_outcome.iterations;
    ++frames_run;
  });
  const double reference = median_ms(41, [&](int i) {
    reference_outcome = kmeans_reference(frames().roi[(i + 1) % 2], defaults(), means, reference_of);
  });
  std::printf("superpixel_kmeans, %zu ROI points, k %d, max_iterations %d, tolerance %.3f m: "
              "%.1f iterations per frame on average, last frame %s; %s as the reference\n",
              frames().roi[0].size(), defaults().k, defaults().max_iterations,
              defaults().tolerance, static_cast<double>(iterations) / frames_run,
              fast_outcome.converged ? "converged" : "not converged",
              fast_of == reference_of ? "the same" : "NOT the same");
  std::printf("median per frame: fast %.3f ms, reference %.3f ms, ratio %.1fx\n", fast, reference,
              reference / fast);
}

}  // namespace
}  // namespace plexus::segmenters

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  plexus::segmenters::print_ratio();
  return 0;
}
