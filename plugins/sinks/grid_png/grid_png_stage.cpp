// grid_png_stage.cpp — the grid_png sink stage type (the map, the plan and the robot as a PNG
// every `every`-th frame, the trails kept across frames) and the plugin's manifest.
//
//   map_png:
//     use: grid_png
//     inputs: { grid: mapper.grid, path: planner.path, trajectory: dwa.trajectory,
//               pose: ekf.pose, truth: sim.truth, goal: goals.goal }
//     params: { path: map, every: 10, scale: 2 }
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "grid_render.hpp"
#include "plexus/frame_files.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sinks {
namespace {

void require_frame(const std::string& frame, const std::string& port,
                   const plexus::OccupancyGrid& grid) {
  if (frame != grid.frame_id)
    throw plexus::Error("grid_png: input '" + port + "' is in frame '" + frame +
                        "' but the grid is in '" + grid.frame_id + "'; they are drawn on it");
}

// A trail: a new point when the robot moved at least `spacing` from the last one.
void extend(std::vector<plexus::PlanarPose>& trail, const plexus::PlanarPose& p, double spacing) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (!trail.empty() && std::hypot(p.x - trail.back().x, p.y - trail.back().y) < spacing) return;
  trail.push_back(p);
}

class GridPng final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("grid_png", plexus::StageKind::sink)
        .doc("Draws every `every`-th frame of a navigation pipeline as a PNG of the "
             "occupancy grid, `scale` pixels per cell, world x to the right and y up: "
             "unknown cells grey, free white, occupied black; the costmap's inflation as a "
             "red tint (inscribed and lethal solid, decaying cost fading); the planned path "
             "in blue, the chosen DWA trajectory in green, the goal as a cross with its "
             "tolerance circle; the robot as an orange disc of `robot_radius` with a heading "
             "tick and its trail, the true pose as a magenta ring with its trail (both at "
             "the last pose seen); a scale bar and the frame and stamp. The trails are kept "
             "across all frames, drawn or not. Every input but the grid is optional, and "
             "each must be in the grid's frame. One file per drawn frame, "
             "<path>/frame_000000.png, ..., written under a temporary name and renamed.")
        .input<plexus::OccupancyGrid>("grid", "the map (and its costmap, when it has one)")
        .optional_input<plexus::Path>("path", "the planned path (e.g. astar_grid's)")
        .optional_input<plexus::Path>("trajectory", "the local planner's chosen trajectory")
        .optional_input<plexus::Pose>("pose", "the robot's (estimated) pose")
        .optional_input<plexus::Odometry>("truth",
                                          "the true poses (a simulation): the batch's last is "
                                          "the marker, all go to its trail")
        .optional_input<plexus::Goal>("goal", "the current goal")
        .param(ParamSpec::output_path("path", "grid")
                   .doc("folder the pictures go into, created when missing"))
        .param(ParamSpec::integer("every", 1).at_least(1).doc("draw frames 0, every, 2 every, ..."))
        .param(ParamSpec::integer("scale", 2).unit("px").range(1, 32)
                   .doc("pixels per cell side: the picture is width * scale x height * scale"))
        .param(ParamSpec::real("robot_radius", 0.25).unit("m").at_least(0)
                   .doc("the robot disc's and the truth ring's radius"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
    every_ = p.integer("every");
    options_.scale = static_cast<int>(p.integer("scale"));
    options_.robot_radius = p.real("robot_radius");
  }

  void process(plexus::StageContext& ctx) override {
    const auto grid = ctx.input<plexus::OccupancyGrid>("grid");
    const auto path = ctx.input<plexus::Path>("path");
    const auto trajectory = ctx.input<plexus::Path>("trajectory");
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto truth = ctx.input<plexus::Odometry>("truth");
    const auto goal = ctx.input<plexus::Goal>("goal");
    if (path) require_frame(path->frame_id, "path", *grid);
    if (trajectory) require_frame(trajectory->frame_id, "trajectory", *grid);
    if (pose) require_frame(pose->frame_id, "pose", *grid);
    if (goal) require_frame(goal->frame_id, "goal", *grid);
    const double spacing = 0.5 * grid->resolution;
    if (pose) {
      robot_ = plexus::planar_pose_of(pose->world_from_sensor);
      extend(robot_trail_, *robot_, spacing);
    }
    if (truth) {
      for (const plexus::OdometrySample& s : truth->samples) {
        if (!s.has_pose) continue;
        require_frame(truth->frame_id, "truth", *grid);
        truth_ = plexus::planar_pose_of(s.pose);
        extend(truth_trail_, *truth_, spacing);
      }
    }
    if (ctx.frame() % every_ != 0) return;
    plexus::sinks::GridScene scene(*grid);
    scene.path = path.get();
    scene.trajectory = trajectory.get();
    scene.goal = goal.get();
    scene.robot = robot_;
    scene.robot_trail = robot_trail_;
    scene.truth = truth_;
    scene.truth_trail = truth_trail_;
    scene.frame = ctx.frame();
    scene.stamp = ctx.tick_stamp().value_or(grid->stamp);
    plexus::sinks::write_grid_png(folder_ / plexus::frame_file_name(ctx.frame(), "png"),
                                  plexus::sinks::render_grid(scene, options_));
    ctx.results().count("pictures");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::int64_t every_ = 1;
  plexus::sinks::GridRenderOptions options_;
  std::optional<plexus::PlanarPose> robot_;  // the last pose seen
  std::optional<plexus::PlanarPose> truth_;  // the last true pose seen (batches may be empty)
  std::vector<plexus::PlanarPose> robot_trail_;
  std::vector<plexus::PlanarPose> truth_trail_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("grid_png");
  m.stage<GridPng>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
