// fixed_radius_robot_bench.cpp — one frame of the previous method at the Baxter pipeline's
// size: 40 000 ROI points around two arms of 50 interpolation points each.
//
//   build/bench/fixed_radius_robot_bench
#include <benchmark/benchmark.h>

#include <random>

#include "../common/test_arms.hpp"
#include "fixed_radius_robot.hpp"

namespace plexus::segmenters {
namespace {

void BM_FixedRadiusRobot(benchmark::State& state) {
  const plexus::Skeleton skeleton = straight_arms(0.3f, 1.5f, 50, 0.02f, false);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<float> distance;
  for (int i = 0; i < 40000; ++i) {
    cloud.push_back(pcl::PointXYZ(0.5f + u(rng), u(rng) * 1.5f, 1.5f + u(rng)));
    distance.push_back(0.4f + u(rng));
  }
  FixedRadiusRobot previous({0.1, 0.3, std::nullopt});
  std::vector<std::uint32_t> categories;
  for (auto _ : state) {
    previous.segment(cloud, distance, skeleton, categories);
    benchmark::DoNotOptimize(categories.data());
  }
}
BENCHMARK(BM_FixedRadiusRobot)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::segmenters

BENCHMARK_MAIN();
