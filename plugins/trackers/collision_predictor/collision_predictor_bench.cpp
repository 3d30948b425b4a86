// collision_predictor_bench.cpp — one frame at the Baxter pipeline's size: 40 000 ROI points,
// 10 000 of them obstacles of the left arm, 10 000 of both arms; 2 arms of 45 movable spheres.
//
//   build/bench/collision_predictor_bench
#include <benchmark/benchmark.h>

#include <random>

#include "collision_predictor.hpp"

namespace plexus::trackers {
namespace {

void BM_CollisionPredictor(benchmark::State& state) {
  plexus::SphereModel spheres;
  for (const float y : {0.3f, -0.3f}) {
    plexus::SphereChain c;
    c.name = y > 0 ? "left" : "right";
    for (int k = 0; k < 50; ++k) {
      c.centres.push_back({0.02f * static_cast<float>(k), y, 1.5f});
      c.radii.push_back(0.05f);
      c.link.push_back(k < 5 ? 0 : 1);
      c.movable.push_back(k < 5 ? 0 : 1);
      c.support.push_back(0);
    }
    spheres.chains.push_back(c);
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> categories;
  for (int i = 0; i < 40000; ++i) {
    cloud.push_back(pcl::PointXYZ(0.5f + u(rng), u(rng), 1.5f + u(rng)));
    categories.push_back(i % 4 == 0   ? plexus::robot_category::obstacle_left
                         : i % 4 == 1 ? plexus::robot_category::obstacle_both
                                      : plexus::robot_category::robot);
  }
  CollisionPredictor predictor(CollisionParams{});
  plexus::CollisionPoints out;
  for (auto _ : state) {
    predictor.predict(cloud, categories, spheres, out);
    benchmark::DoNotOptimize(out.arms.data());
  }
}
BENCHMARK(BM_CollisionPredictor)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::trackers

BENCHMARK_MAIN();
