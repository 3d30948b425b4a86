// hubo_ingress_stage.cpp — the `hubo_ingress` source stage: seed 002's scene, Hubo 2+ walking
// to a golf cart under the last command of a planner (hubo_ingress.hpp). In a pipeline, as
// its clock:
//
//   clock: hubo
//   stages:
//     hubo:  { use: hubo_ingress, params: { seed: 1 }, inputs: { cmd_vel: plan.cmd_vel@previous } }
//     merge: { use: merge_clouds, inputs: { cloud_0: hubo.cloud_0, cloud_1: hubo.cloud_1 } }
#include <cmath>
#include <memory>
#include <vector>

#include "hubo_ingress.hpp"
#include "modal_walker.hpp"
#include "plexus/error.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/stage.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/modal_command.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

constexpr const char* kCameraFrame = "camera";
constexpr double kDeg = 3.14159265358979323846 / 180.0;
const std::vector<double> kDefaultObstacles = {1.6, -0.1, 20.0, 0.4, 0.4, 0.5,
                                               2.3, 0.9,  0.0,  0.5, 0.3, 0.8,
                                               2.4, -1.1, 45.0, 0.3, 0.3, 0.3};

HuboIngressConfig config_of(const Params& p) {
  HuboIngressConfig c;
  const std::vector<double> start = p.numbers("start");
  c.start_x = start[0];
  c.start_y = start[1];
  c.start_yaw = start[2] * kDeg;
  const std::vector<double> vehicle = p.numbers("vehicle");
  c.vehicle_x = vehicle[0];
  c.vehicle_y = vehicle[1];
  c.vehicle_yaw = vehicle[2] * kDeg;
  c.floor_height = p.real("floor_height");
  c.standoff = p.real("standoff");
  const std::vector<double> boxes = p.numbers("obstacles");
  if (boxes.size() % 6 != 0)
    throw ParamError("obstacles", "needs 6 numbers per box: x, y, yaw, length, width, height");
  c.obstacles.clear();
  for (std::size_t i = 0; i + 5 < boxes.size(); i += 6)
    c.obstacles.push_back({boxes[i], boxes[i + 1], boxes[i + 2] * kDeg, boxes[i + 3],
                           boxes[i + 4], boxes[i + 5]});
  for (const GroundBox& b : c.obstacles)
    if (b.length <= 0.0 || b.width <= 0.0 || b.height <= 0.0)
      throw ParamError("obstacles", "a box's length, width and height must be positive");
  c.robot_radius = p.real("robot_radius");
  c.max_linear_speed = p.real("max_linear_speed");
  c.max_angular_speed = p.real("max_angular_speed");
  c.sway_frequency = p.real("sway_frequency");
  c.sway_lateral = p.real("sway_lateral");
  c.sway_pitch = p.real("sway_pitch") * kDeg;
  c.head_height = p.real("head_height");
  c.head_pitch = p.real("head_pitch") * kDeg;
  c.pitch_difference = p.real("pitch_difference") * kDeg;
  c.camera_offset = p.real("camera_offset");
  c.camera = hubo_camera(static_cast<int>(p.integer("width")),
                         static_cast<int>(p.integer("height")), p.real("hfov") * kDeg,
                         p.real("vfov") * kDeg);
  c.depth.noise_k = p.real("noise");
  c.depth.resolution = p.real("depth_resolution");
  c.depth.max_range = p.real("max_range");
  c.depth.dropout = p.real("dropout");
  c.depth.seed = static_cast<std::uint64_t>(p.integer("seed"));
  c.texture_cell = p.real("texture_cell");
  c.color_noise = p.real("color_noise");
  c.zone_x = p.real("zone_x");
  c.zone_y = p.real("zone_y");
  c.zone_theta = p.real("zone_theta") * kDeg;
  return c;
}

ModalWalkerConfig walker_of(const Params& p) {
  ModalWalkerConfig w;
  w.walk_speed = p.real("walk_speed");
  w.sidestep_speed = p.real("sidestep_speed");
  w.turn_speed = p.real("turn_speed");
  w.scale_error = p.real("step_scale_error");
  w.yaw_drift = p.real("walk_yaw_drift") * kDeg;
  return w;
}

void check_params(const Params& p) {
  const HuboIngressConfig c = config_of(p);
  const HuboIngress scene(c);
  if (scene.clearance(c.start_x, c.start_y) < c.robot_radius)
    throw ParamError("start", "the start lies within robot_radius of an obstacle or the vehicle");
  const Eigen::Vector3d entry = scene.entry_pose().translation();
  if (scene.clearance(entry.x(), entry.y()) < c.robot_radius)
    throw ParamError("standoff",
                     "P_entry lies within robot_radius of an obstacle or the vehicle: the "
                     "robot could never reach it");
}

std::shared_ptr<Pose> pose_of(const Eigen::Isometry3d& world_from_sensor, double t) {
  auto pose = std::make_shared<Pose>();
  pose->world_from_sensor = world_from_sensor;
  pose->sensor_frame_id = kCameraFrame;
  pose->stamp = t;
  return pose;
}

class HuboIngressSource final : public Stage {
 public:
  static StageContract contract() {
    const HuboIngressConfig d;
    ContractBuilder builder("hubo_ingress", StageKind::source);
    builder
        .doc("Seed 002's embedded scene: Hubo 2+ (radius robot_radius) on flat ground (z = 0) "
             "walking toward a golf-cart-like utility vehicle (2.4 x 1.2 m; the floor at "
             "floor_height between the seat and the dashboard, x in [-0.1, 0.5] m of the "
             "vehicle frame; roof on four pillars, pedals on the floor) past a few boxes. The "
             "robot is a unicycle under the cmd_vel of the previous tick, or Hubo's modal "
             "walking controller under its `command` (one directive at a time, run open loop "
             "with a size error and heading slip), with gait sway "
             "(lateral and pitch at sway_frequency while walking); a step bringing it within "
             "robot_radius of a footprint is refused (a contact). Two head cameras (seed II: "
             "head_pitch down, pitch_difference apart, 320 x 240, hfov 60 deg) ray-cast "
             "registered depth (noise sigma = k z^2) and colour with a procedural texture per "
             "surface. The truth: the robot's pose, the floor rectangle, P_entry standoff "
             "before the passenger-side doorway's midpoint facing in. Results: contacts, "
             "distance_walked, in_zone per frame (the robot within zone_x, zone_y, zone_theta "
             "of P_entry, door coordinates) and the errors dx, dy, dtheta_deg. The pipeline's "
             "clock: frame f is stamped f / rate_hz; ends after `duration`, or the tick after the "
             "`goal` input says all_reached. Deterministic for "
             "a seed and a command sequence.")
        .optional_input<Twist>("cmd_vel", "the planner's command through a feedback edge "
                                          "(plan.cmd_vel@previous): linear.x m/s, angular.z "
                                          "rad/s, held until the next tick; empty = stand")
        .optional_input<ModalCommand>("command", "a modal directive through a feedback edge "
                                                 "(mission.command@previous), run to its end "
                                                 "at walk_speed, sidestep_speed or turn_speed; "
                                                 "ignored while one runs, except stop; not "
                                                 "with cmd_vel on the same tick")
        .optional_input<Goal>("goal", "the mission's goal through a feedback edge "
                                      "(mission.goal@previous): the run ends the tick after "
                                      "it says all_reached");
    for (int i = 0; i < 2; ++i) {
      const std::string n = std::to_string(i);
      const std::string which = i == 0 ? "upper camera (0)" : "lower camera (1)";
      builder
          .output<DepthImage>("depth_" + n, which + ": CV_16UC1, depth_scale 1000, 0 = no "
                                                    "return, the cloud's z")
              .has(property::frame, kCameraFrame)
          .output<ColorImage>("color_" + n, which + ": CV_8UC3 BGR registered to depth_" + n +
                                                    " (same size and intrinsics)")
              .has(property::frame, kCameraFrame)
          .output<Cloud>("cloud_" + n, which + ": organized width x height, optical frame "
                                               "'camera' (x right, y down, z forward), NaN "
                                               "where there is no return")
              .has(property::organized, "yes")
              .has(property::frame, kCameraFrame)
          .output<Pose>("camera_pose_" + n, which + " in the world, true (sway included)")
              .has(property::frame, kWorldFrame)
              .has(property::sensor_frame, kCameraFrame);
    }
    builder
        .output<Odometry>("truth", "frame 'world', child 'base': the torso on the ground with "
                                   "its sway, and the commanded twist; one sample per tick")
            .has(property::frame, kWorldFrame)
        .output<Path>("truth_floor", "the vehicle floor rectangle's 4 corners (world, counter-"
                                     "clockwise, yaw = the vehicle's; corners 0-1 are the "
                                     "doorway edge); its height is floor_height")
        .output<Goal>("truth_entry", "P_entry, world; tolerance = zone_x")
        .param(ParamSpec::real("rate_hz", 30.0).unit("Hz").range(0.1, 1000.0)
                   .doc("frame rate (seed II: 30 fps): frame f is stamped f / rate_hz"))
        .param(ParamSpec::real("duration", 120.0).unit("s").at_least(0.0)
                   .doc("the stream ends after the frame stamped at or before this"))
        .param(ParamSpec::integer("seed", 0).at_least(0)
                   .doc("seed of the depth and colour noise and of the textures"))
        .param(ParamSpec::numbers("start", {0.0, 0.0, 0.0}).size(3)
                   .doc("the robot's start: x, y (m), yaw (deg)"))
        .param(ParamSpec::numbers("vehicle", {4.0, 0.0, -90.0}).size(3)
                   .doc("the vehicle's centre on the ground x, y (m) and heading (deg); the "
                        "default turns its passenger side (-y) toward the start"))
        .param(ParamSpec::real("floor_height", d.floor_height).unit("m").range(0.15, 0.40)
                   .doc("the vehicle floor's height (seed III: steppable, [0.15, 0.40])"))
        .param(ParamSpec::real("standoff", d.standoff).unit("m").range(0.0, 3.0)
                   .doc("P_entry's distance before the doorway edge (doorway's default)"))
        .param(ParamSpec::numbers("obstacles", kDefaultObstacles)
                   .doc("boxes on the ground, 6 numbers each: centre x, y (m), yaw (deg), "
                        "length, width, height (m)"))
        .param(ParamSpec::real("robot_radius", d.robot_radius).unit("m").range(0.05, 1.0)
                   .doc("a step bringing the centre closer than this to a footprint is refused"))
        .param(ParamSpec::real("max_linear_speed", d.max_linear_speed).unit("m/s")
                   .range(0.0, 3.0).doc("|v| limit (seed II: normal 0.5, maximum 1.0)"))
        .param(ParamSpec::real("max_angular_speed", d.max_angular_speed).unit("rad/s")
                   .range(0.0, 5.0).doc("|w| limit"))
        .param(ParamSpec::real("sway_frequency", d.sway_frequency).unit("Hz").range(0.0, 5.0)
                   .doc("gait sway frequency"))
        .param(ParamSpec::real("sway_lateral", d.sway_lateral).unit("m").range(0.0, 0.2)
                   .doc("lateral sway amplitude while walking"))
        .param(ParamSpec::real("sway_pitch", 2.0).unit("deg").range(0.0, 15.0)
                   .doc("pitch sway amplitude while walking"))
        .param(ParamSpec::real("head_height", d.head_height).unit("m").range(0.3, 2.5)
                   .doc("the head frame above the ground (Hubo 2+ is 1.30 m tall)"))
        .param(ParamSpec::real("head_pitch", 30.0).unit("deg").range(0.0, 90.0)
                   .doc("the head's pitch below horizontal (seed II: 30)"))
        .param(ParamSpec::real("pitch_difference", 45.0).unit("deg").range(0.0, 90.0)
                   .doc("between the two cameras (seed II: about 45)"))
        .param(ParamSpec::real("camera_offset", d.camera_offset).unit("m").range(0.0, 0.5)
                   .doc("camera 0 this far above the head frame, camera 1 below"))
        .param(ParamSpec::integer("width", 320).range(1, 4096).unit("px")
                   .doc("per camera (seed II: 320)"))
        .param(ParamSpec::integer("height", 240).range(1, 4096).unit("px")
                   .doc("per camera (seed II: 240)"))
        .param(ParamSpec::real("hfov", 60.0).unit("deg").range(1.0, 170.0)
                   .doc("horizontal field of view (seed II: 60)"))
        .param(ParamSpec::real("vfov", 45.0).unit("deg").range(1.0, 170.0)
                   .doc("vertical field of view per camera (the Xtion's 45)"))
        .param(ParamSpec::real("noise", d.depth.noise_k).unit("1/m").range(0.0, 1.0)
                   .doc("k in the depth noise sigma = k z^2; 0 = exact depth"))
        .param(ParamSpec::real("depth_resolution", d.depth.resolution).unit("m")
                   .range(0.0, 1.0).doc("z is rounded to multiples of this; 0 = none"))
        .param(ParamSpec::real("max_range", d.depth.max_range).unit("m").at_least(1e-3)
                   .doc("hits deeper than this are no return"))
        .param(ParamSpec::real("dropout", 0.0).range(0.0, 0.5)
                   .doc("probability that a pixel with a hit returns nothing"))
        .param(ParamSpec::real("texture_cell", d.texture_cell).unit("m").range(0.005, 2.0)
                   .doc("the coarse cell of the surfaces' random-brightness texture (a fine "
                        "one of a third of it is added)"))
        .param(ParamSpec::real("color_noise", d.color_noise).range(0.0, 50.0)
                   .doc("sigma of the colour's per-pixel noise, grey levels"))
        .param(ParamSpec::real("walk_speed", 0.5).unit("m/s").range(0.01, 1.0)
                   .doc("modal steps forward and backward (seed II: normal 0.5)"))
        .param(ParamSpec::real("sidestep_speed", 0.15).unit("m/s").range(0.01, 1.0)
                   .doc("modal sidesteps"))
        .param(ParamSpec::real("turn_speed", 0.5).unit("rad/s").range(0.01, 1.0)
                   .doc("modal turns in place"))
        .param(ParamSpec::real("step_scale_error", 0.03).range(0.0, 0.3)
                   .doc("sigma of a modal directive's executed size, relative, drawn per "
                        "directive (open-loop walking)"))
        .param(ParamSpec::real("walk_yaw_drift", 1.0).unit("deg/m").range(0.0, 20.0)
                   .doc("sigma of the heading slip while stepping or sidestepping, drawn "
                        "per directive"))
        .param(ParamSpec::real("zone_x", d.zone_x).unit("m").range(0.001, 1.0)
                   .doc("target zone half-depth (seed V: 0.1 m x 0.1 m x 5 deg)"))
        .param(ParamSpec::real("zone_y", d.zone_y).unit("m").range(0.001, 1.0)
                   .doc("target zone half-width"))
        .param(ParamSpec::real("zone_theta", 2.5).unit("deg").range(0.1, 45.0)
                   .doc("target zone half-angle"));
    return builder.check(plexus::check_by_throwing(&check_params)).build();
  }

  void configure(const Params& p) override {
    check_params(p);
    scene_ = std::make_unique<HuboIngress>(config_of(p));
    walker_ = std::make_unique<ModalWalker>(walker_of(p),
                                            static_cast<std::uint64_t>(p.integer("seed")));
    rate_hz_ = p.real("rate_hz");
    duration_ = p.real("duration");
  }

  void process(StageContext& ctx) override {
    const double t = static_cast<double>(ctx.frame()) / rate_hz_;
    const auto goal = ctx.input<Goal>("goal");
    if (t > duration_ + 1e-9 || (goal && goal->all_reached)) {
      ctx.end_of_stream();
      return;
    }
    ctx.set_stamp(t);
    // The command computed on the previous tick drives the walk since then.
    const auto cmd = ctx.input<Twist>("cmd_vel");
    const auto directive = ctx.input<ModalCommand>("command");
    if (cmd && directive)
      throw Error(ctx.stage_id() + ": both cmd_vel and command arrived on one tick; the robot "
                                   "takes a velocity or a modal directive, connect one");
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // vx, vy m/s, w rad/s
    if (cmd) {
      if (!cmd->linear.allFinite() || !cmd->angular.allFinite())
        throw Error(ctx.stage_id() + ": cmd_vel holds a NaN or infinity");
      velocity = Eigen::Vector3d(cmd->linear.x(), 0.0, cmd->angular.z());
      scene_->advance(t - scene_->now(), velocity.x(), 0.0, velocity.z());
    } else {
      if (directive && !walker_->command(*directive)) ctx.results().count("ignored_busy");
      velocity = walker_->velocity();
      walker_->advance(*scene_, t - scene_->now());
    }
    const HuboIngressConfig& c = scene_->config();
    for (int i = 0; i < 2; ++i) {
      const std::string n = std::to_string(i);
      HuboCameraFrame frame;
      scene_->render(i, static_cast<std::uint64_t>(ctx.frame()), frame);
      const PinholeIntrinsics k{c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy};
      auto depth = std::make_shared<DepthImage>();
      depth->depth = frame.depth;
      depth->depth_scale = 1000.0;
      depth->intrinsics = k;
      depth->frame_id = kCameraFrame;
      depth->stamp = t;
      auto color = std::make_shared<ColorImage>();
      color->image = frame.color;
      color->intrinsics = k;
      color->frame_id = kCameraFrame;
      color->stamp = t;
      auto cloud = std::make_shared<Cloud>();
      cloud->points = std::move(frame.cloud);
      cloud->frame_id = kCameraFrame;
      cloud->stamp = t;
      ctx.output<DepthImage>("depth_" + n, std::move(depth));
      ctx.output<ColorImage>("color_" + n, std::move(color));
      ctx.output<Cloud>("cloud_" + n, std::move(cloud));
      ctx.output<Pose>("camera_pose_" + n, pose_of(scene_->world_from_optical(i), t));
    }

    auto truth = std::make_shared<Odometry>();
    OdometrySample sample;
    sample.stamp = t;
    sample.pose = scene_->world_from_base();
    sample.has_twist = true;
    sample.linear = Eigen::Vector3d(velocity.x(), velocity.y(), 0.0);
    sample.angular = Eigen::Vector3d(0.0, 0.0, velocity.z());
    truth->samples.push_back(sample);
    truth->from = last_tick_;
    truth->to = t;
    truth->frame_id = kWorldFrame;
    truth->child_frame_id = "base";
    last_tick_ = t;

    auto floor = std::make_shared<Path>();
    const double yaw = planar_pose_of(scene_->world_from_vehicle()).yaw;
    const auto corners = scene_->floor_corners();
    for (std::size_t i = 0; i < corners.size(); ++i) {
      floor->poses.push_back({corners[i].x(), corners[i].y(), yaw});
      floor->length += (corners[(i + 1) % corners.size()] - corners[i]).norm();
    }
    floor->stamp = t;
    auto entry = std::make_shared<Goal>();
    entry->pose = planar_pose_of(scene_->entry_pose());
    entry->tolerance = c.zone_x;
    entry->all_reached = false;
    entry->stamp = t;

    Results& r = ctx.results();
    r.count("contacts", scene_->contacts() - contacts_);
    contacts_ = scene_->contacts();
    r.set("distance_walked", scene_->distance_walked());
    r.set("directives", static_cast<double>(walker_->directives()));
    const EntryError e = scene_->entry_error();
    r.record("in_zone", e.in_zone ? 1.0 : 0.0);
    r.record("dx", e.dx);
    r.record("dy", e.dy);
    r.record("dtheta_deg", e.dtheta / kDeg);

    ctx.output<Odometry>("truth", std::move(truth));
    ctx.output<Path>("truth_floor", std::move(floor));
    ctx.output<Goal>("truth_entry", std::move(entry));
  }

 private:
  std::unique_ptr<HuboIngress> scene_;
  std::unique_ptr<ModalWalker> walker_;
  double rate_hz_ = 30.0;
  double duration_ = 120.0;
  double last_tick_ = 0.0;
  std::int64_t contacts_ = 0;
};

PluginManifest manifest() {
  PluginManifest m("hubo_ingress");
  m.stage<HuboIngressSource>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
