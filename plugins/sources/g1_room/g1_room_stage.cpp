// g1_room_stage.cpp — the `g1_room` source stage: seed 003's closed loop, the G1 walking in
// its room under the planner's last command (g1_room.hpp). In a pipeline, as its clock:
//
//   clock: sim
//   stages:
//     sim: { use: g1_room, params: { seed: 1 }, inputs: { cmd_vel: dwa.cmd_vel@previous } }
//     ekf: { use: pose_ekf, inputs: { odometry: sim.odometry, imu: sim.imu, visual: sim.visual } }
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "g1_room.hpp"
#include "plexus/error.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/stage.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

constexpr const char* kCameraFrame = "camera";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

G1RoomConfig config_of(const Params& p) {
  G1RoomConfig c;
  const std::vector<double> start = p.numbers("start");
  c.start_x = start[0];
  c.start_y = start[1];
  c.start_yaw = start[2] * kDeg;
  c.robot_radius = p.real("robot_radius");
  c.velocity_lag = p.real("velocity_lag");
  c.max_linear_speed = p.real("max_linear_speed");
  c.max_angular_speed = p.real("max_angular_speed");
  c.max_linear_accel = p.real("max_linear_accel");
  c.max_angular_accel = p.real("max_angular_accel");
  c.sway_frequency = p.real("sway_frequency");
  c.sway_lateral = p.real("sway_lateral");
  c.sway_roll = p.real("sway_roll") * kDeg;
  c.sway_yaw = p.real("sway_yaw") * kDeg;
  c.person_speed = p.real("person_speed");
  c.camera_height = p.real("camera_height");
  c.camera_pitch = p.real("camera_pitch") * kDeg;
  c.camera = camera_from_fov(static_cast<int>(p.integer("width")),
                             static_cast<int>(p.integer("height")), p.real("hfov") * kDeg,
                             p.real("vfov") * kDeg);
  c.depth.noise_k = p.real("noise");
  c.depth.resolution = p.real("depth_resolution");
  c.depth.max_range = p.real("max_range");
  c.depth.dropout = p.real("dropout");
  c.depth.seed = static_cast<std::uint64_t>(p.integer("seed"));
  c.imu_rate = p.real("imu_rate");
  c.gyro_noise = p.real("gyro_noise");
  c.gyro_bias_z = p.real("gyro_bias_z") * kDeg;
  c.accel_noise = p.real("accel_noise");
  c.odom_rate = p.real("odom_rate");
  c.odom_scale_error = p.real("odom_scale_error");
  c.odom_yaw_rate_bias = p.real("odom_yaw_rate_bias") * kDeg;
  c.visual_rate = p.real("visual_rate");
  c.visual_position_noise = p.real("visual_position_noise");
  c.visual_angle_noise = p.real("visual_angle_noise") * kDeg;
  c.visual_latency = p.real("visual_latency");
  c.visual_dropout_period = p.real("visual_dropout_period");
  c.visual_dropout_duration = p.real("visual_dropout_duration");
  c.visual_outlier_rate = p.real("visual_outlier_rate");
  c.visual_outlier_jump = p.real("visual_outlier_jump");
  return c;
}

void check_params(const Params& p) {
  const G1RoomConfig c = config_of(p);
  if (c.visual_dropout_duration >= c.visual_dropout_period && c.visual_dropout_period > 0.0)
    throw ParamError("visual_dropout_duration",
                     "must be shorter than visual_dropout_period (else no visual sample "
                     "ever arrives)");
  G1Room room(c);
  if (room.clearance(c.start_x, c.start_y, 0.0) < c.robot_radius)
    throw ParamError("start", "the start lies within robot_radius of an obstacle");
}

class G1RoomSource final : public Stage {
 public:
  static StageContract contract() {
    const G1RoomConfig d;
    ContractBuilder builder("g1_room", StageKind::source);
    builder
        .doc("Seed 003's closed-loop simulation: a Unitree G1 (radius 0.25 m) walking in an "
             "8 x 6 m room (x in [-1, 7], y in [-1, 5]: walls 2.5 m high, an inner wall at "
             "x = 5 with a 1 m door at y in [3.5, 4.5], two tables, two cabinets, a pillar, a "
             "person walking back and forth on x = 4) under the commanded Twist of the "
             "previous tick: unicycle, first-order velocity lag and limits, gait sway; a step "
             "that would bring its centre within robot_radius of an obstacle is refused (a "
             "contact). A D435i-like camera ray-casts the room (noise sigma = k z^2), and the "
             "IMU (200 Hz), leg odometry (50 Hz, scale error and yaw-rate bias), visual "
             "localisation (5 Hz, late, with dropouts and outliers) and the truth arrive as "
             "the batches of samples in (previous tick, this tick]. The pipeline's clock: "
             "frame f is stamped f / rate_hz; the stream ends after `duration`, or once the "
             "`goal` input (a feedback edge from the waypoint list) says the last waypoint is "
             "reached. Deterministic for a seed and a command sequence.")
        .optional_input<Twist>("cmd_vel", "the planner's command, through a feedback edge "
                                          "(dwa.cmd_vel@previous): linear.x m/s, angular.z "
                                          "rad/s; empty = stand still")
        .optional_input<Goal>("goal", "the waypoint list's goal, through a feedback edge "
                                      "(goals.goal@previous): the run ends the tick after it "
                                      "says all_reached")
        .output<Cloud>("cloud", "organized width x height, frame 'camera' (optical: x right, "
                                "y down, z forward), NaN where there is no return")
            .has(property::organized, "yes")
            .has(property::frame, kCameraFrame)
        .output<Pose>("camera_pose", "the camera in the world, true (sway included): what a "
                                     "perfect localiser would give")
            .has(property::frame, kWorldFrame)
            .has(property::sensor_frame, kCameraFrame)
        .output<ImuSamples>("imu", "frame 'imu' (the base's axes): gyro = true angular "
                                   "velocity + noise + z bias, accelerometer = specific force "
                                   "(gravity + motion) + noise")
        .output<Odometry>("odometry", "frame 'odom' (the start), child 'base': leg odometry "
                                      "integrated from the true motion with a scale error and "
                                      "a yaw-rate bias; poses and twists")
            .has(property::frame, "odom")
        .output<Odometry>("visual", "frame 'world', child 'base': the true pose + noise, late "
                                    "by visual_latency (stamps keep the capture time), with "
                                    "dropouts and outliers; covariance from the sigmas")
            .has(property::frame, kWorldFrame)
        .output<Odometry>("truth", "frame 'world', child 'base': the true base pose (sway "
                                   "included) and the unicycle's twist, one sample per tick")
            .has(property::frame, kWorldFrame)
        .param(ParamSpec::real("rate_hz", 15.0).unit("Hz").range(0.1, 1000.0)
                   .doc("camera frame rate: frame f is stamped f / rate_hz"))
        .param(ParamSpec::real("duration", 120.0).unit("s").at_least(0.0)
                   .doc("the stream ends after the frame stamped at or before this"))
        .param(ParamSpec::integer("seed", 0).at_least(0)
                   .doc("noise seed of every stream and of the depth"))
        .param(ParamSpec::numbers("start", {0.0, 0.0, 0.0}).size(3)
                   .doc("the robot's start in the world: x, y (m), yaw (deg)"))
        .param(ParamSpec::real("robot_radius", d.robot_radius).unit("m").range(0.05, 1.0)
                   .doc("a step bringing the centre closer than this to an obstacle is "
                        "refused"))
        .param(ParamSpec::real("velocity_lag", d.velocity_lag).unit("s").range(1e-3, 10.0)
                   .doc("time constant of the first-order lag from command to speed"))
        .param(ParamSpec::real("max_linear_speed", d.max_linear_speed).unit("m/s")
                   .range(0.0, 3.0).doc("|v| limit, forward and backward"))
        .param(ParamSpec::real("max_angular_speed", d.max_angular_speed).unit("rad/s")
                   .range(0.0, 5.0).doc("|w| limit"))
        .param(ParamSpec::real("max_linear_accel", d.max_linear_accel).unit("m/s²")
                   .range(1e-3, 20.0).doc("|dv/dt| limit"))
        .param(ParamSpec::real("max_angular_accel", d.max_angular_accel).unit("rad/s²")
                   .range(1e-3, 50.0).doc("|dw/dt| limit"))
        .param(ParamSpec::real("sway_frequency", d.sway_frequency).unit("Hz").range(0.0, 5.0)
                   .doc("gait sway frequency"))
        .param(ParamSpec::real("sway_lateral", d.sway_lateral).unit("m").range(0.0, 0.2)
                   .doc("lateral sway amplitude of the base while walking"))
        .param(ParamSpec::real("sway_roll", 2.0).unit("deg").range(0.0, 15.0)
                   .doc("roll sway amplitude while walking"))
        .param(ParamSpec::real("sway_yaw", 2.0).unit("deg").range(0.0, 15.0)
                   .doc("yaw wobble amplitude while walking"))
        .param(ParamSpec::real("person_speed", d.person_speed).unit("m/s").range(0.0, 3.0)
                   .doc("the person's walking speed between (4, -0.5) and (4, 3); 0 = stands "
                        "at (4, -0.5)"))
        .param(ParamSpec::real("camera_height", d.camera_height).unit("m").range(0.1, 2.5)
                   .doc("the camera's height above the floor"))
        .param(ParamSpec::real("camera_pitch", 20.0).unit("deg").range(15.0, 30.0)
                   .doc("the camera looks this far below the horizontal"))
        .param(ParamSpec::integer("width", 160).range(1, 4096).unit("px"))
        .param(ParamSpec::integer("height", 120).range(1, 4096).unit("px"))
        .param(ParamSpec::real("hfov", 87.0).unit("deg").range(1.0, 170.0)
                   .doc("horizontal field of view (D435i depth: 87)"))
        .param(ParamSpec::real("vfov", 58.0).unit("deg").range(1.0, 170.0)
                   .doc("vertical field of view (D435i depth: 58)"))
        .param(ParamSpec::real("noise", 3.7e-3).unit("1/m").range(0.0, 1.0)
                   .doc("k in the depth noise sigma = k z^2; 0 = exact depth"))
        .param(ParamSpec::real("depth_resolution", 1e-3).unit("m").range(0.0, 1.0)
                   .doc("z is rounded to multiples of this; 0 = no rounding"))
        .param(ParamSpec::real("max_range", 4.0).unit("m").at_least(1e-3)
                   .doc("hits deeper than this are NaN"))
        .param(ParamSpec::real("dropout", 0.0).range(0.0, 0.5)
                   .doc("probability that a pixel with a hit returns nothing"))
        .param(ParamSpec::real("imu_rate", d.imu_rate).unit("Hz").range(1.0, 2000.0))
        .param(ParamSpec::real("gyro_noise", d.gyro_noise).unit("rad/s").range(0.0, 1.0)
                   .doc("white noise sigma per axis"))
        .param(ParamSpec::real("gyro_bias_z", 0.2).unit("deg/s").range(-10.0, 10.0)
                   .doc("constant bias of the gyro's z"))
        .param(ParamSpec::real("accel_noise", d.accel_noise).unit("m/s²").range(0.0, 5.0)
                   .doc("white noise sigma per axis"))
        .param(ParamSpec::real("odom_rate", d.odom_rate).unit("Hz").range(1.0, 1000.0))
        .param(ParamSpec::real("odom_scale_error", d.odom_scale_error).range(-0.5, 0.5)
                   .doc("odometry distance = (1 + this) x true distance"))
        .param(ParamSpec::real("odom_yaw_rate_bias", 0.5).unit("deg/s").range(-20.0, 20.0)
                   .doc("added to the odometry's yaw rate (its heading drifts)"))
        .param(ParamSpec::real("visual_rate", d.visual_rate).unit("Hz").range(0.1, 100.0))
        .param(ParamSpec::real("visual_position_noise", d.visual_position_noise).unit("m")
                   .range(0.0, 1.0).doc("sigma per axis"))
        .param(ParamSpec::real("visual_angle_noise", 1.0).unit("deg").range(0.0, 30.0)
                   .doc("sigma per axis (rotation vector, world axes)"))
        .param(ParamSpec::real("visual_latency", d.visual_latency).unit("s").range(0.0, 5.0)
                   .doc("a sample stamped t arrives on the first tick at or after t + this"))
        .param(ParamSpec::real("visual_dropout_period", d.visual_dropout_period).unit("s")
                   .at_least(0.0).doc("a dropout ends every period; 0 = none"))
        .param(ParamSpec::real("visual_dropout_duration", d.visual_dropout_duration)
                   .unit("s").at_least(0.0)
                   .doc("no sample stamped in [k period - duration, k period); 0 = none"))
        .param(ParamSpec::real("visual_outlier_rate", d.visual_outlier_rate).range(0.0, 1.0)
                   .doc("probability that a sample is displaced"))
        .param(ParamSpec::real("visual_outlier_jump", d.visual_outlier_jump).unit("m")
                   .range(0.0, 10.0).doc("horizontal displacement of an outlier"));
    return builder.check(plexus::check_by_throwing(&check_params)).build();
  }

  void configure(const Params& p) override {
    check_params(p);
    room_ = std::make_unique<G1Room>(config_of(p));
    rate_hz_ = p.real("rate_hz");
    duration_ = p.real("duration");
  }

  void process(StageContext& ctx) override {
    // One time for the frame, the stamp's nanosecond, so every stream's batch ends at it.
    const double t = Stamp(static_cast<double>(ctx.frame()) / rate_hz_).seconds();
    const auto goal = ctx.input<Goal>("goal");
    if (t > duration_ + 1e-9 || (goal && goal->all_reached)) {
      ctx.end_of_stream();
      return;
    }
    ctx.set_stamp(t);
    VelocityCommand command;
    if (const auto cmd = ctx.input<Twist>("cmd_vel")) {
      if (!cmd->linear.allFinite() || !cmd->angular.allFinite())
        throw Error("g1_room: cmd_vel holds a NaN or infinity");
      command.linear = cmd->linear.x();
      command.angular = cmd->angular.z();
    }
    streams_.clear();
    room_->advance(t, command, streams_);

    auto cloud = std::make_shared<Cloud>();
    room_->render(static_cast<std::uint64_t>(ctx.frame()), cloud->points);
    cloud->frame_id = kCameraFrame;
    cloud->stamp = t;
    auto pose = std::make_shared<Pose>();
    pose->world_from_sensor = room_->world_from_camera();
    pose->sensor_frame_id = kCameraFrame;
    pose->stamp = t;

    Results& r = ctx.results();
    r.count("contacts", room_->contacts() - contacts_);
    contacts_ = room_->contacts();
    r.count("visual_dropped", streams_.visual_dropped);
    r.count("visual_outliers", streams_.visual_outliers);
    r.record("speed", std::abs(room_->speed()));
    r.set("distance_walked", room_->distance_walked());
    // The true clearance: from the robot's edge to the nearest obstacle (the person included).
    const double clearance =
        room_->clearance(room_->x(), room_->y(), t) - room_->config().robot_radius;
    r.record("clearance", clearance);
    min_clearance_ = std::min(min_clearance_, clearance);
    r.set("min_clearance", min_clearance_);

    ctx.output<Cloud>("cloud", std::move(cloud));
    ctx.output<Pose>("camera_pose", std::move(pose));
    ctx.output<ImuSamples>("imu", std::make_shared<ImuSamples>(streams_.imu));
    ctx.output<Odometry>("odometry", std::make_shared<Odometry>(streams_.odometry));
    ctx.output<Odometry>("visual", std::make_shared<Odometry>(streams_.visual));
    ctx.output<Odometry>("truth", std::make_shared<Odometry>(streams_.truth));
  }

 private:
  std::unique_ptr<G1Room> room_;
  G1RoomStreams streams_;
  double rate_hz_ = 15.0;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  double duration_ = 120.0;
  std::int64_t contacts_ = 0;
};

PluginManifest manifest() {
  PluginManifest m("g1_room");
  m.stage<G1RoomSource>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
