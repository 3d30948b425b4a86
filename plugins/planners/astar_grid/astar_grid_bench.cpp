// astar_grid_bench.cpp — 100 random start/goal pairs (fixed seed) on a 400 x 400 costmap: the
// 20 x 20 m crop of the Willow Garage map (../shared/data/rosmaps/willow_full) with the most
// free cells, inflated 0.5 m by costmap_2d's law (254 on obstacles, 253 within the inscribed
// radius 0.2 m, 252·exp(−10·(d − 0.2)) out to 0.5 m, 0 beyond; unknown 255). Prints the median
// ms per plan of the fast A* and of the textbook A*, and their ratio; then the same for the
// whole map (1165 x 945, inflated the same way, 100 other random pairs from the same seed) beside
// it; then the heading lattice (8 headings, turn cost 0.3 m = 6 cells, goal heading free, the
// start yaws random from the same seed) on the crop's pairs; then Google Benchmark's per-plan
// loops (on the crop).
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

// The costmap of a w x h crop of `map` at (x0, y0), cost by the exact distance between cell
// centres to the nearest occupied cell (brute force over the inflation radius).
OccupancyGrid inflated_crop(const OccupancyGrid& map, int x0, int y0, int w, int h) {
  OccupancyGrid g = OccupancyGrid::unknown(w, h, map.resolution,
                                           map.origin_x + x0 * map.resolution,
                                           map.origin_y + y0 * map.resolution);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.cells[g.index(x, y)] = map.cells[map.index(x0 + x, y0 + y)];
  std::vector<double> d(g.cells.size(), std::numeric_limits<double>::infinity());
  const int reach = static_cast<int>(std::ceil(kInflation / g.resolution));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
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

std::filesystem::path willow_yaml() {
  return std::filesystem::path(PLEXUS_SHARED_DATA_DIR) / "rosmaps/willow_full/map.yaml";
}

// 100 random start/goal pairs, both passable, from the fixed seed 7.
void draw_queries(Problem& p) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ux(0, p.grid.width - 1), uy(0, p.grid.height - 1);
  while (p.queries.size() < 100) {
    const GridCell a{ux(rng), uy(rng)}, b{ux(rng), uy(rng)};
    if (p.grid.passable(a.x, a.y) && p.grid.passable(b.x, b.y)) p.queries.push_back({a, b});
  }
  p.ok = true;
}

const Problem& problem() {
  static const Problem p = [] {
    Problem p;
    if (!std::filesystem::exists(willow_yaml())) return p;
    const OccupancyGrid map = plexus::read_ros_map(willow_yaml());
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
    p.grid = traversal_from(inflated_crop(map, best_x, best_y, kSide, kSide), {});
    std::printf("Willow Garage crop at cells (%d, %d), 400 x 400 at %.2f m\n", best_x, best_y,
                map.resolution);
    draw_queries(p);
    return p;
  }();
  return p;
}

// The whole Willow Garage map, inflated like the crop.
const Problem& full_problem() {
  static const Problem p = [] {
    Problem p;
    if (!std::filesystem::exists(willow_yaml())) return p;
    const OccupancyGrid map = plexus::read_ros_map(willow_yaml());
    p.grid = traversal_from(inflated_crop(map, 0, 0, map.width, map.height), {});
    draw_queries(p);
    return p;
  }();
  return p;
}

template <class Plan>
double median_ms(const Problem& problem, const Plan& plan) {
  std::vector<double> ms;
  for (const auto& [a, b] : problem.queries) {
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

void BM_HeadingLattice(benchmark::State& state) {
  if (!problem().ok) return state.SkipWithError("../shared/data/rosmaps/willow_full is absent");
  AStarGrid planner(MotionModel::heading_lattice, {8, 6.0, GoalHeading::free, 0.0});
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = problem().queries[i++ % problem().queries.size()];
    benchmark::DoNotOptimize(planner.plan(problem().grid, a, b, 0.0));
  }
}
BENCHMARK(BM_HeadingLattice)->Unit(benchmark::kMillisecond);

// The figures of one problem: queries with a path, mean expansions, agreement, the medians.
void print_problem(const Problem& problem, const char* label) {
  AStarGrid planner;
  int found = 0, differ = 0;
  std::int64_t expansions = 0;
  for (const auto& [a, b] : problem.queries) {
    const PlanResult r = planner.plan(problem.grid, a, b);
    const double c = textbook_astar(problem.grid, a, b);
    found += r.status == PlanStatus::found;
    expansions += r.expansions;
    differ += std::abs((r.status == PlanStatus::found ? r.cost : -1.0) - c) > 1e-9 * (1 + c);
  }
  const double fast =
      median_ms(problem, [&](GridCell a, GridCell b) { planner.plan(problem.grid, a, b); });
  const double textbook =
      median_ms(problem, [&](GridCell a, GridCell b) { textbook_astar(problem.grid, a, b); });
  std::printf("%s100 queries: %d with a path, %lld expansions on average, %d costs differing "
              "from the textbook A*\n", label, found, static_cast<long long>(expansions / 100),
              differ);
  std::printf("%smedian per plan: fast A* %.3f ms, textbook A* %.3f ms, ratio %.1f\n", label, fast,
              textbook, textbook / fast);
}

// The heading lattice on the crop's pairs: median ms, expansions, turns, against the 8-connected.
void print_lattice(const Problem& problem) {
  AStarGrid eight;
  AStarGrid lattice(MotionModel::heading_lattice, {8, 6.0, GoalHeading::free, 0.0});
  std::mt19937 rng(7);
  std::vector<double> yaws;
  for (std::size_t i = 0; i < problem.queries.size(); ++i)
    yaws.push_back(std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
  int found = 0;
  std::int64_t expansions = 0, turns = 0, segments_eight = 0, segments_lattice = 0;
  double longer = 0.0;
  for (std::size_t i = 0; i < problem.queries.size(); ++i) {
    const auto& [a, b] = problem.queries[i];
    const PlanResult r = lattice.plan(problem.grid, a, b, yaws[i]);
    expansions += r.expansions;
    if (r.status != PlanStatus::found) continue;
    ++found;
    turns += r.turns;
    const PlanResult e = eight.plan(problem.grid, a, b);
    segments_eight += static_cast<std::int64_t>(straight_segments(e.cells).size());
    segments_lattice += static_cast<std::int64_t>(straight_segments(r.cells).size());
    longer += r.length / std::max(e.length, 1e-9);
  }
  std::size_t i = 0;
  const double ms = median_ms(problem, [&](GridCell a, GridCell b) {
    lattice.plan(problem.grid, a, b, yaws[i++ % yaws.size()]);
  });
  std::printf("heading lattice (8 headings, turn 0.3 m): %d with a path, %lld expansions on "
              "average, %.1f turns of 45 deg per path; straight segments per path %.1f "
              "(8-connected %.1f); length / 8-connected length %.3f\n", found,
              static_cast<long long>(expansions / 100), found ? double(turns) / found : 0.0,
              found ? double(segments_lattice) / found : 0.0,
              found ? double(segments_eight) / found : 0.0, found ? longer / found : 0.0);
  std::printf("median per plan: heading lattice %.3f ms\n", ms);
}

void print_medians() {
  if (!problem().ok) {
    std::printf("../shared/data/rosmaps/willow_full is absent: nothing to measure\n");
    return;
  }
  print_problem(problem(), "");
  print_lattice(problem());
  const Problem& full = full_problem();
  std::printf("Willow Garage full map, %d x %d at 0.05 m, inflated the same way\n",
              full.grid.width, full.grid.height);
  print_problem(full, "full map: ");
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
