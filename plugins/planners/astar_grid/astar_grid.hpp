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
//
// MotionModel::heading_lattice searches states (x, y, heading) instead (seed 002 §IV: Hubo walks
// straight or turns in place, never both): one cell straight ahead along the heading (the same
// step cost and no-corner-cutting rule) or a turn in place to the next heading either way at
// LatticeParams::turn_cost per 45°. See astar_grid.cpp for the heuristic and its proof.
//
//   AStarGrid lattice(MotionModel::heading_lattice, {8, 6.0, GoalHeading::match, 0.0});
//   const PlanResult r = lattice.plan(grid, start, goal, start_yaw, goal_yaw);  // r.states
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plexus/types/occupancy_grid.hpp"

namespace plexus::planners {

// Which moves a state has: the 8 neighbours of a cell, or straight ahead and turn in place on
// (x, y, heading).
enum class MotionModel { eight_connected, heading_lattice };

// Whether the lattice's goal is any heading at the goal cell or one near the goal's yaw.
enum class GoalHeading { free, match };

struct LatticeParams {
  int headings = 8;         // 8 (multiples of 45°) or 4 (multiples of 90°, axis moves only)
  double turn_cost = 6.0;   // per 45° turned in place, in cells (0.3 m at 0.05 m per cell)
  GoalHeading goal_heading = GoalHeading::free;
  double heading_tolerance = 0.0;  // rad; with match, the headings within it of the goal's yaw
                                   // count, and the nearest heading always does
};

// One lattice state: a cell and a heading index (heading k points at k · 360° / headings).
struct LatticeState {
  int x = 0;
  int y = 0;
  int heading = 0;
  bool operator==(const LatticeState& o) const {
    return x == o.x && y == o.y && heading == o.heading;
  }
};

// The heading index nearest to yaw (rad) among `headings` equally spaced ones.
int heading_index(double yaw, int headings);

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
  std::vector<GridCell> cells; // start to goal, both included (one cell when start = goal);
                               // a lattice path's cells once each (turns in place collapsed)
  std::vector<LatticeState> states;  // the lattice's states, start to goal, turns included;
                                     // empty for eight_connected
  double cost = 0.0;           // sum of the step costs (and turn costs), cell units
  double length = 0.0;         // sum of the step distances (1 or √2), cell units
  int turns = 0;               // lattice: turns in place of one heading step
  std::int64_t expansions = 0; // states taken from the open list
};

// A* with flat arrays, a binary heap with lazy deletion and generation counters: one object
// reused across plans allocates only when the grid grows.
class AStarGrid {
 public:
  // Throws plexus::Error when lattice.headings is neither 4 nor 8 or turn_cost is negative.
  explicit AStarGrid(MotionModel model = MotionModel::eight_connected, LatticeParams lattice = {});
  // start_yaw and goal_yaw (rad) matter to the heading lattice only: the start heading is the
  // one nearest start_yaw; the goal's is constrained by goal_yaw with GoalHeading::match.
  PlanResult plan(const TraversalGrid& grid, GridCell start, GridCell goal, double start_yaw = 0.0,
                  double goal_yaw = 0.0);
  MotionModel model() const { return model_; }
  const LatticeParams& lattice() const { return lattice_; }

 private:
  struct Open {
    double f;
    double g;
    std::int32_t cell;
  };
  void prepare(std::size_t states);
  void search_lattice(const TraversalGrid& grid, GridCell start, GridCell goal, double start_yaw,
                      double goal_yaw, PlanResult& r);

  MotionModel model_;
  LatticeParams lattice_;
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> seen_;  // == generation_: g_ and parent_ are this plan's
  std::vector<Open> heap_;
  std::uint32_t generation_ = 0;
};

// Whether every cell of `cells` is passable on `grid` and each step is a legal move (the
// replanning test: does the kept path still hold on a new map?).
bool path_passable(const TraversalGrid& grid, const std::vector<GridCell>& cells);

// A path's straight pieces: the cell path cut where the step direction changes (a lattice
// path's cells turn only there). Each segment runs from cells[first] to cells[last].
struct StraightSegment {
  std::size_t first = 0;
  std::size_t last = 0;
  int dx = 0;  // the step, each of -1, 0, 1
  int dy = 0;
};
std::vector<StraightSegment> straight_segments(const std::vector<GridCell>& cells);

// Merges runs of consecutive segments into one straight segment when every cell of the run lies
// within `tolerance` cells of the line from the run's first cell to its last and the cells
// under the line (sampled every 0.1 cell) are passable; the merged segments' direction is then that line's, (dx, dy) = (0, 0). Greedy from the start:
// each run reaches the farthest segment end it can.
std::vector<StraightSegment> merge_collinear(const TraversalGrid& grid,
                                             const std::vector<GridCell>& cells,
                                             const std::vector<StraightSegment>& segments,
                                             double tolerance);

// The cost multiplier of entering a cell of cost c: 1 + weight · c / 252.
inline double cost_factor(double weight, std::uint8_t c) { return 1.0 + weight * c / 252.0; }

}  // namespace plexus::planners
