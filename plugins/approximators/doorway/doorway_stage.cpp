// plugins/approximators/doorway/doorway_stage.cpp — stage `doorway`: seed 002 §III's floor
// rectangle behind the doorway, its edge, P_entry and the impingements.
//
//   doorway: { use: doorway, inputs: { cloud: rectified.cloud, robot: vo.pose },
//              params: { mode: axis_known, axis: [1.5, 0.0, 1.5708], vehicle_width: 1.1,
//                        standoff: 0.25 } }
//   dock:    { use: docking, inputs: { pose: vo.pose, entry: doorway.entry } }
#include <cmath>
#include <string>

#include "doorway.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::approximators {
namespace {

constexpr double kDeg = M_PI / 180.0;

template <std::size_t N>
std::array<double, N> numbers(const plexus::Params& p, const std::string& name) {
  std::array<double, N> a{};
  const auto& v = p.numbers(name);
  for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

void require_range(const std::array<double, 2>& r, const std::string& name) {
  if (!(r[0] < r[1])) throw plexus::ParamError(name, "must be [min, max] with min < max");
}

DoorwayOptions read_doorway(const plexus::Params& p) {
  DoorwayOptions o;
  o.slice_min = p.real("slice_min");
  o.slice_max = p.real("slice_max");
  if (o.slice_min >= o.slice_max) throw plexus::ParamError("slice_max", "must exceed slice_min");
  o.max_tilt = p.real("max_tilt_deg") * kDeg;
  o.plane_distance = p.real("plane_distance");
  o.ransac_iterations = int(p.integer("ransac_iterations"));
  o.min_inliers = std::size_t(p.integer("min_inliers"));
  o.min_score = p.real("min_score");
  o.cell = p.real("cell");
  o.min_fill = p.real("min_fill");
  o.closing = int(p.integer("closing"));
  o.iterations = int(p.integer("iterations"));
  o.samples = int(p.integer("samples"));
  o.elite_fraction = p.real("elite_fraction");
  o.seed = std::uint32_t(p.integer("seed"));
  o.axis_known = p.string("mode") == "axis_known";
  if (p.has("axis")) {
    if (!o.axis_known)
      throw plexus::ParamError("axis", "is the centreline of mode axis_known; mode is general");
    o.axis = numbers<3>(p, "axis");
    o.axis[2] *= kDeg;
  }
  o.vehicle_width = p.real("vehicle_width");
  o.along_range = numbers<2>(p, "along_range");
  o.length_range = numbers<2>(p, "length_range");
  o.width_range = numbers<2>(p, "width_range");
  o.center_box = numbers<4>(p, "center_box");
  auto yaw = numbers<2>(p, "yaw_range_deg");
  o.yaw_range = {yaw[0] * kDeg, yaw[1] * kDeg};
  require_range(o.along_range, "along_range");
  require_range(o.length_range, "length_range");
  require_range(o.width_range, "width_range");
  require_range(yaw, "yaw_range_deg");
  if (o.center_box[0] >= o.center_box[2] || o.center_box[1] >= o.center_box[3])
    throw plexus::ParamError("center_box", "must be [xmin, ymin, xmax, ymax] with min < max");
  o.standoff = p.real("standoff");
  o.impingement_min = p.real("impingement_min");
  o.impingement_max = p.real("impingement_max");
  if (o.impingement_min >= o.impingement_max)
    throw plexus::ParamError("impingement_max", "must exceed impingement_min");
  return o;
}

class Doorway final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("doorway", plexus::StageKind::approximator)
        .doc("Seed 002 §III: the vehicle floor behind a doorway. The floor slice "
             "z in [slice_min, slice_max] (widened by plane_distance) of a rectified cloud (z "
             "up, ground at 0), a RANSAC plane whose normal is within max_tilt_deg of "
             "vertical, and the rectangle R maximising A * (P(R) - min_fill * fill), P(R) = "
             "(N_in - N_out)/A the seed's score (floor-plane inlier and outlier cells of the "
             "slice inside R, A its area in cells), fill the floor's seen density, by a "
             "cross-entropy search of `iterations` rounds, deterministic for `seed`. mode "
             "axis_known: the vehicle's centreline (parameter `axis`, or input `vehicle` on "
             "frames where it arrives) and `vehicle_width` are given, the free variables are "
             "the centre along the axis and the length (the seed's case); general: centre, yaw, "
             "length, width within bounds. The doorway is the side facing the robot, P_entry "
             "`standoff` before its midpoint facing in; impingements are the points above the "
             "floor inside R. Results: found, length, width, impingements, score; counts "
             "no_floor, no_axis.")
        .input<plexus::Cloud>("cloud", "the vehicle's points, rectified: z up, ground at 0")
        .optional_input<plexus::Pose>("robot", "the robot in the cloud's frame: picks the "
                                               "doorway side (default: the frame's origin)")
        .optional_input<plexus::Pose>("vehicle", "axis_known: the vehicle frame in the cloud's "
                                                 "frame (origin on the ground at the body's "
                                                 "centre, x forward): the axis on this frame")
        .output<plexus::approximators::FloorRectangle>("floor", "the floor rectangle, plane, "
                                                                "doorway edge, P_entry, or "
                                                                "found = false and why")
        .output<plexus::Path>("edge", "the doorway edge as two poses heading along it "
                                      "(empty when no floor was found)")
        .output<plexus::Goal>("entry", "P_entry; only on frames where the floor was found")
        .output<plexus::Cloud>("impingements", "points above the floor inside the rectangle")
        .param(ParamSpec::real("slice_min", 0.15).unit("m").doc("floor slice's lowest z (§III)"))
        .param(ParamSpec::real("slice_max", 0.40).unit("m").doc("floor slice's highest z (§III)"))
        .param(ParamSpec::real("max_tilt_deg", 5.0).unit("deg").range(0.0, 45.0)
                   .doc("largest angle of the floor's normal to vertical (§III)"))
        .param(ParamSpec::real("plane_distance", 0.02).unit("m").range(0.001, 0.2)
                   .doc("RANSAC inlier distance: a depth camera's noise at 1-2 m"))
        .param(ParamSpec::integer("ransac_iterations", 300).range(1, 100000)
                   .doc("RANSAC hypotheses"))
        .param(ParamSpec::integer("min_inliers", 50).range(3, 10000000)
                   .doc("fewer plane inliers: no floor"))
        .param(ParamSpec::real("min_score", 0.2).range(-1e9, 1.0)
                   .doc("a best rectangle whose P(R) is below this is no floor (counted "
                        "no_floor): on hubo_ingress's walk (seed 1) a seen floor scores "
                        "0.09-0.94 (median 0.70), rectangles on floorless slices at most 0.15"))
        .param(ParamSpec::real("cell", 0.02).unit("m").range(0.002, 0.5)
                   .doc("cell of the counts N_in, N_out and of A: about the point spacing"))
        .param(ParamSpec::real("min_fill", 0.25).range(0.0, 1.0)
                   .doc("R grows over cells while they are floor more often than this share of "
                        "the floor's seen density: below it a cell costs more than it brings "
                        "(P(R) alone is flat inside a seen floor and shrinks R off the pedals)"))
        .param(ParamSpec::integer("closing", 1).range(0, 10)
                   .doc("cells: the morphological closing of the inlier cells whose fill is "
                        "the floor's seen density (fills the gaps between far scan lines)"))
        .param(ParamSpec::integer("iterations", 10).range(1, 1000)
                   .doc("cross-entropy iterations (§III: 10 suffice)"))
        .param(ParamSpec::integer("samples", 200).range(10, 100000).doc("rectangles per iteration"))
        .param(ParamSpec::real("elite_fraction", 0.1).range(0.01, 0.5)
                   .doc("share of each iteration's best rectangles the next one samples around"))
        .param(ParamSpec::integer("seed", 1).range(0, 4294967295).doc("random seed"))
        .param(ParamSpec::choice("mode", "axis_known", {"axis_known", "general"})
                   .doc("axis_known: the seed's 2 free variables; general: 5"))
        .param(ParamSpec::numbers("axis").size(3)
                   .doc("axis_known: a point x, y (m) of the vehicle's centreline and its yaw "
                        "(deg); on frames where input `vehicle` arrives that pose replaces it; "
                        "without either a frame has no floor (why: no axis)"))
        .param(ParamSpec::real("vehicle_width", 1.2).unit("m").range(0.1, 5.0)
                   .doc("axis_known: the rectangle's width (§III: about the vehicle's)"))
        .param(ParamSpec::numbers("along_range", {-2.0, 2.0}).size(2).unit("m")
                   .doc("axis_known: bounds of the centre's offset along the axis"))
        .param(ParamSpec::numbers("length_range", {0.2, 1.2}).size(2).unit("m")
                   .doc("bounds of the length along the axis (seat to dashboard)"))
        .param(ParamSpec::numbers("width_range", {0.4, 1.6}).size(2).unit("m")
                   .doc("general: bounds of the width"))
        .param(ParamSpec::numbers("center_box", {-5.0, -5.0, 5.0, 5.0}).size(4).unit("m")
                   .doc("general: xmin, ymin, xmax, ymax of the centre (narrowed to the "
                        "inliers' extent)"))
        .param(ParamSpec::numbers("yaw_range_deg", {-90.0, 90.0}).size(2).unit("deg")
                   .doc("general: bounds of the yaw (a rectangle repeats every 180 deg)"))
        .param(ParamSpec::real("standoff", 0.25).unit("m").range(0.0, 3.0)
                   .doc("P_entry's distance before the edge: Hubo 2+'s half foot and a margin"))
        .param(ParamSpec::real("impingement_min", 0.04).unit("m").at_least(0.0)
                   .doc("impingements start this far above the floor plane (2 x noise)"))
        .param(ParamSpec::real("impingement_max", 1.5).unit("m").at_least(0.0)
                   .doc("and end here (the steering wheel included, the roof not)"))
        .check(plexus::check_by_throwing(&read_doorway))
        .build();
  }

  void configure(const plexus::Params& p) override {
    options_ = read_doorway(p);
    has_axis_ = p.has("axis");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    Eigen::Vector2d robot = Eigen::Vector2d::Zero();
    if (const auto pose = ctx.input<plexus::Pose>("robot")) {
      plexus::require_valid(*pose, ctx.stage_id() + ": input 'robot'");
      robot = pose->world_from_sensor.translation().head<2>();
    }
    DoorwayOptions options = options_;
    bool have_axis = has_axis_;
    if (const auto vehicle = ctx.input<plexus::Pose>("vehicle")) {
      options.axis = axis_from_vehicle(*vehicle, *cloud, ctx.stage_id());
      have_axis = true;
    }
    plexus::Cloud impinging;
    FloorRectangle r;
    if (options.axis_known && !have_axis) {
      r.frame_id = impinging.frame_id = cloud->frame_id;
      r.stamp = impinging.stamp = cloud->stamp;
      r.why = "no axis: mode axis_known needs parameter 'axis' or a 'vehicle' pose";
      ctx.results().count("no_axis");
    } else {
      r = find_doorway(*cloud, options, robot, &impinging);
    }
    plexus::Path edge;
    edge.frame_id = cloud->frame_id;
    edge.stamp = cloud->stamp;
    ctx.results().record("found", r.found ? 1.0 : 0.0);
    if (r.found) {
      const double along = std::atan2(r.edge_b.y() - r.edge_a.y(), r.edge_b.x() - r.edge_a.x());
      edge.poses = {{r.edge_a.x(), r.edge_a.y(), along}, {r.edge_b.x(), r.edge_b.y(), along}};
      edge.length = (r.edge_b - r.edge_a).norm();
      plexus::Goal entry;
      entry.pose = r.entry;
      entry.tolerance = 0.05;
      entry.frame_id = cloud->frame_id;
      entry.stamp = cloud->stamp;
      ctx.output("entry", std::move(entry));
      ctx.results().record("length", r.length);
      ctx.results().record("width", r.width);
      ctx.results().record("floor_height", r.height);
      ctx.results().record("score", r.score);
      ctx.results().record("impingements", double(r.impingements));
    } else if (have_axis || !options.axis_known) {
      ctx.results().count("no_floor");
    }
    ctx.output("edge", std::move(edge));
    ctx.output("impingements", std::move(impinging));
    ctx.output("floor", std::move(r));
  }

 private:
  // The centreline of axis_known from the vehicle frame: its origin and the yaw of its x axis.
  std::array<double, 3> axis_from_vehicle(const plexus::Pose& vehicle, const plexus::Cloud& cloud,
                                          const std::string& stage) const {
    const std::string who = stage + ": input 'vehicle'";
    if (!options_.axis_known)
      throw plexus::Error(who + " gives the axis of mode axis_known; mode is general");
    plexus::require_valid(vehicle, who);
    if (!vehicle.frame_id.empty() && !cloud.frame_id.empty() && vehicle.frame_id != cloud.frame_id)
      throw plexus::Error(who + " is in frame '" + vehicle.frame_id + "', the cloud in '" +
                          cloud.frame_id + "': expected the vehicle in the cloud's frame");
    const Eigen::Vector3d forward = vehicle.world_from_sensor.linear().col(0);
    if (forward.head<2>().norm() < 0.5)
      throw plexus::Error(who + ": its x axis is " +
                          std::to_string(std::asin(std::min(1.0, std::abs(forward.z()))) / kDeg) +
                          " deg from the ground plane, expected a vehicle standing on it");
    const Eigen::Vector3d origin = vehicle.world_from_sensor.translation();
    return {origin.x(), origin.y(), std::atan2(forward.y(), forward.x())};
  }

  DoorwayOptions options_;
  bool has_axis_ = false;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("doorway");
  m.port_type<plexus::approximators::FloorRectangle>(
      "seed 002 §III's vehicle floor rectangle: centre, yaw, length, width, floor plane, the "
      "doorway edge facing the robot, P_entry, impingement count; found = false and why");
  m.stage<Doorway>();
  return m;
}

}  // namespace
}  // namespace plexus::approximators

PLEXUS_PLUGIN(plexus::approximators::manifest)
