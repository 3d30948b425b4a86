// hubo_ingress_bench.cpp — one tick of the Hubo ingress scene at the seed's resolution: 1/30 s
// of walking and the ray cast of both head cameras (320 × 240 each, depth, cloud and colour),
// by the culled, tiled render and by the straightforward render_reference (the same bytes:
// hubo_ingress_test's CulledRenderIsBitIdenticalToTheReference); their ratio is the speed-up.
//   build/bench/hubo_ingress_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include "hubo_ingress.hpp"

namespace plexus::sources {
namespace {

template <bool kReference>
void BM_HuboIngressTick(benchmark::State& state) {
  HuboIngress scene{HuboIngressConfig{}};
  HuboCameraFrame upper, lower;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    scene.advance(1.0 / 30.0, {0.3, 0.05});
    for (int index = 0; index < 2; ++index) {
      HuboCameraFrame& out = index == 0 ? upper : lower;
      if (kReference)
        scene.render_reference(index, frame, out);
      else
        scene.render(index, frame, out);
    }
    benchmark::DoNotOptimize(upper.color.data);
    benchmark::DoNotOptimize(lower.cloud.points.data());
    ++frame;
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_TEMPLATE(BM_HuboIngressTick, false)
    ->Name("BM_HuboIngressTick/culled")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_HuboIngressTick, true)
    ->Name("BM_HuboIngressTick/reference")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::sources
BENCHMARK_MAIN();
