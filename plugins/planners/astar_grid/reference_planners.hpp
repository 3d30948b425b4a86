// plugins/planners/astar_grid/reference_planners.hpp — the references the fast A* is checked
// and timed against: a textbook A* (std::priority_queue, std::unordered_map for g, nothing
// reused) and Dijkstra, on the same moves and step costs (8 neighbours, no corner cutting).
//
//   const double c = plexus::planners::textbook_astar(grid, start, goal);  // -1 without a path
//   EXPECT_NEAR(c, plexus::planners::dijkstra(grid, start, goal), 1e-9);
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "astar_grid.hpp"

namespace plexus::planners {

// The neighbours of (x, y) a move may enter, with the move's cost.
inline std::vector<std::pair<GridCell, double>> reference_moves(const TraversalGrid& g, int x,
                                                                int y) {
  std::vector<std::pair<GridCell, double>> out;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const int nx = x + dx, ny = y + dy;
      if (!g.passable(nx, ny)) continue;
      const bool diagonal = dx != 0 && dy != 0;
      if (diagonal && !(g.passable(nx, y) && g.passable(x, ny))) continue;
      const double distance = diagonal ? 1.41421356237309504880 : 1.0;
      out.push_back({{nx, ny}, distance * cost_factor(g.cost_weight, g.cost[ny * g.width + nx])});
    }
  }
  return out;
}

// A* (h = 0: Dijkstra) from start to goal; the path's cost, or -1 when there is none or an end
// is blocked.
inline double reference_search(const TraversalGrid& g, GridCell start, GridCell goal,
                               bool heuristic) {
  if (!g.passable(start.x, start.y) || !g.passable(goal.x, goal.y)) return -1.0;
  const auto h = [&](int x, int y) {
    if (!heuristic) return 0.0;
    const double dx = std::abs(goal.x - x), dy = std::abs(goal.y - y);
    return std::max(dx, dy) - std::min(dx, dy) + 1.41421356237309504880 * std::min(dx, dy);
  };
  using Entry = std::pair<double, int>;  // f, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::unordered_map<int, double> best;
  const int s = start.y * g.width + start.x;
  const int t = goal.y * g.width + goal.x;
  best[s] = 0.0;
  open.push({h(start.x, start.y), s});
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    const int x = c % g.width, y = c / g.width;
    const double gc = best[c];
    if (f > gc + h(x, y)) continue;
    if (c == t) return gc;
    for (const auto& [n, step] : reference_moves(g, x, y)) {
      const int m = n.y * g.width + n.x;
      const double ng = gc + step;
      const auto it = best.find(m);
      if (it == best.end() || ng < it->second) {
        best[m] = ng;
        open.push({ng + h(n.x, n.y), m});
      }
    }
  }
  return -1.0;
}

inline double textbook_astar(const TraversalGrid& g, GridCell start, GridCell goal) {
  return reference_search(g, start, goal, true);
}
inline double dijkstra(const TraversalGrid& g, GridCell start, GridCell goal) {
  return reference_search(g, start, goal, false);
}

}  // namespace plexus::planners
