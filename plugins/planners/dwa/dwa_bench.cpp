// dwa_bench.cpp — one DWA command on a 400 x 400 costmap (0.05 m, 20 m x 20 m) with 20 x 20
// samples rolled out for 1.7 s: pillars and walls inflated around a straight 8 m path.
//
//   build/bench/dwa_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "dwa.hpp"
#include "dwa_scenes.hpp"

namespace plexus::planners {
namespace {

void BM_DwaCommand(benchmark::State& state) {
  OccupancyGrid g = free_grid(400, 400, 0.05, -10.0, -10.0);
  for (int i = 0; i < 12; ++i) add_disc(g, {-8.0 + 1.5 * i, 0.9 * std::sin(i)}, 0.2);
  add_box(g, {-9.0, 1.5}, {9.0, 1.6});
  add_box(g, {-9.0, -1.6}, {9.0, -1.5});
  inflate(g, 0.15, 0.55);
  std::vector<PlanarPose> path;
  for (int i = 0; i <= 160; ++i) path.push_back({-4.0 + 0.05 * i, -1.0, 0.0});
  const DwaPlanner dwa{DwaParams{}};
  const PlanarPose robot{-3.0, -1.0, 0.1};
  const DwaVelocity current{0.15, 0.05};
  for (auto _ : state) {
    DwaResult r = dwa.plan(robot, current, g, path, Eigen::Vector2d(4.0, -1.0));
    benchmark::DoNotOptimize(r.command);
  }
}
BENCHMARK(BM_DwaCommand)->Unit(benchmark::kMicrosecond)->Repetitions(9)->ReportAggregatesOnly();

}  // namespace
}  // namespace plexus::planners

BENCHMARK_MAIN();
