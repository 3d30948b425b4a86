// plugins/planners/astar_grid/astar_grid_stage.cpp — the stages of the astar_grid plugin: the
// planner `astar_grid` and the map sources `movingai_map`, `movingai_scen` and `ros_map`.
//
//   stages:   # the Moving AI benchmark as a pipeline (pipelines need no other stage)
//     map:     { use: movingai_map,  params: { path: arena.map } }
//     queries: { use: movingai_scen, params: { path: arena.map.scen } }
//     planner: { use: astar_grid, inputs: { grid: map.grid, goal: queries.goal,
//                                           start: queries.start } }
#include <cmath>
#include <memory>

#include "astar_grid.hpp"
#include "grid_files.hpp"
#include "plexus/ros_map.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

// The cell holding world point (wx, wy), possibly outside the grid (then the planner says so).
GridCell cell_of(const OccupancyGrid& g, double wx, double wy) {
  const auto clamp = [](double v) { return v < -1e9 ? -1e9 : (v > 1e9 ? 1e9 : v); };
  if (!std::isfinite(wx) || !std::isfinite(wy)) return {-1, -1};
  return {static_cast<int>(clamp(std::floor((wx - g.origin_x) / g.resolution))),
          static_cast<int>(clamp(std::floor((wy - g.origin_y) / g.resolution)))};
}

class AStarGridStage final : public Stage {
 public:
  static StageContract contract() {
    return ContractBuilder("astar_grid", StageKind::planner)
        .doc("A* on the grid's cells (seed 003, §4.2.3's global planner): 8-connected, no "
             "corner cutting (a diagonal move needs both side cells passable), octile "
             "heuristic; a move costs its length × (1 + cost_weight · cost / 252), cost the "
             "costmap's (0..252) of the cell entered, or 0 for a free cell of a grid without "
             "one. Plans when the goal changes, when there is no path yet, and when a new grid "
             "blocks the kept path; otherwise it emits the kept path again. A start or goal "
             "outside the grid or in an obstacle, and a goal it cannot reach, emit no path and "
             "count under status.<why>. With motion_model heading_lattice it searches (x, y, "
             "heading) instead (seed 002 §IV, Hubo's walking: straight ahead one cell or turn "
             "in place by one heading step at turn_cost per 45°), the start heading the start's "
             "yaw. `subgoals` cuts the path into straight segments: walk it as turn in place to "
             "the next subgoal's yaw when the position stays, else walk straight to it.")
        .input<OccupancyGrid>("grid", "the map; a value equal (the same pointer) to the last "
                                      "tick's is not converted again")
        .optional_input<Goal>("goal", "where to go, in the grid's frame; none (no goal chosen "
                                      "yet): no plan, nothing emitted, counted `no_goal`")
        .input<Pose>("start", "the robot: world_from_sensor's translation (x, y) and yaw, in "
                              "the grid's frame")
        .output<Path>("path",
                      "cell centres from the start's cell to the goal's, the first pose at the "
                      "start and the last at the goal; length in m; cost = the A* cost in "
                      "cells × resolution (m, weighted)")
            .has_like(property::frame, "goal")
        .output<Path>("subgoals",
                      "the start (its yaw), then each straight segment's first and last pose "
                      "with the segment's direction as yaw (a turn in place: two poses at one "
                      "place), then the goal when its yaw differs; length and cost as the path's")
            .has_like(property::frame, "goal")
        .param(ParamSpec::choice("motion_model", "eight_connected",
                                 {"eight_connected", "heading_lattice"})
                   .doc("eight_connected: a cell's 8 neighbours; heading_lattice: states (x, y, "
                        "heading), straight ahead one cell or turn in place"))
        .param(ParamSpec::integer("headings", 8)
                   .range(4, 8)
                   .doc("heading_lattice: 8 (multiples of 45°) or 4 (of 90°)"))
        .param(ParamSpec::real("turn_cost", 0.3)
                   .unit("m")
                   .range(0.0, 100.0)
                   .doc("heading_lattice: the cost of turning 45° in place, as metres walked; "
                        "0.3 since a humanoid turns 45° in about the time it walks 0.3 m"))
        .param(ParamSpec::choice("goal_heading", "free", {"free", "match"})
                   .doc("heading_lattice: any heading at the goal, or one within "
                        "goal_heading_tolerance of the goal's yaw (the nearest always counts)"))
        .param(ParamSpec::real("goal_heading_tolerance", 0.0)
                   .unit("deg")
                   .range(0.0, 180.0)
                   .doc("heading_lattice with goal_heading match: the accepted headings' "
                        "largest difference to the goal's yaw"))
        .param(ParamSpec::real("merge_tolerance", 0.0)
                   .range(0.0, 100.0)
                   .doc("subgoals: 0 keeps every change of direction; above 0, runs of segments "
                        "whose cells lie within this many cells of one straight, passable line "
                        "become that line"))
        .param(ParamSpec::real("cost_weight", 1.0)
                   .range(0.0, 1000.0)
                   .doc("how much the costmap's cost lengthens a move: 0 shortest path, 1 a "
                        "cell of cost 252 counts double"))
        .param(ParamSpec::integer("occupied_threshold", 65)
                   .unit("%")
                   .range(1, 100)
                   .doc("without a costmap, the occupancy at or above which a cell is lethal"))
        .param(ParamSpec::boolean("unknown_passable", false)
                   .doc("unknown cells (occupancy -1, cost 255) passable at cost 0"))
        .param(ParamSpec::boolean("inscribed_passable", false)
                   .doc("costmap cells of 253 (within the inscribed radius) passable at cost "
                        "252 rather than blocked"))
        .build();
  }

  void configure(const Params& p) override {
    traversal_.cost_weight = p.real("cost_weight");
    traversal_.occupied_threshold = static_cast<int>(p.integer("occupied_threshold"));
    traversal_.unknown_passable = p.boolean("unknown_passable");
    traversal_.inscribed_passable = p.boolean("inscribed_passable");
    lattice_ = p.string("motion_model") == "heading_lattice";
    const std::int64_t headings = p.integer("headings");
    if (headings != 4 && headings != 8)
      throw ParamError("headings", "a heading lattice has 4 or 8 headings, not " +
                                       std::to_string(headings));
    lattice_params_.headings = static_cast<int>(headings);
    turn_cost_m_ = p.real("turn_cost");
    lattice_params_.goal_heading =
        p.string("goal_heading") == "match" ? GoalHeading::match : GoalHeading::free;
    lattice_params_.heading_tolerance = p.real("goal_heading_tolerance") * M_PI / 180.0;
    merge_tolerance_ = p.real("merge_tolerance");
    resolution_ = 0.0;  // the next grid sets the lattice's turn cost in cells
    grid_.reset();
    planner_ = AStarGrid(lattice_ ? MotionModel::heading_lattice : MotionModel::eight_connected,
                         lattice_params_);
  }

  void process(StageContext& ctx) override {
    bool new_grid = false;
    if (auto g = ctx.input<OccupancyGrid>("grid"); g != grid_) {
      if (g->width <= 0 || g->height <= 0 || !(g->resolution > 0) ||
          g->cells.size() != static_cast<std::size_t>(g->width) * g->height ||
          (!g->cost.empty() && g->cost.size() != g->cells.size()))
        throw Error("astar_grid: the grid's cells (or cost) do not hold width x height values "
                    "at a positive resolution");
      grid_ = g;
      cells_grid_ = traversal_from(*g, traversal_);
      new_grid = true;
      if (lattice_ && g->resolution != resolution_) {  // turn_cost is in metres, the search in cells
        resolution_ = g->resolution;
        LatticeParams lp = lattice_params_;
        lp.turn_cost = turn_cost_m_ / g->resolution;
        planner_ = AStarGrid(MotionModel::heading_lattice, lp);
      }
    }
    const auto goal = ctx.input<Goal>("goal");
    if (!goal) {
      ctx.results().count("no_goal");
      return;
    }
    const auto start = ctx.input<Pose>("start");
    for (const std::string* frame : {&goal->frame_id, &start->frame_id})
      if (*frame != grid_->frame_id)
        throw Error("astar_grid: the grid is in frame '" + grid_->frame_id + "' but the " +
                    (frame == &goal->frame_id ? "goal" : "start") + " is in '" + *frame + "'");

    const bool goal_changed = !goal_ || goal->pose.x != goal_->pose.x ||
                              goal->pose.y != goal_->pose.y || goal->index != goal_->index;
    const bool blocked = path_ && new_grid && !path_passable(cells_grid_, cells_);
    if (path_ && !goal_changed && !blocked) {
      ctx.results().count("kept");
      ctx.output("path", path_);
      ctx.output("subgoals", subgoals_);
      return;
    }
    if (blocked) ctx.results().count("replans_blocked");
    goal_ = goal;

    const PlanarPose from = planar_pose_of(start->world_from_sensor);
    const PlanResult plan = planner_.plan(cells_grid_, cell_of(*grid_, from.x, from.y),
                                          cell_of(*grid_, goal->pose.x, goal->pose.y), from.yaw,
                                          goal->pose.yaw);
    ctx.results().count("plans");
    ctx.results().count(std::string("status.") + to_string(plan.status));
    ctx.results().record("expansions", static_cast<double>(plan.expansions));
    if (plan.status != PlanStatus::found) {
      path_.reset();
      subgoals_.reset();
      cells_.clear();
      ctx.results().set("last_failure", plan.message);
      return;
    }
    cells_ = plan.cells;
    auto path = std::make_shared<Path>();
    path->frame_id = grid_->frame_id;
    path->stamp = goal->stamp;
    path->poses.push_back(from);
    for (std::size_t i = 1; i + 1 < plan.cells.size(); ++i) {
      const Eigen::Vector2d c = grid_->centre(plan.cells[i].x, plan.cells[i].y);
      path->poses.push_back({c.x(), c.y(), 0.0});
    }
    path->poses.push_back(goal->pose);
    for (std::size_t i = 0; i + 1 < path->poses.size(); ++i) {
      const double dx = path->poses[i + 1].x - path->poses[i].x;
      const double dy = path->poses[i + 1].y - path->poses[i].y;
      path->length += std::hypot(dx, dy);
      if (i > 0 && (dx != 0.0 || dy != 0.0)) path->poses[i].yaw = std::atan2(dy, dx);
    }
    path->cost = plan.cost * grid_->resolution;
    ctx.results().record("length", path->length);
    ctx.results().record("cost", path->cost);
    if (lattice_) ctx.results().record("turns", plan.turns);
    path_ = path;
    subgoals_ = subgoals_of(*path, plan.cells);
    ctx.results().record("subgoals", static_cast<double>(subgoals_->poses.size()));
    ctx.output("path", path_);
    ctx.output("subgoals", subgoals_);
  }

 private:
  // The subgoals of a path whose poses are `cells`' (the first the start, the last the goal).
  std::shared_ptr<const Path> subgoals_of(const Path& path, const std::vector<GridCell>& cells) {
    auto out = std::make_shared<Path>();
    out->frame_id = path.frame_id;
    out->stamp = path.stamp;
    out->length = path.length;
    out->cost = path.cost;
    const auto add = [&](PlanarPose p) {
      if (!out->poses.empty()) {
        const PlanarPose& b = out->poses.back();
        if (b.x == p.x && b.y == p.y && std::remainder(b.yaw - p.yaw, 2 * M_PI) == 0.0) return;
      }
      out->poses.push_back(p);
    };
    add(path.poses.front());
    std::vector<StraightSegment> segments = straight_segments(cells);
    if (merge_tolerance_ > 0.0)
      segments = merge_collinear(cells_grid_, cells, segments, merge_tolerance_);
    for (const StraightSegment& s : segments) {
      const PlanarPose a = path.poses[s.first], b = path.poses[s.last];
      const double yaw = std::atan2(b.y - a.y, b.x - a.x);
      add({a.x, a.y, yaw});
      add({b.x, b.y, yaw});
    }
    add(path.poses.back());
    return out;
  }


  TraversalParams traversal_;
  std::shared_ptr<const OccupancyGrid> grid_;
  TraversalGrid cells_grid_;
  std::shared_ptr<const Goal> goal_;
  std::shared_ptr<const Path> path_;
  std::vector<GridCell> cells_;
  AStarGrid planner_;
  bool lattice_ = false;
  LatticeParams lattice_params_;
  double turn_cost_m_ = 0.3;
  double resolution_ = 0.0;
  double merge_tolerance_ = 0.0;
  std::shared_ptr<const Path> subgoals_;
};

// A map source's common part: the grid made once and sent on every tick (the same value, not a
// copy: the planner sees it is the grid it has).
class GridSource : public Stage {
 protected:
  void emit(StageContext& ctx) { ctx.output("grid", grid_); }
  std::shared_ptr<const OccupancyGrid> grid_;
};

class MovingAiMapSource final : public GridSource {
 public:
  static StageContract contract() {
    return ContractBuilder("movingai_map", StageKind::source)
        .doc("A Moving AI benchmark map (.map, Sturtevant 2012, type octile) as an "
             "OccupancyGrid: '.', 'G', 'S' free (0), '@', 'O', 'T', 'W' occupied (100); cell "
             "(x, y) is the file's column x of row y (row 0 first, so the picture is mirrored "
             "in y against a ROS map), corner at the origin. Bad rows are errors at FILE:LINE.")
        .output<OccupancyGrid>("grid", "the map, the same value on every tick").has_from_param(property::frame, "frame_id")
        .param(ParamSpec::input_path("path").doc("the .map file"))
        .param(ParamSpec::real("resolution", 1.0).unit("m").range(1e-4, 1000.0)
                   .doc("cell side"))
        .param(ParamSpec::string("frame_id", "world").doc("the grid's frame"))
        .check(check_by_throwing([](const Params& p) { read(p); }))
        .build();
  }
  static MovingAiMap read(const Params& p) {
    try {
      return read_movingai_map(p.path("path"));
    } catch (const ParamError&) {
      throw;
    } catch (const Error& e) {
      throw ParamError("path", e.what());
    }
  }
  void configure(const Params& p) override {
    OccupancyGrid g = read(p).occupancy(p.real("resolution"));
    g.frame_id = p.string("frame_id");
    grid_ = std::make_shared<const OccupancyGrid>(std::move(g));
  }
  void process(StageContext& ctx) override { emit(ctx); }
};

class MovingAiScenSource final : public Stage {
 public:
  static StageContract contract() {
    return ContractBuilder("movingai_scen", StageKind::source)
        .doc("The queries of a Moving AI scenario (.scen, version 1), one per tick: the goal "
             "and the start at their cells' centres, in the coordinates of movingai_map with "
             "the same resolution. Records each query's published optimal length (m) as "
             "`optimal`; the stream ends after the last query.")
        .output<Goal>("goal", "the query's goal (index = query number, count = queries)")
            .has_from_param(property::frame, "frame_id")
        .output<Pose>("start", "the query's start, yaw 0").has_from_param(property::frame,
                                                                         "frame_id")
        .param(ParamSpec::input_path("path").doc("the .scen file"))
        .param(ParamSpec::real("resolution", 1.0).unit("m").range(1e-4, 1000.0)
                   .doc("cell side, as the map's"))
        .param(ParamSpec::string("frame_id", "world").doc("the queries' frame"))
        .check(check_by_throwing([](const Params& p) { read(p); }))
        .build();
  }
  static std::vector<MovingAiQuery> read(const Params& p) {
    try {
      return read_movingai_scen(p.path("path"));
    } catch (const ParamError&) {
      throw;
    } catch (const Error& e) {
      throw ParamError("path", e.what());
    }
  }
  void configure(const Params& p) override {
    queries_ = read(p);
    resolution_ = p.real("resolution");
    frame_ = p.string("frame_id");
  }
  void process(StageContext& ctx) override {
    const auto i = static_cast<std::size_t>(ctx.frame());
    if (i >= queries_.size()) {
      ctx.end_of_stream();
      return;
    }
    const MovingAiQuery& q = queries_[i];
    const double stamp = static_cast<double>(i);
    ctx.set_stamp(stamp);
    Goal goal;
    goal.pose = {(q.goal_x + 0.5) * resolution_, (q.goal_y + 0.5) * resolution_, 0.0};
    goal.tolerance = 0.0;
    goal.index = static_cast<int>(i);
    goal.count = static_cast<int>(queries_.size());
    goal.frame_id = frame_;
    goal.stamp = stamp;
    Pose start;
    start.world_from_sensor = Eigen::Isometry3d::Identity();
    start.world_from_sensor.translation() =
        Eigen::Vector3d((q.start_x + 0.5) * resolution_, (q.start_y + 0.5) * resolution_, 0.0);
    start.frame_id = frame_;
    start.sensor_frame_id = "base";
    start.stamp = stamp;
    ctx.results().record("optimal", q.optimal * resolution_);
    ctx.output("goal", std::move(goal));
    ctx.output("start", std::move(start));
  }

 private:
  std::vector<MovingAiQuery> queries_;
  double resolution_ = 1.0;
  std::string frame_;
};

class RosMapSource final : public GridSource {
 public:
  static StageContract contract() {
    return ContractBuilder("ros_map", StageKind::source)
        .doc("A ROS map_server map (map.yaml + its PGM image) as an OccupancyGrid: image, "
             "resolution, origin (yaw 0 only), negate, occupied_thresh, free_thresh, mode "
             "trinary (default), scale or raw; the image's top row is the grid's last.")
        .output<OccupancyGrid>("grid", "the map, the same value on every tick").has_from_param(property::frame, "frame_id")
        .param(ParamSpec::input_path("path").doc("the map.yaml"))
        .param(ParamSpec::string("frame_id", "world").doc("the grid's frame"))
        .check(check_by_throwing([](const Params& p) { read(p); }))
        .build();
  }
  static OccupancyGrid read(const Params& p) {
    try {
      return plexus::read_ros_map(p.path("path"));
    } catch (const ParamError&) {
      throw;
    } catch (const Error& e) {
      throw ParamError("path", e.what());
    }
  }
  void configure(const Params& p) override {
    OccupancyGrid g = read(p);
    g.frame_id = p.string("frame_id");
    grid_ = std::make_shared<const OccupancyGrid>(std::move(g));
  }
  void process(StageContext& ctx) override { emit(ctx); }
};

PluginManifest manifest() {
  PluginManifest m("astar_grid");
  m.stage<AStarGridStage>();
  m.stage<MovingAiMapSource>();
  m.stage<MovingAiScenSource>();
  m.stage<RosMapSource>();
  return m;
}

}  // namespace
}  // namespace plexus::planners

PLEXUS_PLUGIN(plexus::planners::manifest)
