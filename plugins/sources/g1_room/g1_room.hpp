// g1_room.hpp — seed 003's closed-loop simulation: a Unitree G1 walking through an 8 × 6 m
// room (walls, a door, tables, cabinets, a pillar, a person walking across) under the
// commanded Twist, with its D435i-like depth camera and the IMU, leg-odometry, visual
// localisation and ground-truth streams, each at its own rate. The `g1_room` source stage
// (g1_room_stage.cpp) wraps it; tests and the bench use it directly:
//
//   using namespace plexus::sources;
//   G1Room room(G1RoomConfig{});             // the robot at config.start, standing
//   G1RoomStreams streams;
//   room.advance(0.0, {0.0, 0.0}, streams);  // the samples stamped 0
//   room.advance(1.0 / 15, {0.3, 0.1}, streams);  // walk: v = 0.3 m/s, w = 0.1 rad/s
//   room.render(1, cloud);                   // the camera frame at now()
//
// Frames: world x, y on the floor (z up, floor z = 0), the room spans x in [-1, 7],
// y in [-1, 5] (README.md). The base is the pelvis projected on the floor: the unicycle's
// point moved by the gait sway (lateral offset, roll, yaw wobble). Everything is a pure
// function of the configuration and the command sequence (counter-based noise).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Geometry>

#include "depth_camera.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/odometry.hpp"

namespace plexus::sources {

struct G1RoomConfig {
  double start_x = 0.0, start_y = 0.0, start_yaw = 0.0;  // m, m, rad
  double robot_radius = 0.25;      // m: closer to an obstacle than this is a contact
  double velocity_lag = 0.2;       // s: first-order time constant of v and w
  double max_linear_speed = 0.5;   // m/s, forward and backward
  double max_angular_speed = 1.0;  // rad/s
  double max_linear_accel = 1.0;   // m/s²
  double max_angular_accel = 2.0;  // rad/s²
  double sway_frequency = 1.8;     // Hz
  double sway_lateral = 0.02;      // m, amplitude while walking
  double sway_roll = 0.035;        // rad
  double sway_yaw = 0.035;         // rad
  double person_speed = 0.8;       // m/s; 0 = the person stands at the line's start
  double camera_height = 1.2;      // m above the floor
  double camera_pitch = 0.349;     // rad, down
  PinholeCamera camera;            // set from the FOV by camera_from_fov()
  DepthModel depth;
  double imu_rate = 200.0;                 // Hz
  double gyro_noise = 0.01;                // rad/s, per axis
  double gyro_bias_z = 0.00349;            // rad/s
  double accel_noise = 0.02;               // m/s², per axis
  double odom_rate = 50.0;                 // Hz
  double odom_scale_error = 0.03;          // odometry distance = (1 + this) · true distance
  double odom_yaw_rate_bias = 0.00873;     // rad/s added to the yaw rate
  double visual_rate = 5.0;                // Hz
  double visual_position_noise = 0.03;     // m, per axis
  double visual_angle_noise = 0.01745;     // rad, per axis
  double visual_latency = 0.1;             // s
  double visual_dropout_period = 15.0;     // s: a dropout ends every period
  double visual_dropout_duration = 2.0;    // s: no sample in [k P - D, k P)
  double visual_outlier_rate = 0.02;       // probability that a sample jumps
  double visual_outlier_jump = 0.5;        // m, horizontal, random direction
  std::uint64_t seed = 0;
};

// A pinhole camera of width × height pixels seeing hfov × vfov (rad), centred.
PinholeCamera camera_from_fov(int width, int height, double hfov, double vfov);

// An axis-aligned box of the room (walls, tables, cabinets), world frame.
struct RoomBox {
  const char* name;
  Eigen::Vector3d centre;
  Eigen::Vector3d half;
};
// The room's fixed boxes, and its pillar (a vertical cylinder standing on the floor).
const std::vector<RoomBox>& room_boxes();
struct RoomPillar {
  Eigen::Vector2d centre{2.0, 1.8};
  double radius = 0.2;
  double height = 2.5;
};
// The person: a vertical capsule of `radius` up to `height`, walking back and forth between
// `a` and `b`.
struct RoomPerson {
  Eigen::Vector2d a{4.0, -0.5};
  Eigen::Vector2d b{4.0, 3.0};
  double radius = 0.25;
  double height = 1.75;
};

struct VelocityCommand {
  double linear = 0.0;   // m/s along the base's x
  double angular = 0.0;  // rad/s about z
};

// What advance() appends: the samples stamped in (previous call, this call]; visual ones
// once their latency has passed (stamp + latency ≤ the call's time), truth one per call.
struct G1RoomStreams {
  ImuSamples imu;
  Odometry odometry;
  Odometry visual;
  Odometry truth;
  std::int64_t visual_dropped = 0;   // samples lost to dropouts in this interval
  std::int64_t visual_outliers = 0;  // displaced samples among those delivered
  void clear();
};

class G1Room {
 public:
  explicit G1Room(const G1RoomConfig& config);

  // Simulates up to `t` (≥ now()) under `command` (clamped to the limits) and appends the
  // streams' samples to `out`; the first call (any t ≥ 0) starts at 0.
  void advance(double t, const VelocityCommand& command, G1RoomStreams& out);
  // The organized depth cloud (camera optical frame) seen at now(); noise from (seed, frame).
  void render(std::uint64_t frame, pcl::PointCloud<pcl::PointXYZ>& cloud) const;

  double now() const { return t_; }
  Eigen::Isometry3d world_from_base() const;
  Eigen::Isometry3d world_from_camera() const;
  // The unicycle's point and heading (no sway), its actual speeds.
  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  double speed() const { return v_; }
  double turn_rate() const { return w_; }
  double distance_walked() const { return distance_; }
  std::int64_t contacts() const { return contacts_; }
  // Horizontal distance from (x, y) to the nearest obstacle's footprint at time t (walls,
  // furniture, pillar, the person); negative inside one.
  double clearance(double x, double y, double t) const;
  Eigen::Vector2d person_at(double t) const;
  const G1RoomConfig& config() const { return config_; }

 private:
  void step(double h, const VelocityCommand& command);
  void emit_due(G1RoomStreams& out);
  ImuSample imu_sample() const;
  OdometrySample truth_sample() const;

  G1RoomConfig config_;
  PixelRays rays_;
  std::vector<RoomBox> obstacles_;  // the boxes a walking robot can hit
  bool started_ = false;
  double t_ = 0.0;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0, v_ = 0.0, w_ = 0.0;
  double accel_ = 0.0;       // dv/dt of the last step
  double amplitude_ = 0.0;   // 0 standing .. 1 walking: scales the sway
  double amplitude_rate_ = 0.0;
  bool blocked_ = false;
  double distance_ = 0.0;
  std::int64_t contacts_ = 0;
  double odom_x_ = 0.0, odom_y_ = 0.0, odom_yaw_ = 0.0;
  std::int64_t imu_n_ = 0, odom_n_ = 0, visual_n_ = 0;
  double last_tick_;
  struct PendingVisual {
    OdometrySample sample;
    bool outlier;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  std::deque<PendingVisual, Eigen::aligned_allocator<PendingVisual>> pending_visual_;
};

}  // namespace plexus::sources
