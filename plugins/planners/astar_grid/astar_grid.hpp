// plugins/planners/astar_grid/astar_grid.hpp — A* on a 2-D grid (seed 003, §4.2.3: the global
// planner on the occupancy map), with a per-cell traversal cost and no corner cutting.
//
//   plexus::planners::TraversalGrid grid = plexus::planners::traversal_from(occupancy, {});
//   plexus::planners::AStarGrid planner;                  // reuse it: buffers are kept
//   const plexus::planners::PlanResult r = planner.plan(grid, {3, 4}, {120, 80});
//   if (r.status == plexus::planners::PlanStatus::found) use(r.cells, r.cost);
//   else report(r.message);
//
// A move from cell a to a neighbour b costs distance(a, b) × (1 + cost_weight · cost(b) / 252)
// in cell units (1 straight, √2 diagonal), cost(b) in costmap_2d's 0..252; a diagonal move
// needs both cells beside it passable. The heuristic is the octile distance, which never
// exceeds the cost, so the path found is a cheapest one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plexus/types/occupancy_grid.hpp"

namespace plexus::planners {

// Which moves a cell has. Only the 8 neighbours today; a heading lattice would be another value.
enum class MotionModel { eight_connected };

// The planner's view of a map: per cell a cost 0..252, or kBlocked.
struct TraversalGrid {
  static constexpr std::uint8_t kBlocked = 255;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> cost;  // width * height, cell (x, y) at y * width + x
  double cost_weight = 1.0;        // step = distance × (1 + cost_weight · cost / 252)

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool passable(int x, int y) const {
    return contains(x, y) && cost[static_cast<std::size_t>(y) * width + x] != kBlocked;
  }
};

// How an OccupancyGrid becomes a TraversalGrid.
struct TraversalParams {
  double cost_weight = 1.0;          // ≥ 0
  int occupied_threshold = 65;       // occupancy (%) at or above which a cell is lethal
  bool unknown_passable = false;     // unknown cells (-1, or costmap 255) passable at cost 0
  bool inscribed_passable = false;   // costmap 253 passable (at cost 252) rather than blocked
};

// The grid's costmap when `cost` is not empty, else its occupancy: 254 (and 253 unless
// inscribed_passable) blocked, 255 and -1 blocked unless unknown_passable, occupancy at or
// above occupied_threshold blocked, other occupancies free (cost 0).
TraversalGrid traversal_from(const OccupancyGrid& grid, const TraversalParams& params);

enum class PlanStatus { found, no_path, start_outside, goal_outside, start_blocked, goal_blocked };
const char* to_string(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::no_path;
  std::string message;         // why, when not found
  std::vector<GridCell> cells; // start to goal, both included (one cell when start = goal)
  double cost = 0.0;           // sum of the step costs, cell units
  double length = 0.0;         // sum of the step distances (1 or √2), cell units
  std::int64_t expansions = 0; // cells taken from the open list
};

// A* with flat arrays, a binary heap with lazy deletion and generation counters: one object
// reused across plans allocates only when the grid grows.
class AStarGrid {
 public:
  explicit AStarGrid(MotionModel model = MotionModel::eight_connected) : model_(model) {}
  PlanResult plan(const TraversalGrid& grid, GridCell start, GridCell goal);

 private:
  struct Open {
    double f;
    double g;
    std::int32_t cell;
  };
  void prepare(std::size_t cells);

  MotionModel model_;
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> seen_;  // == generation_: g_ and parent_ are this plan's
  std::vector<Open> heap_;
  std::uint32_t generation_ = 0;
};

// Whether every cell of `cells` is passable on `grid` and each step is a legal move (the
// replanning test: does the kept path still hold on a new map?).
bool path_passable(const TraversalGrid& grid, const std::vector<GridCell>& cells);

// The cost multiplier of entering a cell of cost c: 1 + weight · c / 252.
inline double cost_factor(double weight, std::uint8_t c) { return 1.0 + weight * c / 252.0; }

}  // namespace plexus::planners
