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

// Dijkstra over the heading lattice's state graph (states (x, y, k), straight moves and turns as
// AStarGrid's, nothing shared with it): the cheapest cost from (start, heading_index(start_yaw))
// to the goal cell at an accepted heading, or -1.
inline double lattice_dijkstra(const TraversalGrid& g, GridCell start, GridCell goal,
                               double start_yaw, double goal_yaw, const LatticeParams& p) {
  if (!g.passable(start.x, start.y) || !g.passable(goal.x, goal.y)) return -1.0;
  const int H = p.headings;
  const double spacing = 2.0 * 3.14159265358979323846 / H;
  const auto accepted = [&](int k) {
    if (p.goal_heading == GoalHeading::free || k == heading_index(goal_yaw, H)) return true;
    return std::abs(std::remainder(k * spacing - goal_yaw, 2.0 * 3.14159265358979323846)) <=
           p.heading_tolerance + 1e-12;
  };
  using Entry = std::pair<double, long>;  // cost, state
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::unordered_map<long, double> best;
  const auto state = [&](int x, int y, int k) { return (static_cast<long>(y) * g.width + x) * H + k; };
  const long s = state(start.x, start.y, heading_index(start_yaw, H));
  best[s] = 0.0;
  open.push({0.0, s});
  while (!open.empty()) {
    const auto [c, st] = open.top();
    open.pop();
    if (c > best[st]) continue;
    const int k = static_cast<int>(st % H);
    const int x = static_cast<int>((st / H) % g.width), y = static_cast<int>((st / H) / g.width);
    if (x == goal.x && y == goal.y && accepted(k)) return c;
    const double angle = k * spacing;
    const int dx = static_cast<int>(std::lround(std::cos(angle)));
    const int dy = static_cast<int>(std::lround(std::sin(angle)));
    std::vector<std::pair<long, double>> next;
    for (const auto& [n, step] : reference_moves(g, x, y))
      if (n.x == x + dx && n.y == y + dy) next.push_back({state(n.x, n.y, k), step});
    const double turn = p.turn_cost * (8 / H);
    next.push_back({state(x, y, (k + 1) % H), turn});
    next.push_back({state(x, y, (k + H - 1) % H), turn});
    for (const auto& [m, step] : next) {
      const auto it = best.find(m);
      if (it == best.end() || c + step < it->second) {
        best[m] = c + step;
        open.push({c + step, m});
      }
    }
  }
  return -1.0;
}

}  // namespace plexus::planners
