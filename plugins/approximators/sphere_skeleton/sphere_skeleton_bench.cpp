// sphere_skeleton_bench.cpp — one frame of Alg. 3 + eq. 10 at the Baxter pipeline's size:
// 20 000 robot points among 40 000 ROI points, 3 chains of ~35 centres (~100 in all).
//
//   build/bench/sphere_skeleton_bench
#include <benchmark/benchmark.h>

#include <random>

#include "sphere_skeleton.hpp"

namespace plexus::approximators {
namespace {

void BM_SphereSkeleton(benchmark::State& state) {
  plexus::Skeleton skeleton;
  for (int c = 0; c < 3; ++c) {
    plexus::SkeletonChain chain;
    chain.name = c == 0 ? "left" : c == 1 ? "right" : "torso";
    const float y = 0.3f * static_cast<float>(c - 1);
    chain.joints = {{0, y, 1.5f}, {1.0f, y, 1.5f}};
    chain.link_movable = {1};
    for (int k = 0; k < 34; ++k) {
      chain.points.push_back({0.03f * static_cast<float>(k), y, 1.5f});
      chain.point_link.push_back(0);
    }
    skeleton.chains.push_back(chain);
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> categories;
  for (int i = 0; i < 40000; ++i) {
    cloud.push_back(pcl::PointXYZ(0.5f + u(rng), u(rng), 1.5f + 0.2f * u(rng)));
    categories.push_back(i % 2 == 0 ? plexus::robot_category::robot
                                    : plexus::robot_category::other);
  }
  SphereSkeleton model({0.8, 20});
  plexus::SphereModel spheres;
  for (auto _ : state) {
    model.update(cloud, categories, skeleton, spheres);
    benchmark::DoNotOptimize(spheres.chains.data());
  }
}
BENCHMARK(BM_SphereSkeleton)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::approximators

BENCHMARK_MAIN();
