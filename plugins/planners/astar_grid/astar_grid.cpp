// plugins/planners/astar_grid/astar_grid.cpp — the grid A* of astar_grid.hpp and the
// conversion of an OccupancyGrid into the planner's traversal costs.
//
//   AStarGrid planner;
//   PlanResult r = planner.plan(traversal_from(grid, {}), start_cell, goal_cell);
#include "astar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plexus::planners {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

double octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  const int lo = std::min(dx, dy);
  const int hi = std::max(dx, dy);
  return (hi - lo) + kSqrt2 * lo;
}

std::string cell_text(GridCell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

}  // namespace

TraversalGrid traversal_from(const OccupancyGrid& grid, const TraversalParams& params) {
  TraversalGrid t;
  t.width = grid.width;
  t.height = grid.height;
  t.cost_weight = params.cost_weight;
  const std::size_t n = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  t.cost.resize(n);
  const std::uint8_t unknown = params.unknown_passable ? cost::kFree : TraversalGrid::kBlocked;
  if (!grid.cost.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t c = grid.cost[i];
      if (c == cost::kLethal)
        t.cost[i] = TraversalGrid::kBlocked;
      else if (c == cost::kInscribed)
        t.cost[i] = params.inscribed_passable ? std::uint8_t{252} : TraversalGrid::kBlocked;
      else if (c == cost::kUnknown)
        t.cost[i] = unknown;
      else
        t.cost[i] = c;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const int occ = grid.cells[i];
      if (occ < 0)
        t.cost[i] = unknown;
      else
        t.cost[i] = occ >= params.occupied_threshold ? TraversalGrid::kBlocked : cost::kFree;
    }
  }
  return t;
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::found: return "found";
    case PlanStatus::no_path: return "no_path";
    case PlanStatus::start_outside: return "start_outside";
    case PlanStatus::goal_outside: return "goal_outside";
    case PlanStatus::start_blocked: return "start_blocked";
    case PlanStatus::goal_blocked: return "goal_blocked";
  }
  return "?";
}

void AStarGrid::prepare(std::size_t cells) {
  if (g_.size() < cells) {
    g_.resize(cells);
    parent_.resize(cells);
    seen_.assign(cells, 0);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: every stale mark must go
    std::fill(seen_.begin(), seen_.end(), 0);
    generation_ = 1;
  }
  heap_.clear();
}

PlanResult AStarGrid::plan(const TraversalGrid& grid, GridCell start, GridCell goal) {
  PlanResult r;
  const auto refuse = [&](PlanStatus s, const char* which, GridCell c, const char* why) {
    r.status = s;
    r.message = std::string(which) + " " + cell_text(c) + " " + why + " of the " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height) + " grid";
    return r;
  };
  if (!grid.contains(start.x, start.y))
    return refuse(PlanStatus::start_outside, "start", start, "is outside");
  if (!grid.contains(goal.x, goal.y))
    return refuse(PlanStatus::goal_outside, "goal", goal, "is outside");
  if (!grid.passable(start.x, start.y))
    return refuse(PlanStatus::start_blocked, "start", start, "is in an obstacle");
  if (!grid.passable(goal.x, goal.y))
    return refuse(PlanStatus::goal_blocked, "goal", goal, "is in an obstacle");

  // Step costs by cell cost: straight and diagonal, the same expressions as cost_factor.
  double straight[256];
  double diagonal[256];
  for (int c = 0; c < 256; ++c) {
    straight[c] = 1.0 * cost_factor(grid.cost_weight, static_cast<std::uint8_t>(c));
    diagonal[c] = kSqrt2 * cost_factor(grid.cost_weight, static_cast<std::uint8_t>(c));
  }

  const int w = grid.width;
  const int h = grid.height;
  prepare(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const std::uint32_t gen = generation_;
  const std::uint8_t* cost = grid.cost.data();
  const auto less = [](const Open& a, const Open& b) {  // a after b: larger f, or equal f, lower g
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  };
  const std::int32_t s = start.y * w + start.x;
  const std::int32_t t = goal.y * w + goal.x;
  g_[s] = 0.0;
  parent_[s] = -1;
  seen_[s] = gen;
  heap_.push_back({octile(goal.x - start.x, goal.y - start.y), 0.0, s});

  bool reached = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), less);
    const Open top = heap_.back();
    heap_.pop_back();
    if (top.g > g_[top.cell]) continue;  // superseded by a cheaper entry
    ++r.expansions;
    if (top.cell == t) {
      reached = true;
      break;
    }
    const int x = top.cell % w;
    const int y = top.cell / w;
    const bool left = x > 0 && cost[top.cell - 1] != TraversalGrid::kBlocked;
    const bool right = x + 1 < w && cost[top.cell + 1] != TraversalGrid::kBlocked;
    const bool down = y > 0 && cost[top.cell - w] != TraversalGrid::kBlocked;
    const bool up = y + 1 < h && cost[top.cell + w] != TraversalGrid::kBlocked;
    const auto relax = [&](std::int32_t m, int mx, int my, double step) {
      const double ng = top.g + step;
      if (seen_[m] == gen && ng >= g_[m]) return;
      seen_[m] = gen;
      g_[m] = ng;
      parent_[m] = top.cell;
      heap_.push_back({ng + octile(goal.x - mx, goal.y - my), ng, m});
      std::push_heap(heap_.begin(), heap_.end(), less);
    };
    switch (model_) {
      case MotionModel::eight_connected:
        if (left) relax(top.cell - 1, x - 1, y, straight[cost[top.cell - 1]]);
        if (right) relax(top.cell + 1, x + 1, y, straight[cost[top.cell + 1]]);
        if (down) relax(top.cell - w, x, y - 1, straight[cost[top.cell - w]]);
        if (up) relax(top.cell + w, x, y + 1, straight[cost[top.cell + w]]);
        // A diagonal needs both side cells passable (no corner cutting).
        if (left && down && cost[top.cell - w - 1] != TraversalGrid::kBlocked)
          relax(top.cell - w - 1, x - 1, y - 1, diagonal[cost[top.cell - w - 1]]);
        if (right && down && cost[top.cell - w + 1] != TraversalGrid::kBlocked)
          relax(top.cell - w + 1, x + 1, y - 1, diagonal[cost[top.cell - w + 1]]);
        if (left && up && cost[top.cell + w - 1] != TraversalGrid::kBlocked)
          relax(top.cell + w - 1, x - 1, y + 1, diagonal[cost[top.cell + w - 1]]);
        if (right && up && cost[top.cell + w + 1] != TraversalGrid::kBlocked)
          relax(top.cell + w + 1, x + 1, y + 1, diagonal[cost[top.cell + w + 1]]);
        break;
    }
  }
  if (!reached) {
    r.status = PlanStatus::no_path;
    r.message = "no path from " + cell_text(start) + " to " + cell_text(goal) + " (" +
                std::to_string(r.expansions) + " cells reachable)";
    return r;
  }
  r.status = PlanStatus::found;
  r.cost = g_[t];
  for (std::int32_t c = t; c != -1; c = parent_[c]) r.cells.push_back({c % w, c / w});
  std::reverse(r.cells.begin(), r.cells.end());
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    const bool diag = r.cells[i].x != r.cells[i - 1].x && r.cells[i].y != r.cells[i - 1].y;
    r.length += diag ? kSqrt2 : 1.0;
  }
  return r;
}

bool path_passable(const TraversalGrid& grid, const std::vector<GridCell>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const GridCell c = cells[i];
    if (!grid.passable(c.x, c.y)) return false;
    if (i == 0) continue;
    const GridCell p = cells[i - 1];
    if (std::abs(c.x - p.x) > 1 || std::abs(c.y - p.y) > 1) return false;
    if (c.x != p.x && c.y != p.y && !(grid.passable(c.x, p.y) && grid.passable(p.x, c.y)))
      return false;
  }
  return true;
}

}  // namespace plexus::planners
