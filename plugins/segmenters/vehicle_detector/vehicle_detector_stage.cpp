// vehicle_detector_stage.cpp — the vehicle_detector stage type and the plugin's manifest.
//
//   ground:  { use: ground_tracker, inputs: { cloud: merge.cloud } }
//   vehicle: { use: vehicle_detector, inputs: { cloud: ground.obstacles } }
//   # vehicle.vehicle: the vehicle frame in the ground frame; vehicle.vehicle_cloud: its points
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "plexus/frame_check.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/frames.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"
#include "vehicle_detector.hpp"

namespace plexus::segmenters {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<double> flatten(const std::vector<TemplateBox>& boxes) {
  std::vector<double> v;
  for (const TemplateBox& b : boxes) v.insert(v.end(), {b.x0, b.x1, b.y0, b.y1, b.top});
  return v;
}

VehicleDetectorOptions read_options(const plexus::Params& p) {
  VehicleDetectorOptions o;
  const std::vector<double>& footprint = p.numbers("footprint");
  o.length = footprint[0];
  o.width = footprint[1];
  const std::vector<double>& boxes = p.numbers("boxes");
  if (boxes.empty() || boxes.size() % 5 != 0)
    throw plexus::ParamError("boxes", "needs 5 numbers per box (x0, x1, y0, y1, top), at least "
                                      "one box");
  o.boxes.clear();
  for (std::size_t i = 0; i < boxes.size(); i += 5)
    o.boxes.push_back({boxes[i], boxes[i + 1], boxes[i + 2], boxes[i + 3], boxes[i + 4]});
  o.cell = p.real("cell");
  o.max_height = p.real("max_height");
  o.height_tolerance = p.real("height_tolerance");
  o.interior_weight = p.real("interior_weight");
  o.ring = p.real("ring");
  o.ring_weight = p.real("ring_weight");
  o.free_weight = p.real("free_weight");
  o.ground_threshold = p.real("ground_threshold");
  o.min_score = p.real("min_score");
  o.margin = p.real("margin");
  o.coarse_peaks = int(p.integer("coarse_peaks"));
  o.coarse_yaw_step = p.real("coarse_yaw_step") * kDeg;
  const std::vector<double>& region = p.numbers("region");
  o.region = Eigen::Vector4d(region[0], region[1], region[2], region[3]);
  const std::vector<double>& yaw = p.numbers("yaw_range");
  o.yaw_min = yaw[0] * kDeg;
  o.yaw_max = yaw[1] * kDeg;
  o.refine_side = p.boolean("refine_side");
  o.side_band = p.real("side_band");
  o.side_min_height = p.real("side_min_height");
  o.side_top_clearance = p.real("side_top_clearance");
  o.side_min_points = int(p.integer("side_min_points"));
  o.side_min_span = p.real("side_min_span");
  o.side_max_turn = p.real("side_max_turn") * kDeg;
  validate(o);
  return o;
}

class VehicleDetectorStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const VehicleDetectorOptions d;
    return plexus::ContractBuilder("vehicle_detector", plexus::StageKind::segmenter)
        .doc("Finds the vehicle in a rectified obstacle cloud (seed 002, III: vehicle "
             "detection as 2-D template matching): a max-z heightmap of the points at or "
             "below max_height on `cell` cells, and a coarse template (the footprint, boxes "
             "with their top heights in the vehicle frame, a free ring of width `ring` around "
             "it) matched over (x, y, yaw), coarse to fine on cells of 4x, 2x and 1x `cell`; "
             "each maximum is compared with its 180 deg flip so the hood and the rear deck "
             "decide front and back. Score per footprint cell: +1..-1 by the height agreement "
             "on box cells, +interior_weight on other occupied footprint cells, -ring_weight "
             "on occupied ring cells, -free_weight on footprint cells seen as ground only (with "
             "the optional ground_cloud), 0 on unobserved cells. Below min_score (or an empty "
             "cloud) the frame is counted not_found with the reason and `vehicle` is not "
             "output. Then (refine_side) a Huber line through the vertical-face points of the "
             "long side facing the robot (within side_band of it, along the boxes flush with "
             "it, from side_min_height to side_top_clearance below the box's top) gives the yaw and the side's offset; "
             "too few or too short: the template's pose, counted side_fallback. Results: "
             "found, score, flip_score, x, y, yaw_deg, side_points; counters not_found, "
             "side_fallback.")
        .input<plexus::Cloud>("cloud", "obstacle points, rectified: z up, ground at z = 0 and "
                                       "removed (ground_tracker's obstacles)")
        .optional_input<plexus::Cloud>("ground_cloud",
                                       "the rectified cloud with its ground points "
                                       "(ground_tracker's cloud), same frame: cells seen as "
                                       "ground only are free, which pins a footprint whose "
                                       "far part is hidden")
            .needs_same(plexus::property::frame, "cloud", plexus::property::frame)
        .optional_input<plexus::Pose>("robot",
                                      "the sensor's (robot's) pose in the cloud's frame: the "
                                      "near side refined is the one facing it (default: the "
                                      "frame's origin)")
            .needs_same(plexus::property::frame, "cloud", plexus::property::frame)
        .output<plexus::Pose>("vehicle", "the vehicle frame in the cloud's frame (origin at "
                                         "the body's centre on the ground, x forward, y to "
                                         "the driver's side); sensor_frame_id 'vehicle'; only "
                                         "on frames where it was found (with `hold`: from the "
                                         "first found on, the held pose)")
            .has_like(plexus::property::frame, "cloud")
        .output<plexus::Cloud>("vehicle_cloud", "the input points inside the footprint grown "
                                                "by margin (empty when not found)")
            .has_like(plexus::property::frame, "cloud")
            .has(plexus::property::organized, "no")
        .output<plexus::Cloud>("others", "the remaining input points (all of them when not "
                                         "found)")
            .has_like(plexus::property::frame, "cloud")
            .has(plexus::property::organized, "no")
        .output<VehicleDetection>("detection", "found, why, score, pose, flip score")
        .param(ParamSpec::numbers("footprint", {d.length, d.width}).size(2).unit("m")
                   .doc("the vehicle's length (along x_v) and width (hubo_ingress's 2.4 x 1.2)"))
        .param(ParamSpec::numbers("boxes", flatten(d.boxes)).unit("m")
                   .doc("coarse height profile, 5 numbers per box in the vehicle frame: x0, "
                        "x1, y0, y1, top; default hubo_ingress's hood, dashboard, seat back, "
                        "roof, rear deck (boxes above max_height are left out)"))
        .param(ParamSpec::real("cell", d.cell).unit("m").range(0.005, 0.5)
                   .doc("finest heightmap cell (the coarse levels are 2x and 4x)"))
        .param(ParamSpec::real("max_height", d.max_height).unit("m").at_least(0.01)
                   .doc("points above are left out of the heightmap: a roof seen from below "
                        "would hide the profile beneath in a max-z map"))
        .param(ParamSpec::real("height_tolerance", d.height_tolerance).unit("m").at_least(0.001)
                   .doc("a box cell scores +1 at its top, -1 this far off or more"))
        .param(ParamSpec::real("interior_weight", d.interior_weight).at_least(0.0)
                   .doc("score of an occupied footprint cell no box covers (floor, seat)"))
        .param(ParamSpec::real("ring", d.ring).unit("m").at_least(0.0)
                   .doc("width of the free ring around the footprint"))
        .param(ParamSpec::real("ring_weight", d.ring_weight).at_least(0.0)
                   .doc("penalty of an occupied ring cell"))
        .param(ParamSpec::real("free_weight", d.free_weight).at_least(0.0)
                   .doc("penalty of a footprint cell seen as ground only (ground_cloud)"))
        .param(ParamSpec::real("ground_threshold", d.ground_threshold).unit("m").at_least(0.0)
                   .doc("ground_cloud points with |z| <= this are ground (seed 002, III)"))
        .param(ParamSpec::real("min_score", d.min_score)
                   .doc("the best pose's score (per footprint cell) a detection needs"))
        .param(ParamSpec::real("margin", d.margin).unit("m").at_least(0.0)
                   .doc("vehicle_cloud takes the footprint grown by this"))
        .param(ParamSpec::integer("coarse_peaks", d.coarse_peaks).range(1, 100)
                   .doc("distinct coarse maxima refined, each with its flip"))
        .param(ParamSpec::real("coarse_yaw_step", d.coarse_yaw_step / kDeg).unit("deg")
                   .range(0.5, 45.0).doc("yaw step of the exhaustive coarse search"))
        .param(ParamSpec::numbers("region", {d.region[0], d.region[1], d.region[2],
                                             d.region[3]}).size(4).unit("m")
                   .doc("xmin, ymin, xmax, ymax of the vehicle's centre (default: anything "
                        "in view)"))
        .param(ParamSpec::numbers("yaw_range", {-180.0, 180.0}).size(2).unit("deg")
                   .doc("bounds of the vehicle's yaw (default: any)"))
        .param(ParamSpec::boolean("refine_side", d.refine_side)
                   .doc("refine yaw and lateral position on the near long side's faces"))
        .param(ParamSpec::real("side_band", d.side_band).unit("m").range(0.005, 1.0)
                   .doc("face points within this of the matched near side (then of the "
                        "first line)"))
        .param(ParamSpec::real("side_min_height", d.side_min_height).unit("m").at_least(0.0)
                   .doc("face points above this (the ground's noise below)"))
        .param(ParamSpec::real("side_top_clearance", d.side_top_clearance).unit("m")
                   .at_least(0.0)
                   .doc("face points this far below the top of the box flush with the side "
                        "(its top surface's noisy points above)"))
        .param(ParamSpec::integer("side_min_points", d.side_min_points).range(3, 1000000)
                   .doc("fewer face points: the template's pose is kept (side_fallback)"))
        .param(ParamSpec::real("side_min_span", d.side_min_span).unit("m").range(0.01, 100.0)
                   .doc("the face points' extent along the axis a yaw needs"))
        .param(ParamSpec::real("side_max_turn", d.side_max_turn / kDeg).unit("deg")
                   .range(0.1, 45.0)
                   .doc("a line turned more than this from the template is refused"))
        .param(ParamSpec::integer("hold", 0).range(0, 100000)
                   .doc("0: every frame's own detection. N > 0: the vehicle does not move (the "
                        "cloud must be in the fixed frame `world`): `vehicle` and the split use "
                        "the median of the last N detections whose near side was refined (of "
                        "every found one while none was), also on frames without a detection; "
                        "once N refined detections are in, the pose is fixed and the search "
                        "stops (counted held_frames)"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_options(p); }))
        .build();
  }

  void configure(const plexus::Params& p) override {
    options_ = read_options(p);
    hold_window_ = static_cast<int>(p.integer("hold"));
    hold_.emplace(std::max(1, hold_window_));
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto ground = ctx.input<plexus::Cloud>("ground_cloud");
    if (ground && ground->frame_id != cloud->frame_id)
      throw plexus::Error(ctx.stage_id() + ": input 'ground_cloud' is in frame '" +
                          ground->frame_id + "', input 'cloud' in '" + cloud->frame_id +
                          "': both must be the same rectified frame");
    const auto robot = ctx.input<plexus::Pose>("robot");
    Eigen::Vector2d viewpoint = Eigen::Vector2d::Zero();
    if (robot) {
      try {
        plexus::require_same_frame(cloud->frame_id, robot->frame_id, "robot");
        plexus::require_valid(*robot, "input 'robot'");
      } catch (const plexus::Error& e) {
        throw plexus::Error(ctx.stage_id() + ": " + e.what());
      }
      viewpoint = robot->world_from_sensor.translation().head<2>();
    }
    // A held vehicle whose window of refined detections is full is fixed: it does not move,
    // so searching again would only cost the frame its 9 ms.
    const bool fixed = hold_window_ > 0 && hold_->refined() >= hold_window_;
    VehicleDetection d;
    if (fixed)
      d.why = "held: fixed after " + std::to_string(hold_window_) + " refined detections";
    else
      d = detect_vehicle(cloud->points, options_, ground ? &ground->points : nullptr, &viewpoint);
    d.frame_id = cloud->frame_id;
    d.stamp = cloud->stamp;
    plexus::Cloud vehicle_cloud, others;
    vehicle_cloud.frame_id = others.frame_id = cloud->frame_id;
    vehicle_cloud.stamp = others.stamp = cloud->stamp;
    auto& results = ctx.results();
    results.record("found", d.found ? 1.0 : 0.0);
    if (d.found) {
      results.record("score", d.score);
      results.record("flip_score", d.flip_score);
      results.record("x", d.x);
      results.record("y", d.y);
      results.record("yaw_deg", d.yaw / kDeg);
      results.record("side_points", double(d.side_points));
      if (options_.refine_side && !d.side_refined) results.count("side_fallback");
    } else if (fixed) {
      results.count("held_frames");
    } else {
      results.count("not_found");
    }
    // The pose the frame's outputs use: this frame's, or the held one.
    std::optional<Eigen::Isometry3d> vehicle;
    if (d.found) vehicle = d.world_from_vehicle;
    if (hold_window_ > 0) {
      if (cloud->frame_id != plexus::kWorldFrame)
        throw plexus::Error(ctx.stage_id() + ": `hold` needs the cloud in the fixed frame '" +
                            std::string(plexus::kWorldFrame) + "', got '" + cloud->frame_id +
                            "' (a moving frame would drag the held vehicle along)");
      hold_->add(d);
      vehicle.reset();
      if (hold_->has_pose()) {
        const Eigen::Vector3d h = hold_->pose();
        vehicle = planar_pose(h.x(), h.y(), h.z());
        results.record("held_yaw_deg", h.z() / kDeg);
      }
    }
    if (vehicle) {
      const std::vector<bool> in = vehicle_mask(cloud->points, *vehicle, options_);
      for (std::size_t i = 0; i < in.size(); ++i) {
        const auto& p = cloud->points.points[i];
        if (in[i])
          vehicle_cloud.points.push_back(p);
        else if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
          others.points.push_back(p);
      }
      d.vehicle_points = vehicle_cloud.size();
      d.other_points = others.size();
      plexus::Pose pose;
      pose.world_from_sensor = *vehicle;
      pose.frame_id = cloud->frame_id;
      pose.sensor_frame_id = "vehicle";
      pose.stamp = cloud->stamp;
      ctx.output("vehicle", std::move(pose));
    } else {
      for (const auto& p : cloud->points.points)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
          others.points.push_back(p);
      d.other_points = others.size();
    }
    ctx.output("vehicle_cloud", std::move(vehicle_cloud));
    ctx.output("others", std::move(others));
    ctx.output("detection", std::move(d));
  }

 private:
  VehicleDetectorOptions options_;
  int hold_window_ = 0;
  std::optional<VehicleHold> hold_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("vehicle_detector");
  m.port_type<VehicleDetection>("seed 002 §III's vehicle detection: found (or why not), the "
                                "template score, the vehicle's planar pose and the score of "
                                "its 180 deg flip (vehicle_detector)");
  m.stage<VehicleDetectorStage>();
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
