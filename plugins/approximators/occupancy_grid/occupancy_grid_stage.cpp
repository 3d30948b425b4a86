// occupancy_grid_stage.cpp — the occupancy_grid approximator stage and the plugin's manifest.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "occupancy_mapper.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/ros_map.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::approximators {
namespace {

MapperOptions read_options(const plexus::Params& p) {
  MapperOptions o;
  o.resolution = p.real("resolution");
  o.origin_x = p.real("origin_x");
  o.origin_y = p.real("origin_y");
  o.width = static_cast<int>(p.integer("width"));
  o.height = static_cast<int>(p.integer("height"));
  const auto up = p.numbers("up");
  o.up = Eigen::Vector3d(up[0], up[1], up[2]);
  if (!(o.up.norm() > 0.0)) throw plexus::ParamError("up", "must not be the zero vector");
  o.up.normalize();
  o.floor_height = p.real("floor_height");
  o.floor_band = p.real("floor_band");
  o.max_height = p.real("max_height");
  o.max_range = p.real("max_range");
  o.l_hit = p.real("l_hit");
  o.l_miss = p.real("l_miss");
  o.l_min = p.real("l_min");
  o.l_max = p.real("l_max");
  o.occupied_probability = p.real("occupied_probability");
  o.inscribed_radius = p.real("inscribed_radius");
  o.inflation_radius = p.real("inflation_radius");
  o.cost_scaling_factor = p.real("cost_scaling_factor");
  if (!(o.max_height > o.floor_band))
    throw plexus::ParamError("max_height", "must be above floor_band (" +
                                               plexus::format_number(o.floor_band) + " m)");
  if (!(o.inflation_radius >= o.inscribed_radius))
    throw plexus::ParamError("inflation_radius", "must be at least inscribed_radius (" +
                                                     plexus::format_number(o.inscribed_radius) +
                                                     " m)");
  return o;
}

class OccupancyGridStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const MapperOptions d;
    return plexus::ContractBuilder("occupancy_grid", plexus::StageKind::approximator)
        .doc("A persistent 2-D occupancy grid from a depth camera's world-frame points and an "
             "inflated costmap of it (seed 003, §4.2.3, §5.2). Per frame the points in the "
             "height band above the floor (floor_band < h <= max_height along `up`) and on the "
             "floor (|h| <= floor_band) within max_range are binned into cells; one 2-D ray per "
             "such cell from the camera's cell marks the cells it crosses as free, the end cell "
             "as occupied (band) or free (floor); each cell changes at most once a frame, a hit "
             "first. Log-odds l_hit / l_miss, clamped to [l_min, l_max], persist across frames. "
             "The costmap is costmap_2d's inflation law: 254 on a cell with p >= "
             "occupied_probability, 253 within inscribed_radius, floor(252 exp(-k (d - "
             "inscribed_radius))) out to inflation_radius, 0 beyond, 255 for an unknown cell "
             "that no obstacle makes inscribed.")
        .input<plexus::Cloud>("cloud", "the frame's points in the world frame (to_world)")
            .needs(plexus::property::frame, plexus::kWorldFrame)
        .input<plexus::Pose>("pose", "the camera's pose in the world: the rays' origin")
        .output<plexus::OccupancyGrid>("grid", "cells -1 (never seen) or 0..100 (%), and "
                                               "`cost` the inflated costmap")
        .param(ParamSpec::real("resolution", d.resolution).unit("m").range(0.005, 10.0)
                   .doc("cell side (seed 003, §5.2: 0.05 m)"))
        .param(ParamSpec::real("origin_x", d.origin_x).unit("m")
                   .doc("the grid's corner along its first axis (world x for a z-up world)"))
        .param(ParamSpec::real("origin_y", d.origin_y).unit("m")
                   .doc("the grid's corner along its second axis (world y for a z-up world)"))
        .param(ParamSpec::integer("width", d.width).range(1, 16384).doc("cells along x"))
        .param(ParamSpec::integer("height", d.height).range(1, 16384).doc("cells along y"))
        .param(ParamSpec::numbers("up", {0.0, 0.0, 1.0}).size(3)
                   .doc("the world's up direction (against gravity); heights are along it and "
                        "the grid spans the plane perpendicular to it"))
        .param(ParamSpec::real("floor_height", d.floor_height).unit("m")
                   .doc("the floor's height along `up`"))
        .param(ParamSpec::real("floor_band", d.floor_band).unit("m").range(0.0, 1.0)
                   .doc("points within this of the floor are floor, seen free (depth noise)"))
        .param(ParamSpec::real("max_height", d.max_height).unit("m").range(0.0, 10.0)
                   .doc("points up to this above the floor are obstacles: the G1 is 1.32 m tall"))
        .param(ParamSpec::real("max_range", d.max_range).unit("m").range(0.1, 100.0)
                   .doc("points farther from the camera are left out: a D435i's depth error "
                        "grows with z²"))
        .param(ParamSpec::real("l_hit", d.l_hit).range(0.01, 10.0)
                   .doc("log-odds added by a hit (0.85: p 0.70)"))
        .param(ParamSpec::real("l_miss", d.l_miss).range(-10.0, -0.01)
                   .doc("log-odds added by a miss (-0.4: p 0.40)"))
        .param(ParamSpec::real("l_min", d.l_min).range(-20.0, -0.01)
                   .doc("lower clamp, so that a cell freed for long can become occupied again"))
        .param(ParamSpec::real("l_max", d.l_max).range(0.01, 20.0)
                   .doc("upper clamp, so that a moved obstacle clears within a few frames"))
        .param(ParamSpec::real("occupied_probability", d.occupied_probability).range(0.5, 1.0)
                   .doc("cells at or above are obstacles (lethal) in the costmap"))
        .param(ParamSpec::real("inscribed_radius", d.inscribed_radius).unit("m").range(0.0, 10.0)
                   .doc("the robot's radius: closer to an obstacle is a collision (253)"))
        .param(ParamSpec::real("inflation_radius", d.inflation_radius).unit("m").range(0.0, 10.0)
                   .doc("how far costs spread from obstacles (seed 003: 0.5 m)"))
        .param(ParamSpec::real("cost_scaling_factor", d.cost_scaling_factor).range(0.0, 100.0)
                   .doc("k of the exponential decay (costmap_2d's default 10)"))
        .param(ParamSpec::input_path("map")
                   .doc("a ROS map_server map.yaml to start from (RTAB-Map's, Nav2's map_saver's, "
                        "or an earlier run's); its resolution must be the grid's"))
        .param(ParamSpec::output_path("map_out", "map.yaml")
                   .doc("where the final grid is saved at the end, as map_server's map.yaml + "
                        "map.pgm (trinary: occupied >= occupied_probability, free <= 19 %)"))
        .check(plexus::check_by_throwing(&read_options))
        .build();
  }

  void configure(const plexus::Params& p) override {
    mapper_.emplace(read_options(p));
    if (p.has("map")) {
      try {
        mapper_->seed_from(plexus::read_ros_map(p.path("map")));
      } catch (const plexus::Error& e) {
        throw plexus::ParamError("map", e.what());
      }
    }
    map_out_ = p.path("map_out");
  }

  void finish(plexus::Results& results) override {
    if (!mapper_ || !integrated_) return;
    plexus::OccupancyGrid grid = mapper_->grid();
    plexus::write_ros_map(grid, map_out_,
                          static_cast<int>(std::lround(100 * mapper_->options().occupied_probability)));
    results.set("map", map_out_.string());
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto pose = ctx.input<plexus::Pose>("pose");
    plexus::require_frame(*cloud, plexus::kWorldFrame, ctx.stage_id());
    plexus::require_valid(*pose, ctx.stage_id() + ": input 'pose'");
    points_.clear();
    points_.reserve(cloud->points.size());
    for (const auto& p : cloud->points) points_.emplace_back(p.x, p.y, p.z);
    mapper_->integrate(points_, pose->world_from_sensor.translation());
    integrated_ = true;
    plexus::OccupancyGrid grid = mapper_->grid();
    grid.frame_id = plexus::kWorldFrame;
    grid.stamp = cloud->stamp;
    std::size_t lethal = 0;
    for (std::uint8_t c : grid.cost) lethal += c == plexus::cost::kLethal;
    ctx.results().record("hit_cells", static_cast<double>(mapper_->frame_hit_cells()));
    ctx.results().record("floor_cells", static_cast<double>(mapper_->frame_floor_cells()));
    ctx.results().record("lethal_cells", static_cast<double>(lethal));
    ctx.output("grid", std::move(grid));
  }

 private:
  std::optional<OccupancyMapper> mapper_;
  std::vector<Eigen::Vector3f> points_;
  std::filesystem::path map_out_;
  bool integrated_ = false;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("occupancy_grid");
  m.stage<OccupancyGridStage>();
  return m;
}

}  // namespace
}  // namespace plexus::approximators

PLEXUS_PLUGIN(plexus::approximators::manifest)
