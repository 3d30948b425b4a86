// heightmap_png_stage.cpp — the heightmap_png sink stage type (seed 002's Figs. 5 and 7 as a
// PNG every `every`-th frame) and the plugin's manifest.
//
//   pictures:
//     use: heightmap_png
//     inputs: { cloud: ground.cloud, floor: doorway.floor, impingements: doorway.impingements,
//               entry: doorway.entry, robot: ground.rectification }
//     params: { path: heightmap, every: 10, region: [-0.5, -1.5, 5.0, 1.5] }
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "heightmap_render.hpp"
#include "plexus/frame_files.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sinks {
namespace {

void require_same_frame(const std::string& frame, const std::string& port,
                        const plexus::Cloud& cloud) {
  if (frame != cloud.frame_id)
    throw plexus::Error("heightmap_png: input '" + port + "' is in frame '" + frame +
                        "' but the cloud is in '" + cloud.frame_id + "'; they are drawn on it");
}

class HeightmapPng final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const HeightmapOptions d;
    return plexus::ContractBuilder("heightmap_png", plexus::StageKind::sink)
        .doc("Draws every `every`-th frame of seed 002's doorway search and approach as a PNG "
             "(its Figs. 5 and 7): the rectified cloud's heightmap from above (the highest "
             "point per `cell`, a grey-blue scale from `z_min` to `z_max`, cells without a "
             "point white), world x to the right and y up, over `region` (or the cloud's "
             "extent); the floor rectangle outlined in blue with the doorway edge in magenta, "
             "the cloud's points on its plane inside it green, the impingements red; P_entry a "
             "teal disc with a heading arrow, the path a green line, the subgoals yellow discs, "
             "the robot an orange ring with a heading arrow. With a `grid`, a second panel "
             "beside it shows the costmap (obstacles white, inflation grey, free black) under "
             "the same overlays (Fig. 7b). A colour bar on the right. Every input but the "
             "cloud is optional and each must be in the cloud's frame. One file per drawn "
             "frame, <path>/frame_000000.png, ..., written under a temporary name and renamed.")
        .input<plexus::Cloud>("cloud", "the rectified cloud: z up, the ground at 0")
        .optional_input<plexus::approximators::FloorRectangle>(
            "floor", "the doorway stage's floor rectangle (drawn when found)")
        .optional_input<plexus::Cloud>("impingements",
                                       "points above the floor inside the rectangle (red)")
        .optional_input<plexus::Goal>("entry", "P_entry")
        .optional_input<plexus::Path>("path", "the planned path")
        .optional_input<plexus::Path>("subgoals", "the path simplified to subgoals")
        .optional_input<plexus::Pose>("robot", "the robot's pose (its position and heading)")
        .optional_input<plexus::OccupancyGrid>("grid", "the costmap: a second panel")
        .param(ParamSpec::output_path("path", "heightmap")
                   .doc("folder the pictures go into, created when missing"))
        .param(ParamSpec::integer("every", 1).at_least(1).doc("draw frames 0, every, 2 every, ..."))
        .param(ParamSpec::real("cell", d.cell).unit("m").range(0.001, 1.0)
                   .doc("heightmap cell side: seed 002's doorway search works on 2 cm cells"))
        .param(ParamSpec::numbers("region", {})
                   .doc("x_min, y_min, x_max, y_max (m) drawn; empty: the cloud's extent and "
                        "the overlays' poses, with `margin`"))
        .param(ParamSpec::real("margin", d.margin).unit("m").at_least(0)
                   .doc("around the automatic region"))
        .param(ParamSpec::integer("max_cells", d.max_cells).range(1, 10000)
                   .doc("cells on a side at most: a larger region is an error"))
        .param(ParamSpec::real("z_min", d.z_min).unit("m").doc("the colour scale's darkest"))
        .param(ParamSpec::real("z_max", d.z_max).unit("m")
                   .doc("the colour scale's lightest: a vehicle's roof at about 1.8 m saturates"))
        .param(ParamSpec::integer("scale", d.scale).unit("px").range(1, 32)
                   .doc("pixels per cell side"))
        .param(ParamSpec::real("floor_inlier_distance", d.floor_inlier_distance).unit("m")
                   .at_least(0)
                   .doc("a point this near the floor plane inside the rectangle is an inlier "
                        "(doorway's plane_distance)"))
        .param(ParamSpec::real("robot_radius", d.robot_radius).unit("m").at_least(0)
                   .doc("the robot ring's radius"))
        .param(ParamSpec::real("marker_radius", d.marker_radius).unit("m").at_least(0)
                   .doc("P_entry's and the subgoals' disc radius"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
    every_ = p.integer("every");
    options_.cell = p.real("cell");
    const auto& region = p.numbers("region");
    if (!region.empty()) {
      if (region.size() != 4 || !(region[0] < region[2]) || !(region[1] < region[3]))
        throw plexus::ParamError("region", "region must be empty or [x_min, y_min, x_max, "
                                           "y_max] with x_min < x_max and y_min < y_max");
      options_.region = std::array<double, 4>{region[0], region[1], region[2], region[3]};
    }
    options_.margin = p.real("margin");
    options_.max_cells = static_cast<int>(p.integer("max_cells"));
    options_.z_min = p.real("z_min");
    options_.z_max = p.real("z_max");
    if (!(options_.z_max > options_.z_min))
      throw plexus::ParamError("z_max", "z_max must be above z_min");
    options_.scale = static_cast<int>(p.integer("scale"));
    options_.floor_inlier_distance = p.real("floor_inlier_distance");
    options_.robot_radius = p.real("robot_radius");
    options_.marker_radius = p.real("marker_radius");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto floor = ctx.input<plexus::approximators::FloorRectangle>("floor");
    const auto impingements = ctx.input<plexus::Cloud>("impingements");
    const auto entry = ctx.input<plexus::Goal>("entry");
    const auto path = ctx.input<plexus::Path>("path");
    const auto subgoals = ctx.input<plexus::Path>("subgoals");
    const auto robot = ctx.input<plexus::Pose>("robot");
    const auto grid = ctx.input<plexus::OccupancyGrid>("grid");
    // A rectangle not found carries no frame of its own worth checking.
    if (floor && floor->found) require_same_frame(floor->frame_id, "floor", *cloud);
    if (impingements) require_same_frame(impingements->frame_id, "impingements", *cloud);
    if (entry) require_same_frame(entry->frame_id, "entry", *cloud);
    if (path) require_same_frame(path->frame_id, "path", *cloud);
    if (subgoals) require_same_frame(subgoals->frame_id, "subgoals", *cloud);
    if (robot) require_same_frame(robot->frame_id, "robot", *cloud);
    if (grid) require_same_frame(grid->frame_id, "grid", *cloud);
    if (ctx.frame() % every_ != 0) return;
    HeightmapScene scene(*cloud);
    scene.floor = floor.get();
    scene.impingements = impingements.get();
    scene.entry = entry.get();
    scene.path = path.get();
    scene.subgoals = subgoals.get();
    scene.grid = grid.get();
    if (robot) {
      plexus::require_valid(*robot, "heightmap_png: input 'robot'");
      const Eigen::Isometry3d& t = robot->world_from_sensor;
      const Eigen::Vector3d forward = t.linear().col(0);  // the body's x: its heading
      scene.robot = plexus::PlanarPose{t.translation().x(), t.translation().y(),
                                       std::atan2(forward.y(), forward.x())};
    }
    scene.frame = ctx.frame();
    scene.stamp = ctx.tick_stamp().value_or(cloud->stamp);
    const HeightmapRegion region = heightmap_region(scene, options_);
    write_heightmap_png(folder_ / plexus::frame_file_name(ctx.frame(), "png"),
                        render_heightmap(scene, region, options_));
    ctx.results().count("pictures");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::int64_t every_ = 1;
  HeightmapOptions options_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("heightmap_png");
  m.stage<HeightmapPng>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
