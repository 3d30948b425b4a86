// astar_grid_bench.cpp — 100 random start/goal pairs (fixed seed) on a 400 x 400 costmap: the
// 20 x 20 m crop of the Willow Garage map (../shared/data/rosmaps/willow_full) with the most
// free cells, inflated 0.5 m by costmap_2d's law (254 on obstacles, 253 within the inscribed
// radius 0.2 m, 252·exp(−10·(d − 0.2)) out to 0.5 m, 0 beyond; unknown 255). Prints the median
// ms per plan of the fast A* and of the textbook A*, and their ratio; then Google Benchmark's
// per-plan loops.
//
//   build/bench/astar_grid_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "astar_grid.hpp"
#include "grid_files.hpp"
#include "plexus/ros_map.hpp"
#include "reference_planners.hpp"

namespace plexus::planners {
namespace {

constexpr int kSide = 400;
constexpr double kInscribed = 0.2;
constexpr double kInflation = 0.5;

// The costmap of a crop of `map`, cost by the exact distance between cell centres to the
// nearest occupied cell (brute force over the inflation radius).
OccupancyGrid inflated_crop(const OccupancyGrid& map, int x0, int y0) {
  OccupancyGrid g = OccupancyGrid::unknown(kSide, kSide, map.resolution,
                                           map.origin_x + x0 * map.resolution,
                                           map.origin_y + y0 * map.resolution);
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) g.cells[g.index(x, y)] = map.cells[map.index(x0 + x, y0 + y)];
  std::vector<double> d(g.cells.size(), std::numeric_limits<double>::infinity());
  const int reach = static_cast<int>(std::ceil(kInflation / g.resolution));
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) {
      if (g.cells[g.index(x, y)] < 65) continue;
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx)
          if (g.contains(x + dx, y + dy)) {
            double& v = d[g.index(x + dx, y + dy)];
            v = std::min(v, std::hypot(dx, dy) * g.resolution);
          }
    }
  }
  g.cost.resize(g.cells.size());
  for (std::size_t i = 0; i < g.cells.size(); ++i) {
    if (d[i] == 0.0)
      g.cost[i] = cost::kLethal;
    else if (g.cells[i] < 0)
      g.cost[i] = cost::kUnknown;
    else if (d[i] <= kInscribed)
      g.cost[i] = cost::kInscribed;
    else if (d[i] <= kInflation)
      g.cost[i] = static_cast<std::uint8_t>(252.0 * std::exp(-10.0 * (d[i] - kInscribed)));
    else
      g.cost[i] = cost::kFree;
  }
  return g;
}

struct Problem {
  TraversalGrid grid;
  std::vector<std::pair<GridCell, GridCell>> queries;
  bool ok = false;
};

const Problem& problem() {
  static const Problem p = [] {
    Problem p;
    const std::filesystem::path yaml =
        std::filesystem::path(PLEXUS_SHARED_DATA_DIR) / "rosmaps/willow_full/map.yaml";
    if (!std::filesystem::exists(yaml)) return p;
    const OccupancyGrid map = plexus::read_ros_map(yaml);
    int best_x = 0, best_y = 0;
    std::size_t best = 0;
    for (int y0 = 0; y0 + kSide <= map.height; y0 += 25) {
      for (int x0 = 0; x0 + kSide <= map.width; x0 += 25) {
        std::size_t free = 0;
        for (int y = y0; y < y0 + kSide; y += 4)
          for (int x = x0; x < x0 + kSide; x += 4) free += map.cells[map.index(x, y)] == 0;
        if (free > best) best = free, best_x = x0, best_y = y0;
      }
    }
    p.grid = traversal_from(inflated_crop(map, best_x, best_y), {});
    std::printf("Willow Garage crop at cells (%d, %d), 400 x 400 at %.2f m\n", best_x, best_y,
                map.resolution);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> u(0, kSide - 1);
    while (p.queries.size() < 100) {
      const GridCell a{u(rng), u(rng)}, b{u(rng), u(rng)};
      if (p.grid.passable(a.x, a.y) && p.grid.passable(b.x, b.y)) p.queries.push_back({a, b});
    }
    p.ok = true;
    return p;
  }();
  return p;
}

template <class Plan>
double median_ms(const Plan& plan) {
  std::vector<double> ms;
  for (const auto& [a, b] : problem().queries) {
    const auto t0 = std::chrono::steady_clock::now();
    plan(a, b);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

void BM_FastAStar(benchmark::State& state) {
  if (!problem().ok) return state.SkipWithError("../shared/data/rosmaps/willow_full is absent");
  AStarGrid planner;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = problem().queries[i++ % problem().queries.size()];
    benchmark::DoNotOptimize(planner.plan(problem().grid, a, b));
  }
}
BENCHMARK(BM_FastAStar)->Unit(benchmark::kMillisecond);

void BM_TextbookAStar(benchmark::State& state) {
  if (!problem().ok) return state.SkipWithError("../shared/data/rosmaps/willow_full is absent");
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = problem().queries[i++ % problem().queries.size()];
    benchmark::DoNotOptimize(textbook_astar(problem().grid, a, b));
  }
}
BENCHMARK(BM_TextbookAStar)->Unit(benchmark::kMillisecond);

void print_medians() {
  if (!problem().ok) {
    std::printf("../shared/data/rosmaps/willow_full is absent: nothing to measure\n");
    return;
  }
  AStarGrid planner;
  int found = 0, differ = 0;
  std::int64_t expansions = 0;
  for (const auto& [a, b] : problem().queries) {
    const PlanResult r = planner.plan(problem().grid, a, b);
    const double c = textbook_astar(problem().grid, a, b);
    found += r.status == PlanStatus::found;
    expansions += r.expansions;
    differ += std::abs((r.status == PlanStatus::found ? r.cost : -1.0) - c) > 1e-9 * (1 + c);
  }
  const double fast = median_ms([&](GridCell a, GridCell b) { planner.plan(problem().grid, a, b); });
  const double textbook =
      median_ms([&](GridCell a, GridCell b) { textbook_astar(problem().grid, a, b); });
  std::printf("100 queries: %d with a path, %lld expansions on average, %d costs differing from "
              "the textbook A*\n", found, static_cast<long long>(expansions / 100), differ);
  std::printf("median per plan: fast A* %.3f ms, textbook A* %.3f ms, ratio %.1f\n", fast,
              textbook, textbook / fast);
}

}  // namespace
}  // namespace plexus::planners

int main(int argc, char** argv) {
  plexus::planners::print_medians();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
