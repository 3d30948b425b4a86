// self_identification_bench.cpp — one frame of eqs. 9, 11, 12 at the Baxter pipeline's size:
// 40 000 ROI points in k_s = 30 superpixels, two arms of 50 interpolation points each.
//
//   build/bench/self_identification_bench
#include <benchmark/benchmark.h>

#include <random>

#include "../common/test_arms.hpp"
#include "self_identification.hpp"

namespace plexus::segmenters {
namespace {

void BM_SelfIdentification(benchmark::State& state) {
  const std::size_t points = 40000, superpixels = 30;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<float> distance;
  std::vector<std::vector<int>> clusters(superpixels);
  for (std::size_t i = 0; i < points; ++i) {
    cloud.push_back(pcl::PointXYZ(0.5f + u(rng), u(rng), 1.5f + u(rng)));
    distance.push_back(0.06f + 0.3f * (u(rng) + 0.4f));  // never robot: every test runs
    clusters[i % superpixels].push_back(static_cast<int>(i));
  }
  const plexus::Skeleton skeleton = straight_arms(0.3f, 1.5f, 50, 0.02f, false);
  SelfIdentification selfid(SelfIdentificationParams{});
  std::vector<std::uint32_t> categories;
  for (auto _ : state) {
    selfid.segment(cloud, clusters, distance, skeleton, categories);
    benchmark::DoNotOptimize(categories.data());
  }
}
BENCHMARK(BM_SelfIdentification)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::segmenters

BENCHMARK_MAIN();
