// plugins/planners/astar_grid/astar_grid.cpp — the grid A* of astar_grid.hpp and the
// conversion of an OccupancyGrid into the planner's traversal costs.
//
//   AStarGrid planner;
//   PlanResult r = planner.plan(traversal_from(grid, {}), start_cell, goal_cell);
#include "astar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plexus/error.hpp"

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

// The 8 headings' steps, heading k at k · 45° (4 headings use the even ones).
constexpr int kStepX[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kStepY[8] = {0, 1, 1, 1, 0, -1, -1, -1};

// The direction of (dx, dy) ≠ (0, 0) in sixteenths of a turn, rounded to the odd one between
// two 45° headings: 2j exactly along heading j, 2j + 1 strictly between j and j + 1. Integers
// only, so a goal exactly along a heading is never mistaken for one beside it.
int sixteenth(int dx, int dy) {
  int base = 0;
  while (!(dx > 0 && dy >= 0)) {  // rotate by -90° until in the quadrant x > 0, y >= 0
    const int t = dx;
    dx = dy;
    dy = -t;
    base += 4;
  }
  if (dy == 0) return base;
  if (dy < dx) return base + 1;
  if (dy == dx) return base + 2;
  return base + 3;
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

int heading_index(double yaw, int headings) {
  const double step = 2.0 * M_PI / headings;
  const long k = std::lround(std::floor(yaw / step + 0.5));
  return static_cast<int>(((k % headings) + headings) % headings);
}

AStarGrid::AStarGrid(MotionModel model, LatticeParams lattice) : model_(model), lattice_(lattice) {
  if (lattice_.headings != 4 && lattice_.headings != 8)
    throw Error("astar_grid: a heading lattice has 4 or 8 headings, not " +
                std::to_string(lattice_.headings));
  if (!(lattice_.turn_cost >= 0.0) || !std::isfinite(lattice_.turn_cost))
    throw Error("astar_grid: turn_cost must be finite and >= 0");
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

void AStarGrid::prepare(std::size_t states) {
  if (g_.size() < states) {
    g_.resize(states);
    parent_.resize(states);
    seen_.assign(states, 0);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: every stale mark must go
    std::fill(seen_.begin(), seen_.end(), 0);
    generation_ = 1;
  }
  heap_.clear();
}

PlanResult AStarGrid::plan(const TraversalGrid& grid, GridCell start, GridCell goal,
                           double start_yaw, double goal_yaw) {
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

  if (model_ == MotionModel::heading_lattice) {
    search_lattice(grid, start, goal, start_yaw, goal_yaw, r);
    return r;
  }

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
      case MotionModel::heading_lattice:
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

// The heading lattice. A state s = cell · H + k. Moves: straight (the heading's step into the
// next cell, cost distance × cost_factor of that cell, a diagonal needing both side cells
// passable) and turns to k ± 1 (mod H) at T = turn_cost · 8 / H each.
//
// Heuristic h(x, y, k) = octile(goal − (x, y)) + T · ⌈m / (16 / H)⌉, m the angle between heading
// k and the direction to the goal in sixteenths of a turn (rounded up between headings, 0..8);
// at the goal cell h = 0 (free) or T × the fewest heading steps to an accepted heading (match).
//
// Admissible: take any path from (x, y, k) to the goal. (1) Its straight moves are 8-connected
// moves costing at least their length, so they cost at least the octile distance, the shortest
// 8-connected length. (2) The headings it visits form an arc of the circle containing k (each
// turn steps to a neighbouring heading), and visiting an arc of n + 1 headings takes at least n
// turns, cost ≥ n · T. Its displacement is a non-negative sum of the steps of the headings it
// moved along, so the goal direction lies in the cone of the arc: if the arc spans less than
// 180° the direction lies inside it, so the arc reaches from k at least to the first heading at
// or past the goal direction, n ≥ ⌈m / (16 / H)⌉; if it spans 180° or more, n ≥ H / 2, which is
// at least ⌈m / (16 / H)⌉ since m ≤ 8. (At the goal cell with match, reaching an accepted
// heading takes at least the fewest steps to one.) The two bounds add, as the costs do.
//
// Consistent too (a popped state is final, though the search reopens states anyway): the
// octile part drops by at most a straight move's cost and does not change on a turn; along a
// straight move towards a cell other than the goal, the angle between the heading and the goal
// direction does not decrease, so the turn part does not drop; a turn changes m by 2 sixteenths
// (one heading step: 2 of 16 for H = 8, 4 for H = 4), so the turn part drops by at most one T,
// the turn's cost; entering the goal cell the whole h is at most the move's cost (the goal was
// straight ahead, one step) before and ≥ 0 after.
void AStarGrid::search_lattice(const TraversalGrid& grid, GridCell start, GridCell goal,
                               double start_yaw, double goal_yaw, PlanResult& r) {
  const int H = lattice_.headings;
  const int stride = 8 / H;  // 45° steps per heading step
  const double turn = lattice_.turn_cost * stride;
  double straight[256];
  double diagonal[256];
  for (int c = 0; c < 256; ++c) {
    straight[c] = 1.0 * cost_factor(grid.cost_weight, static_cast<std::uint8_t>(c));
    diagonal[c] = kSqrt2 * cost_factor(grid.cost_weight, static_cast<std::uint8_t>(c));
  }
  // The goal headings accepted, and per heading the fewest heading steps to an accepted one.
  bool accepted[8];
  int steps_to_accepted[8];
  const int nearest = heading_index(goal_yaw, H);
  for (int k = 0; k < H; ++k) {
    const double a = std::remainder(k * 2.0 * M_PI / H - goal_yaw, 2.0 * M_PI);
    accepted[k] = lattice_.goal_heading == GoalHeading::free || k == nearest ||
                  std::abs(a) <= lattice_.heading_tolerance + 1e-12;
  }
  for (int k = 0; k < H; ++k) {
    steps_to_accepted[k] = H;
    for (int j = 0; j < H; ++j) {
      if (!accepted[j]) continue;
      const int d = ((j - k) % H + H) % H;
      steps_to_accepted[k] = std::min(steps_to_accepted[k], std::min(d, H - d));
    }
  }
  const int sixteenths_per_step = 16 / H;
  const auto h = [&](int x, int y, int k) {
    const int dx = goal.x - x, dy = goal.y - y;
    if (dx == 0 && dy == 0) return turn * steps_to_accepted[k];
    const int d = ((sixteenth(dx, dy) - 2 * stride * k) % 16 + 16) % 16;
    const int m = std::min(d, 16 - d);
    return octile(dx, dy) + turn * ((m + sixteenths_per_step - 1) / sixteenths_per_step);
  };

  const int w = grid.width;
  const int hh = grid.height;
  prepare(static_cast<std::size_t>(w) * static_cast<std::size_t>(hh) * H);
  const std::uint32_t gen = generation_;
  const std::uint8_t* cost = grid.cost.data();
  const auto less = [](const Open& a, const Open& b) {
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  };
  const int k0 = heading_index(start_yaw, H);
  const std::int32_t s = (start.y * w + start.x) * H + k0;
  const std::int32_t t_cell = goal.y * w + goal.x;
  g_[s] = 0.0;
  parent_[s] = -1;
  seen_[s] = gen;
  heap_.push_back({h(start.x, start.y, k0), 0.0, s});
  std::int32_t reached = -1;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), less);
    const Open top = heap_.back();
    heap_.pop_back();
    if (top.g > g_[top.cell]) continue;
    ++r.expansions;
    const std::int32_t cell = top.cell / H;
    const int k = top.cell % H;
    if (cell == t_cell && accepted[k]) {
      reached = top.cell;
      break;
    }
    const int x = cell % w;
    const int y = cell / w;
    const auto relax = [&](std::int32_t m, int mx, int my, int mk, double step) {
      const double ng = top.g + step;
      if (seen_[m] == gen && ng >= g_[m]) return;
      seen_[m] = gen;
      g_[m] = ng;
      parent_[m] = top.cell;
      heap_.push_back({ng + h(mx, my, mk), ng, m});
      std::push_heap(heap_.begin(), heap_.end(), less);
    };
    const int e = k * stride;
    const int nx = x + kStepX[e], ny = y + kStepY[e];
    if (nx >= 0 && ny >= 0 && nx < w && ny < hh) {
      const std::int32_t n = ny * w + nx;
      if (cost[n] != TraversalGrid::kBlocked) {
        if (kStepX[e] == 0 || kStepY[e] == 0)
          relax(n * H + k, nx, ny, k, straight[cost[n]]);
        else if (cost[y * w + nx] != TraversalGrid::kBlocked &&
                 cost[ny * w + x] != TraversalGrid::kBlocked)
          relax(n * H + k, nx, ny, k, diagonal[cost[n]]);
      }
    }
    const int left = (k + 1) % H, right = (k + H - 1) % H;
    relax(cell * H + left, x, y, left, turn);
    if (right != left) relax(cell * H + right, x, y, right, turn);
  }
  if (reached < 0) {
    r.status = PlanStatus::no_path;
    r.message = "no path from " + cell_text(start) + " to " + cell_text(goal) + " (" +
                std::to_string(r.expansions) + " states reachable)";
    return;
  }
  r.status = PlanStatus::found;
  r.cost = g_[reached];
  for (std::int32_t c = reached; c != -1; c = parent_[c])
    r.states.push_back({(c / H) % w, (c / H) / w, c % H});
  std::reverse(r.states.begin(), r.states.end());
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    const LatticeState& st = r.states[i];
    if (i > 0 && st.x == r.states[i - 1].x && st.y == r.states[i - 1].y) {
      ++r.turns;
      continue;
    }
    if (i > 0) {
      const bool diag = st.x != r.states[i - 1].x && st.y != r.states[i - 1].y;
      r.length += diag ? kSqrt2 : 1.0;
    }
    r.cells.push_back({st.x, st.y});
  }
}

std::vector<StraightSegment> straight_segments(const std::vector<GridCell>& cells) {
  std::vector<StraightSegment> out;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = cells[i].x - cells[i - 1].x, dy = cells[i].y - cells[i - 1].y;
    if (!out.empty() && out.back().dx == dx && out.back().dy == dy)
      out.back().last = i;
    else
      out.push_back({i - 1, i, dx, dy});
  }
  return out;
}

std::vector<StraightSegment> merge_collinear(const TraversalGrid& grid,
                                             const std::vector<GridCell>& cells,
                                             const std::vector<StraightSegment>& segments,
                                             double tolerance) {
  // Whether the run from cells[a] to cells[b] can be one straight segment.
  const auto straight = [&](std::size_t a, std::size_t b) {
    const double ax = cells[a].x, ay = cells[a].y;
    const double ux = cells[b].x - ax, uy = cells[b].y - ay;
    const double len = std::hypot(ux, uy);
    for (std::size_t i = a + 1; i < b; ++i) {
      const double off = std::abs((cells[i].x - ax) * uy - (cells[i].y - ay) * ux) / len;
      if (off > tolerance) return false;
    }
    const int samples = static_cast<int>(std::ceil(len / 0.1));
    for (int j = 0; j <= samples; ++j) {
      const double f = static_cast<double>(j) / samples;
      if (!grid.passable(static_cast<int>(std::lround(ax + f * ux)),
                         static_cast<int>(std::lround(ay + f * uy))))
        return false;
    }
    return true;
  };
  std::vector<StraightSegment> out;
  for (std::size_t i = 0; i < segments.size();) {
    std::size_t j = i;  // the farthest segment the run from segment i can reach straight
    for (std::size_t k = i + 1; k < segments.size(); ++k)
      if (straight(segments[i].first, segments[k].last)) j = k;
    if (j == i)
      out.push_back(segments[i]);
    else
      out.push_back({segments[i].first, segments[j].last, 0, 0});
    i = j + 1;
  }
  return out;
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
