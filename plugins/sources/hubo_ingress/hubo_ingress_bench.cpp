// hubo_ingress_bench.cpp — one tick of the Hubo ingress scene at the seed's resolution: 1/30 s
// of walking and the ray cast of both head cameras (320 × 240 each, depth, cloud and colour).
//   build/bench/hubo_ingress_bench
#include <benchmark/benchmark.h>

#include "hubo_ingress.hpp"

namespace plexus::sources {
namespace {

void BM_HuboIngressTick(benchmark::State& state) {
  HuboIngress scene{HuboIngressConfig{}};
  HuboCameraFrame upper, lower;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    scene.advance(1.0 / 30.0, {0.3, 0.05});
    scene.render(0, frame, upper);
    scene.render(1, frame, lower);
    benchmark::DoNotOptimize(upper.color.data);
    benchmark::DoNotOptimize(lower.cloud.points.data());
    ++frame;
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_HuboIngressTick)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::sources
BENCHMARK_MAIN();
