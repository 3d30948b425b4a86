// Tests of the astar_grid library: path costs equal Dijkstra's and the textbook A*'s on hand-made
// and random grids, the Moving AI benchmark's published optima, and the map readers.
#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "astar_grid.hpp"
#include "grid_files.hpp"
#include "plexus/ros_map.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "reference_planners.hpp"

namespace plexus::planners {
namespace {

namespace fs = std::filesystem;

// A grid from rows of '.' (free) and '#' (blocked), row 0 being y = 0.
TraversalGrid grid_of(const std::vector<std::string>& rows) {
  TraversalGrid g;
  g.height = static_cast<int>(rows.size());
  g.width = static_cast<int>(rows[0].size());
  for (const auto& r : rows)
    for (char c : r) g.cost.push_back(c == '#' ? TraversalGrid::kBlocked : std::uint8_t{0});
  return g;
}

// The cost of a cell path, recomputed move by move.
double cost_of(const TraversalGrid& g, const std::vector<GridCell>& cells) {
  double c = 0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const bool diag = cells[i].x != cells[i - 1].x && cells[i].y != cells[i - 1].y;
    c += (diag ? std::sqrt(2.0) : 1.0) *
         cost_factor(g.cost_weight, g.cost[cells[i].y * g.width + cells[i].x]);
  }
  return c;
}

using plexus::testing::error_of;

TEST(AStarGrid, GoesAroundAWallThroughItsGap) {
  const TraversalGrid g = grid_of({".....",
                                   "####.",
                                   ".....",});
  AStarGrid planner;
  const PlanResult r = planner.plan(g, {0, 0}, {0, 2});
  ASSERT_EQ(r.status, PlanStatus::found) << r.message;
  // Along y = 0 to (4, 0), up through the gap to (4, 2), back to (0, 2): no diagonal, since
  // each would cut a corner of the wall.
  EXPECT_NEAR(r.cost, 4 + 2 + 4, 1e-12);
  EXPECT_NEAR(r.cost, dijkstra(g, {0, 0}, {0, 2}), 1e-12);
  EXPECT_TRUE(path_passable(g, r.cells));
  EXPECT_EQ(r.cells.front(), (GridCell{0, 0}));
  EXPECT_EQ(r.cells.back(), (GridCell{0, 2}));
}

TEST(AStarGrid, RefusesToCutCorners) {
  // The only diagonal between (0,0) and (1,1) passes two blocked corners: no path.
  const TraversalGrid g = grid_of({".#",
                                   "#."});
  AStarGrid planner;
  const PlanResult r = planner.plan(g, {0, 0}, {1, 1});
  EXPECT_EQ(r.status, PlanStatus::no_path);
  EXPECT_NE(r.message.find("no path from (0, 0) to (1, 1)"), std::string::npos) << r.message;
  EXPECT_EQ(dijkstra(g, {0, 0}, {1, 1}), -1.0);
  // One blocked corner is enough to refuse the diagonal: 2 straight moves instead of √2.
  const TraversalGrid one = grid_of({"..",
                                     "#."});
  const PlanResult r1 = planner.plan(one, {0, 0}, {1, 1});
  ASSERT_EQ(r1.status, PlanStatus::found);
  EXPECT_DOUBLE_EQ(r1.cost, 2.0);
  EXPECT_EQ(r1.cells.size(), 3u);
}

TEST(AStarGrid, StartEqualsGoalIsAPathOfOneCell) {
  const TraversalGrid g = grid_of({"...", "...", "..."});
  AStarGrid planner;
  const PlanResult r = planner.plan(g, {1, 1}, {1, 1});
  ASSERT_EQ(r.status, PlanStatus::found);
  EXPECT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_EQ(r.length, 0.0);
}

TEST(AStarGrid, EndsOutsideOrInObstaclesAreResultsWithAReason) {
  const TraversalGrid g = grid_of({"..#", "...", "..."});
  AStarGrid planner;
  EXPECT_EQ(planner.plan(g, {-1, 0}, {1, 1}).status, PlanStatus::start_outside);
  EXPECT_EQ(planner.plan(g, {0, 0}, {3, 1}).status, PlanStatus::goal_outside);
  EXPECT_EQ(planner.plan(g, {2, 0}, {1, 1}).status, PlanStatus::start_blocked);
  const PlanResult r = planner.plan(g, {0, 0}, {2, 0});
  EXPECT_EQ(r.status, PlanStatus::goal_blocked);
  EXPECT_EQ(r.message, "goal (2, 0) is in an obstacle of the 3 x 3 grid");
  EXPECT_STREQ(to_string(PlanStatus::goal_blocked), "goal_blocked");
}

TEST(AStarGrid, CostsLengthenMovesAndPathsAvoidExpensiveCells) {
  // A costly band in the middle row: with weight 0 the path crosses it, with a high weight it
  // goes around through the free column x = 4.
  TraversalGrid g = grid_of({".....", ".....", "....."});
  for (int x = 0; x < 4; ++x) g.cost[1 * 5 + x] = 252;
  AStarGrid planner;
  g.cost_weight = 0.0;
  EXPECT_DOUBLE_EQ(planner.plan(g, {0, 0}, {0, 2}).cost, 2.0);
  g.cost_weight = 10.0;
  const PlanResult r = planner.plan(g, {0, 0}, {0, 2});
  EXPECT_NEAR(r.cost, dijkstra(g, {0, 0}, {0, 2}), 1e-12);
  for (const GridCell& c : r.cells) EXPECT_TRUE(c.y != 1 || c.x == 4) << c.x;
  EXPECT_NEAR(r.cost, 4 + 2 * std::sqrt(2.0) + 2, 1e-12);  // the cheapest way around
  EXPECT_NEAR(r.cost, cost_of(g, r.cells), 1e-12);
}

TEST(AStarGrid, EqualsDijkstraAndTheTextbookAStarOnRandomGrids) {
  AStarGrid planner;  // one planner across sizes: buffers and generations reused
  int found = 0, none = 0;
  for (int seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    TraversalGrid g;
    g.width = 5 + static_cast<int>(rng() % 40);
    g.height = 5 + static_cast<int>(rng() % 40);
    const double density = 0.1 + 0.35 * (rng() % 100) / 100.0;
    const double weights[] = {0.0, 1.0, 3.5};
    g.cost_weight = weights[seed % 3];
    for (int i = 0; i < g.width * g.height; ++i) {
      const bool blocked = (rng() % 1000) < density * 1000;
      g.cost.push_back(blocked ? TraversalGrid::kBlocked
                               : static_cast<std::uint8_t>(seed % 2 ? rng() % 253 : 0));
    }
    for (int q = 0; q < 5; ++q) {
      const GridCell s{static_cast<int>(rng() % g.width), static_cast<int>(rng() % g.height)};
      const GridCell t{static_cast<int>(rng() % g.width), static_cast<int>(rng() % g.height)};
      const PlanResult r = planner.plan(g, s, t);
      const double d = dijkstra(g, s, t);
      const double a = textbook_astar(g, s, t);
      if (d < 0) {
        EXPECT_NE(r.status, PlanStatus::found) << "seed " << seed;
        EXPECT_EQ(a, -1.0);
        ++none;
        continue;
      }
      ++found;
      ASSERT_EQ(r.status, PlanStatus::found) << "seed " << seed << ": " << r.message;
      EXPECT_NEAR(r.cost, d, 1e-9 * (1 + d)) << "seed " << seed;
      EXPECT_NEAR(a, d, 1e-9 * (1 + d)) << "seed " << seed;
      EXPECT_NEAR(cost_of(g, r.cells), r.cost, 1e-9 * (1 + d));
      EXPECT_TRUE(path_passable(g, r.cells));
      EXPECT_EQ(r.cells.front(), s);
      EXPECT_EQ(r.cells.back(), t);
    }
  }
  EXPECT_GT(found, 500);
  EXPECT_GT(none, 50);
}

// The cost of a lattice state path, recomputed move by move; false when a step is no legal
// lattice move.
bool lattice_cost_of(const TraversalGrid& g, const std::vector<LatticeState>& states,
                     const LatticeParams& p, double& cost) {
  const int H = p.headings;
  cost = 0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    const LatticeState a = states[i - 1], b = states[i];
    if (a.x == b.x && a.y == b.y) {
      const int d = ((b.heading - a.heading) % H + H) % H;
      if (d != 1 && d != H - 1) return false;
      cost += p.turn_cost * (8 / H);
      continue;
    }
    if (a.heading != b.heading) return false;
    const double angle = a.heading * 2 * M_PI / H;
    if (b.x - a.x != std::lround(std::cos(angle)) || b.y - a.y != std::lround(std::sin(angle)))
      return false;
    if (!path_passable(g, {{a.x, a.y}, {b.x, b.y}})) return false;
    cost += (a.x != b.x && a.y != b.y ? std::sqrt(2.0) : 1.0) *
            cost_factor(g.cost_weight, g.cost[b.y * g.width + b.x]);
  }
  return true;
}

TEST(AStarGridLattice, TurnsInPlaceThenWalksStraight) {
  const TraversalGrid g = grid_of({".....",
                                   ".....",
                                   "....."});
  LatticeParams p;
  p.turn_cost = 2.0;
  AStarGrid planner(MotionModel::heading_lattice, p);
  // Facing +x at (0, 0), the goal (0, 2) is straight up: two turns of 45°, then 2 cells.
  const PlanResult r = planner.plan(g, {0, 0}, {0, 2}, 0.0);
  ASSERT_EQ(r.status, PlanStatus::found) << r.message;
  EXPECT_NEAR(r.cost, 2 * 2.0 + 2, 1e-12);
  EXPECT_EQ(r.turns, 2);
  EXPECT_NEAR(r.length, 2.0, 1e-12);
  ASSERT_EQ(r.states.size(), 5u);
  EXPECT_EQ(r.states[2], (LatticeState{0, 0, 2}));
  EXPECT_EQ(r.states.back(), (LatticeState{0, 2, 2}));
  EXPECT_EQ(r.cells.size(), 3u);
  // Facing +y already: no turn.
  EXPECT_NEAR(planner.plan(g, {0, 0}, {0, 2}, M_PI / 2).cost, 2.0, 1e-12);
  // The goal heading matched: facing -x at the end costs two more turns.
  p.goal_heading = GoalHeading::match;
  AStarGrid match(MotionModel::heading_lattice, p);
  const PlanResult m = match.plan(g, {0, 0}, {0, 2}, M_PI / 2, M_PI);
  ASSERT_EQ(m.status, PlanStatus::found);
  EXPECT_NEAR(m.cost, 2.0 + 2 * 2.0, 1e-12);
  EXPECT_EQ(m.states.back().heading, 4);
  // A tolerance of 90° accepts heading +y itself.
  p.heading_tolerance = M_PI / 2;
  EXPECT_NEAR(AStarGrid(MotionModel::heading_lattice, p).plan(g, {0, 0}, {0, 2}, M_PI / 2, M_PI)
                  .cost, 2.0, 1e-12);
  EXPECT_THROW(AStarGrid(MotionModel::heading_lattice, {5, 1.0, GoalHeading::free, 0.0}), Error);
}

TEST(AStarGridLattice, RefusesToCutCornersAndPrefersFewTurns) {
  const TraversalGrid one = grid_of({"..",
                                     "#."});
  AStarGrid planner(MotionModel::heading_lattice, {8, 1.0, GoalHeading::free, 0.0});
  const PlanResult r = planner.plan(one, {0, 0}, {1, 1}, M_PI / 4);
  ASSERT_EQ(r.status, PlanStatus::found);
  // Facing the diagonal but (0, 1) blocked: turn to +x (1), 1 cell, turn twice to +y, 1 cell.
  EXPECT_NEAR(r.cost, 1.0 + 1.0 + 2.0 + 1.0, 1e-12);
  // An L with a long leg: a staircase of diagonals would turn at every step; the lattice path
  // turns once (45° · 2 at the corner) when turns are dear.
  const TraversalGrid open = grid_of(std::vector<std::string>(12, std::string(12, '.')));
  AStarGrid dear(MotionModel::heading_lattice, {8, 10.0, GoalHeading::free, 0.0});
  const PlanResult l = dear.plan(open, {0, 0}, {9, 4}, 0.0);
  ASSERT_EQ(l.status, PlanStatus::found);
  EXPECT_EQ(l.turns, 1);
  EXPECT_EQ(straight_segments(l.cells).size(), 2u);
}

TEST(AStarGridLattice, EqualsDijkstraOverTheStateGraphOnRandomGrids) {
  int found = 0, none = 0;
  for (int seed = 0; seed < 150; ++seed) {
    std::mt19937 rng(1000 + seed);
    TraversalGrid g;
    g.width = 4 + static_cast<int>(rng() % 24);
    g.height = 4 + static_cast<int>(rng() % 24);
    const double density = 0.05 + 0.35 * (rng() % 100) / 100.0;
    const double weights[] = {0.0, 1.0, 3.5};
    g.cost_weight = weights[seed % 3];
    for (int i = 0; i < g.width * g.height; ++i) {
      const bool blocked = (rng() % 1000) < density * 1000;
      g.cost.push_back(blocked ? TraversalGrid::kBlocked
                               : static_cast<std::uint8_t>(seed % 2 ? rng() % 253 : 0));
    }
    LatticeParams p;
    p.headings = seed % 5 == 4 ? 4 : 8;
    const double turn_costs[] = {0.0, 0.4, 1.0, 6.0};
    p.turn_cost = turn_costs[seed % 4];
    p.goal_heading = seed % 3 == 0 ? GoalHeading::free : GoalHeading::match;
    p.heading_tolerance = seed % 6 == 2 ? 0.8 : 0.0;
    AStarGrid planner(MotionModel::heading_lattice, p);
    for (int q = 0; q < 4; ++q) {
      const GridCell s{static_cast<int>(rng() % g.width), static_cast<int>(rng() % g.height)};
      const GridCell t{static_cast<int>(rng() % g.width), static_cast<int>(rng() % g.height)};
      const double sy = (rng() % 720) * M_PI / 360 - M_PI, gy = (rng() % 720) * M_PI / 360;
      const PlanResult r = planner.plan(g, s, t, sy, gy);
      const double d = lattice_dijkstra(g, s, t, sy, gy, p);
      if (d < 0) {
        EXPECT_NE(r.status, PlanStatus::found) << "seed " << seed;
        ++none;
        continue;
      }
      ++found;
      ASSERT_EQ(r.status, PlanStatus::found) << "seed " << seed << ": " << r.message;
      EXPECT_NEAR(r.cost, d, 1e-9 * (1 + d)) << "seed " << seed << " q " << q;
      double c = 0;
      EXPECT_TRUE(lattice_cost_of(g, r.states, p, c)) << "seed " << seed;
      EXPECT_NEAR(c, r.cost, 1e-9 * (1 + d));
      EXPECT_EQ(r.states.front().heading, heading_index(sy, p.headings));
      EXPECT_TRUE(path_passable(g, r.cells));
      EXPECT_EQ(r.cells.back(), t);
    }
  }
  EXPECT_GT(found, 300);
  EXPECT_GT(none, 30);
}

TEST(AStarGrid, StraightSegmentsAndTheirMerging) {
  const std::vector<GridCell> cells = {{0, 0}, {1, 0}, {2, 0}, {3, 1}, {4, 1}, {5, 1}, {5, 2}};
  const auto segs = straight_segments(cells);
  ASSERT_EQ(segs.size(), 4u);
  EXPECT_EQ(segs[0].first, 0u);
  EXPECT_EQ(segs[0].last, 2u);
  EXPECT_EQ(segs[1].dx, 1);
  EXPECT_EQ(segs[1].dy, 1);
  EXPECT_EQ(segs[3].first, 5u);
  EXPECT_TRUE(straight_segments({{3, 3}}).empty());
  const TraversalGrid g = grid_of(std::vector<std::string>(4, std::string(7, '.')));
  // Within 0.5 cell of the line (0, 0)-(5, 1): the first three pieces become one.
  const auto merged = merge_collinear(g, cells, segs, 0.5);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].first, 0u);
  EXPECT_EQ(merged[0].last, 5u);
  EXPECT_EQ(merged[0].dx, 0);
  EXPECT_EQ(merge_collinear(g, cells, segs, 0.1).size(), 4u);
  // Around a block: within 1.5 cells of the line (0, 1)-(4, 1), but the line crosses the block.
  const TraversalGrid around = grid_of({".....",
                                        ".##..",
                                        "....."});
  const std::vector<GridCell> detour = {{0, 1}, {1, 2}, {2, 2}, {3, 1}, {4, 1}};
  const auto pieces = straight_segments(detour);
  ASSERT_EQ(pieces.size(), 4u);
  const auto kept = merge_collinear(around, detour, pieces, 1.5);  // (0, 1)-(1, 2) stays
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].last, 1u);
  TraversalGrid cleared = around;
  cleared.cost[1 * 5 + 1] = cleared.cost[1 * 5 + 2] = 0;
  EXPECT_EQ(merge_collinear(cleared, detour, pieces, 1.5).size(), 1u);
}

TEST(AStarGrid, PathPassableSeesABlockedCellOrACutCorner) {
  TraversalGrid g = grid_of({"...", "...", "..."});
  const std::vector<GridCell> diag{{0, 0}, {1, 1}, {2, 2}};
  EXPECT_TRUE(path_passable(g, diag));
  g.cost[0 * 3 + 1] = TraversalGrid::kBlocked;  // (1, 0): a corner of the first move
  EXPECT_FALSE(path_passable(g, diag));
  EXPECT_FALSE(path_passable(g, {{0, 0}, {2, 0}}));  // not a move
}

TEST(MovingAi, EveryQueryMatchesThePublishedOptimum) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "movingai");
  AStarGrid planner;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".scen") continue;
    const std::vector<MovingAiQuery> queries = read_movingai_scen(entry.path());
    ASSERT_FALSE(queries.empty());
    const MovingAiMap map = read_movingai_map(dir / queries.front().map);
    const TraversalGrid g = map.traversal();
    // 8room_000 (512 x 512, 2140 queries) takes ~20 s in full: every 4th query there.
    const std::size_t stride = map.width * map.height > 256 * 256 ? 4 : 1;
    for (std::size_t i = 0; i < queries.size(); i += stride) {
      const MovingAiQuery& q = queries[i];
      ASSERT_EQ(q.map_width, map.width);
      ASSERT_EQ(q.map_height, map.height);
      const PlanResult r = planner.plan(g, {q.start_x, q.start_y}, {q.goal_x, q.goal_y});
      ASSERT_EQ(r.status, PlanStatus::found) << entry.path() << ":" << q.line << " " << r.message;
      EXPECT_NEAR(r.length, q.optimal, 1e-4) << entry.path() << ":" << q.line;
      EXPECT_NEAR(r.cost, r.length, 1e-9);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 130 + 930 + (2140 + 3) / 4);  // arena, Berlin_0_256, 8room_000
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

TEST(MovingAi, BadFilesAreErrorsAtTheirLine) {
  plexus::testing::ScratchDir dir;
  const std::string head = "type octile\nheight 2\nwidth 3\nmap\n";
  const MovingAiMap ok = read_movingai_map(write(dir.path(), "ok.map", head + ".@G\r\nSTW\r\n"));
  EXPECT_EQ(ok.passable, (std::vector<char>{1, 0, 1, 1, 0, 0}));
  const fs::path shortrow = write(dir.path(), "a.map", head + "...\n..\n");
  EXPECT_EQ(error_of([&] { read_movingai_map(shortrow); }),
            shortrow.string() + ":6: row of 2 cells, the width is 3");
  const fs::path terrain = write(dir.path(), "b.map", head + "...\n.x.\n");
  EXPECT_EQ(error_of([&] { read_movingai_map(terrain); }),
            terrain.string() + ":6: column 2: unknown terrain 'x'");
  const fs::path missing = write(dir.path(), "c.map", head + "...\n");
  EXPECT_NE(error_of([&] { read_movingai_map(missing); }).find(":6: missing row 1 of 2"),
            std::string::npos);
  const fs::path badtype = write(dir.path(), "d.map", "type hex\n");
  EXPECT_NE(error_of([&] { read_movingai_map(badtype); }).find(":1: expected 'type octile'"),
            std::string::npos);
  const fs::path scen = write(dir.path(), "a.scen",
                              "version 1\n0\ta.map\t3\t2\t0\t0\t2\t1\t2.41421356\n"
                              "0\ta.map\t3\t2\t0\t0\t2\n");
  EXPECT_NE(error_of([&] { read_movingai_scen(scen); }).find(scen.string() + ":3: expected"),
            std::string::npos);
  const fs::path outside = write(dir.path(), "b.scen", "version 1\n0 a.map 3 2 0 0 3 1 2\n");
  EXPECT_NE(error_of([&] { read_movingai_scen(outside); }).find(":2: start or goal outside"),
            std::string::npos);
}

TEST(RosMap, ReadsTheTurtlebotAndWillowGarageMaps) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "rosmaps");
  const OccupancyGrid t = plexus::read_ros_map(dir / "turtlebot3_world" / "map.yaml");
  EXPECT_EQ(t.width, 384);
  EXPECT_EQ(t.height, 384);
  EXPECT_DOUBLE_EQ(t.resolution, 0.05);
  EXPECT_DOUBLE_EQ(t.origin_x, -10.0);
  const OccupancyGrid w = plexus::read_ros_map(dir / "willow_full" / "map.yaml");
  EXPECT_EQ(w.width, 1165);
  EXPECT_EQ(w.height, 945);
  for (const OccupancyGrid* g : {&t, &w}) {
    std::size_t free = 0, occupied = 0, unknown = 0;
    for (auto c : g->cells) (c == 0 ? free : c == 100 ? occupied : unknown) += 1;
    EXPECT_EQ(free + occupied + unknown, g->cells.size());
    EXPECT_GT(free, 5000u);
    EXPECT_GT(occupied, 500u);
  }
}

TEST(RosMap, TrinaryThresholdsNegateAndTheImageRowOrder) {
  plexus::testing::ScratchDir dir;
  // 3 x 2 image: top row black (occupied), grey (unknown), white (free); bottom row white.
  std::string pgm = "P5\n# comment\n3 2\n255\n";
  pgm += std::string{'\0', '\x80', '\xff', '\xff', '\xff', '\xff'};
  write(dir.path(), "m.pgm", pgm);
  const std::string yaml = "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const OccupancyGrid g = plexus::read_ros_map(write(dir.path(), "m.yaml", yaml + "negate: 0\n"));
  EXPECT_EQ(g.cells, (std::vector<std::int8_t>{0, 0, 0, 100, -1, 0}));  // y = 0 is the bottom
  EXPECT_DOUBLE_EQ(g.origin_y, 2.0);
  const OccupancyGrid n = plexus::read_ros_map(write(dir.path(), "n.yaml", yaml + "negate: 1\n"));
  EXPECT_EQ(n.cells, (std::vector<std::int8_t>{100, 100, 100, 0, -1, 100}));
  const fs::path rotated = write(dir.path(), "r.yaml",
                                 "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n"
                                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of([&] { plexus::read_ros_map(rotated); }).find("r.yaml:3: a rotated map"),
            std::string::npos);
  const fs::path noimage = write(dir.path(), "x.yaml",
                                 "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of([&] { plexus::read_ros_map(noimage); }).find("x.yaml:1: image"), std::string::npos);
}

}  // namespace
}  // namespace plexus::planners
