// plugins/planners/waypoints/waypoints.cpp — the goal list of a navigation run: the current
// waypoint as a Goal, the next one once the robot is within `tolerance` of it (seed 003, §5:
// the G1 walks to a sequence of goals in the lab).
//
//   goals: { use: waypoints, inputs: { pose: ekf.pose },
//            params: { waypoints: [1.0, 0.5, 5.5, 0.5, 6.5, 4.0], tolerance: 0.3 } }
//   plan:  { use: astar_grid, inputs: { grid: map.grid, goal: goals.goal, start: ekf.pose } }
//
// `waypoints` is x0, y0, x1, y1, ... in metres (world frame), or `file` names one 'x y' per
// line. After the last is reached the
// goal stays the last one with `all_reached` set; results say when each was reached.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/text_file.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

// The list from `waypoints` (x0, y0, x1, y1, ...) or from `file` (one "x y" per line, '#'
// lines and blank lines skipped): exactly one of the two.
std::vector<plexus::PlanarPose> read_waypoints(const plexus::Params& p) {
  if (p.has("waypoints") == p.has("file"))
    throw plexus::ParamError(p.has("file") ? "file" : "waypoints",
                             "give the list either as `waypoints: [x0, y0, x1, y1, ...]` or as "
                             "`file:` (one 'x y' per line), exactly one of the two");
  std::vector<double> v;
  if (p.has("waypoints")) {
    v = p.numbers("waypoints");
    if (v.empty() || v.size() % 2 != 0)
      throw plexus::ParamError("waypoints", "must be x0, y0, x1, y1, ...: an even, non-zero "
                                            "count of numbers, not " + std::to_string(v.size()));
  } else {
    const std::string file = p.path("file").string();
    std::string text;
    try {
      text = plexus::read_input_file(p.path("file"), std::size_t{1} << 20);
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("file", e.what());
    }
    std::istringstream in(text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      std::istringstream cells(line);
      std::string first;
      if (!(cells >> first) || first[0] == '#') continue;
      double x = 0, y = 0;
      std::string rest;
      std::istringstream both(line);
      if (!(both >> x >> y) || (both >> rest) || !std::isfinite(x) || !std::isfinite(y))
        throw plexus::ParamError("file", file + ":" + std::to_string(number) +
                                             ": expected 'x y' (two finite numbers, metres), "
                                             "got '" + line + "'");
      v.push_back(x);
      v.push_back(y);
    }
    if (v.empty()) throw plexus::ParamError("file", file + " holds no waypoint");
  }
  std::vector<plexus::PlanarPose> out;
  for (std::size_t i = 0; i < v.size(); i += 2) {
    plexus::PlanarPose w;
    w.x = v[i];
    w.y = v[i + 1];
    // Headed from the previous waypoint (the first: along x).
    if (!out.empty()) w.yaw = std::atan2(w.y - out.back().y, w.x - out.back().x);
    out.push_back(w);
  }
  return out;
}

class Waypoints final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("waypoints", plexus::StageKind::planner)
        .doc("A list of waypoints as goals: the current one, and the next once the robot's "
             "position is within `tolerance` of it. After the last, the goal stays the last "
             "with all_reached set. Results: `reached` (how many), `all_reached`, and for "
             "each waypoint i the stamp it was reached at, `reached_<i>_s`.")
        .input<plexus::Pose>("pose", "the robot's pose in the world (world_from_sensor's "
                                     "translation is its position)")
        .output<plexus::Goal>("goal", "the current waypoint, its index and the list's length; "
                                      "its yaw heads from the previous waypoint")
        .param(ParamSpec::numbers("waypoints").unit("m")
                   .doc("x0, y0, x1, y1, ... in the world frame (or `file`)"))
        .param(ParamSpec::input_path("file")
                   .doc("the list as a text file, one 'x y' per line (m); '#' lines skipped"))
        .param(ParamSpec::real("tolerance", 0.3).unit("m").range(0.01, 10.0)
                   .doc("reached within this distance (the G1's radius and a step)"))
        .check(plexus::check_by_throwing(&read_waypoints))
        .build();
  }

  void configure(const plexus::Params& p) override {
    waypoints_ = read_waypoints(p);
    tolerance_ = p.real("tolerance");
  }

  void process(plexus::StageContext& ctx) override {
    const auto pose = ctx.input<plexus::Pose>("pose");
    plexus::require_valid(*pose, ctx.stage_id() + ": input 'pose'");
    const Eigen::Vector3d at = pose->world_from_sensor.translation();
    if (!done_) {
      const plexus::PlanarPose& w = waypoints_[current_];
      if (std::hypot(at.x() - w.x, at.y() - w.y) <= tolerance_) {
        ctx.results().set("reached_" + std::to_string(current_) + "_s", pose->stamp);
        ctx.results().count("reached");
        if (current_ + 1 < waypoints_.size()) {
          ++current_;
        } else {
          done_ = true;
          ctx.results().set("all_reached", 1.0);
        }
      }
    }
    plexus::Goal goal;
    goal.pose = waypoints_[current_];
    goal.tolerance = tolerance_;
    goal.index = static_cast<int>(current_);
    goal.count = static_cast<int>(waypoints_.size());
    goal.all_reached = done_;
    goal.frame_id = pose->frame_id;
    goal.stamp = pose->stamp;
    ctx.output("goal", std::move(goal));
  }

  void finish(plexus::Results& results) override {
    if (!done_) results.set("all_reached", 0.0);
  }

 private:
  std::vector<plexus::PlanarPose> waypoints_;
  double tolerance_ = 0.3;
  std::size_t current_ = 0;
  bool done_ = false;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("waypoints");
  m.stage<Waypoints>();
  return m;
}

}  // namespace
}  // namespace plexus::planners

PLEXUS_PLUGIN(plexus::planners::manifest)
