// g1_room.cpp — the room, the G1's unicycle walk with its gait sway, the streams and the
// ray-cast camera (g1_room.hpp).
#include "g1_room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plexus/camera_mount.hpp"

namespace plexus::sources {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;       // m/s²
constexpr double kMaxStep = 1e-3;       // s: the integration step
constexpr double kRobotHeight = 1.32;   // m: boxes starting above this cannot be walked into
constexpr double kStampSlack = 1e-9;    // s: a stamp this close to a tick belongs to it
constexpr double kContactRelease = 0.01;  // m
constexpr double kInf = std::numeric_limits<double>::infinity();

// Independent noise streams: the draw (stream, n, axis) is a pure function of the seed.
enum Stream : std::uint64_t { kGyro = 1, kAccel, kVisual, kOutlier };

double normal_draw(std::uint64_t seed, Stream stream, std::int64_t n, int axis) {
  const std::uint64_t key = splitmix64(seed ^ splitmix64(stream * 0x100000001b3ULL +
                                                         static_cast<std::uint64_t>(n) * 8 +
                                                         static_cast<std::uint64_t>(axis)));
  return standard_normal(key);
}

double uniform_draw(std::uint64_t seed, Stream stream, std::int64_t n, int axis) {
  const std::uint64_t key = splitmix64(seed ^ splitmix64(stream * 0x100000001b3ULL +
                                                         static_cast<std::uint64_t>(n) * 8 +
                                                         static_cast<std::uint64_t>(axis)));
  return static_cast<double>(key >> 11) * 0x1.0p-53;
}

double clamp_abs(double value, double limit) { return std::clamp(value, -limit, limit); }

// Distance from (x, y) to a box's footprint, negative inside.
double box_distance(const RoomBox& box, double x, double y) {
  const double dx = std::abs(x - box.centre.x()) - box.half.x();
  const double dy = std::abs(y - box.centre.y()) - box.half.y();
  if (dx <= 0.0 && dy <= 0.0) return std::max(dx, dy);
  return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
}

struct Sway {
  double lateral, roll, yaw;                 // m, rad, rad
  double lateral_rate, roll_rate, yaw_rate;  // m/s, rad/s, rad/s
  double lateral_accel;                      // m/s², without the amplitude's change
};

}  // namespace

void G1RoomStreams::clear() {
  imu.samples.clear();
  odometry.samples.clear();
  visual.samples.clear();
  truth.samples.clear();
  visual_dropped = visual_outliers = 0;
}

PinholeCamera camera_from_fov(int width, int height, double hfov, double vfov) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = 0.5 * width / std::tan(0.5 * hfov);
  camera.fy = 0.5 * height / std::tan(0.5 * vfov);
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  return camera;
}

const std::vector<RoomBox>& room_boxes() {
  static const std::vector<RoomBox> boxes = {
      {"wall_south", {3.0, -1.05, 1.25}, {4.1, 0.05, 1.25}},
      {"wall_north", {3.0, 5.05, 1.25}, {4.1, 0.05, 1.25}},
      {"wall_west", {-1.05, 2.0, 1.25}, {0.05, 3.1, 1.25}},
      {"wall_east", {7.05, 2.0, 1.25}, {0.05, 3.1, 1.25}},
      {"inner_wall_south", {5.0, 1.25, 1.25}, {0.05, 2.25, 1.25}},
      {"inner_wall_north", {5.0, 4.75, 1.25}, {0.05, 0.25, 1.25}},
      {"door_lintel", {5.0, 4.0, 2.25}, {0.05, 0.5, 0.25}},
      {"table_1", {1.5, 3.2, 0.375}, {0.8, 0.4, 0.375}},
      {"table_2", {2.5, -0.6, 0.375}, {0.6, 0.35, 0.375}},
      {"cabinet_1", {3.0, 4.75, 1.0}, {0.5, 0.25, 1.0}},
      {"cabinet_2", {6.75, 2.0, 0.9}, {0.25, 0.6, 0.9}},
  };
  return boxes;
}

G1Room::G1Room(const G1RoomConfig& config)
    : config_(config), rays_(config.camera), last_tick_(-kInf) {
  x_ = config.start_x;
  y_ = config.start_y;
  yaw_ = config.start_yaw;
  for (const RoomBox& box : room_boxes())
    if (box.centre.z() - box.half.z() < kRobotHeight) obstacles_.push_back(box);
}

Eigen::Vector2d G1Room::person_at(double t) const {
  const RoomPerson person;
  const double length = (person.b - person.a).norm();
  if (config_.person_speed <= 0.0 || length <= 0.0) return person.a;
  const double s = std::fmod(config_.person_speed * t, 2.0 * length);
  const double along = s < length ? s : 2.0 * length - s;
  return person.a + (person.b - person.a) * (along / length);
}

double G1Room::clearance(double x, double y, double t) const {
  double nearest = kInf;
  for (const RoomBox& box : obstacles_) nearest = std::min(nearest, box_distance(box, x, y));
  const RoomPillar pillar;
  nearest = std::min(nearest, (Eigen::Vector2d(x, y) - pillar.centre).norm() - pillar.radius);
  const RoomPerson person;
  nearest = std::min(nearest, (Eigen::Vector2d(x, y) - person_at(t)).norm() - person.radius);
  return nearest;
}

namespace {

Sway sway_of(const G1RoomConfig& c, double t, double amplitude, double amplitude_rate) {
  const double omega = 2.0 * kPi * c.sway_frequency;
  const double s = std::sin(omega * t), co = std::cos(omega * t);
  Sway w;
  w.lateral = c.sway_lateral * amplitude * s;
  w.roll = c.sway_roll * amplitude * s;
  w.yaw = c.sway_yaw * amplitude * co;
  w.lateral_rate = c.sway_lateral * (amplitude_rate * s + amplitude * omega * co);
  w.roll_rate = c.sway_roll * (amplitude_rate * s + amplitude * omega * co);
  w.yaw_rate = c.sway_yaw * (amplitude_rate * co - amplitude * omega * s);
  w.lateral_accel = -c.sway_lateral * amplitude * omega * omega * s;
  return w;
}

}  // namespace

Eigen::Isometry3d G1Room::world_from_base() const {
  const Sway s = sway_of(config_, t_, amplitude_, amplitude_rate_);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x_ - std::sin(yaw_) * s.lateral,
                                       y_ + std::cos(yaw_) * s.lateral, 0.0);
  pose.linear() = (Eigen::AngleAxisd(yaw_ + s.yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(s.roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

Eigen::Isometry3d G1Room::world_from_camera() const {
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.translation() = Eigen::Vector3d(0.0, 0.0, config_.camera_height);
  base_from_camera.linear() =
      Eigen::AngleAxisd(config_.camera_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      plexus::camera_mount({0, 0, 0}, {0, 0, 0}).linear();
  return world_from_base() * base_from_camera;
}

void G1Room::step(double h, const VelocityCommand& command) {
  const G1RoomConfig& c = config_;
  const double v_target = clamp_abs(command.linear, c.max_linear_speed);
  const double w_target = clamp_abs(command.angular, c.max_angular_speed);
  accel_ = clamp_abs((v_target - v_) / c.velocity_lag, c.max_linear_accel);
  const double alpha = clamp_abs((w_target - w_) / c.velocity_lag, c.max_angular_accel);
  v_ += accel_ * h;
  w_ += alpha * h;
  const double amplitude_target = std::min(1.0, std::abs(v_) / 0.1 + std::abs(w_) / 0.5);
  amplitude_rate_ = (amplitude_target - amplitude_) / c.velocity_lag;
  amplitude_ += amplitude_rate_ * h;

  const double t_next = t_ + h;
  const double heading = yaw_ + 0.5 * w_ * h;
  const double nx = x_ + v_ * h * std::cos(heading);
  const double ny = y_ + v_ * h * std::sin(heading);
  const double here = clearance(x_, y_, t_next);
  const double there = clearance(nx, ny, t_next);
  double ds = 0.0;
  bool contact = false;
  if (there < c.robot_radius && there <= here) {
    contact = true;
    v_ = 0.0;
    accel_ = 0.0;
  } else {
    ds = v_ * h;
    x_ = nx;
    y_ = ny;
    distance_ += std::abs(ds);
    // A contact lasts until the robot has moved kContactRelease away (it creeps up to the
    // obstacle after the refused step).
    contact = there < c.robot_radius + (blocked_ ? kContactRelease : 0.0);
  }
  if (contact && !blocked_) ++contacts_;
  blocked_ = contact;
  yaw_ += w_ * h;

  const double odom_rate = w_ + c.odom_yaw_rate_bias;
  const double odom_heading = odom_yaw_ + 0.5 * odom_rate * h;
  odom_x_ += (1.0 + c.odom_scale_error) * ds * std::cos(odom_heading);
  odom_y_ += (1.0 + c.odom_scale_error) * ds * std::sin(odom_heading);
  odom_yaw_ += odom_rate * h;
  t_ = t_next;
}

ImuSample G1Room::imu_sample() const {
  const G1RoomConfig& c = config_;
  const Sway s = sway_of(c, t_, amplitude_, amplitude_rate_);
  const Eigen::Isometry3d base = world_from_base();
  const double yaw_rate = w_ + s.yaw_rate;
  const std::int64_t n = imu_n_;
  ImuSample sample;
  sample.stamp = static_cast<double>(n) / c.imu_rate;
  sample.angular_velocity = Eigen::Vector3d(s.roll_rate, yaw_rate * std::sin(s.roll),
                                            yaw_rate * std::cos(s.roll));
  const Eigen::Vector3d accel_world =
      Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) *
      Eigen::Vector3d(accel_, v_ * w_ + s.lateral_accel, 0.0);
  sample.linear_acceleration =
      base.linear().transpose() * (accel_world + Eigen::Vector3d(0.0, 0.0, kGravity));
  for (int axis = 0; axis < 3; ++axis) {
    sample.angular_velocity[axis] += c.gyro_noise * normal_draw(c.depth.seed, kGyro, n, axis);
    sample.linear_acceleration[axis] +=
        c.accel_noise * normal_draw(c.depth.seed, kAccel, n, axis);
  }
  sample.angular_velocity.z() += c.gyro_bias_z;
  return sample;
}

OdometrySample G1Room::truth_sample() const {
  OdometrySample sample;
  sample.stamp = t_;
  sample.pose = world_from_base();
  sample.has_twist = true;
  sample.linear = Eigen::Vector3d(v_, 0.0, 0.0);
  sample.angular = Eigen::Vector3d(0.0, 0.0, w_);
  return sample;
}

void G1Room::emit_due(G1RoomStreams& out) {
  const G1RoomConfig& c = config_;
  const double due = t_ + kStampSlack;
  while (static_cast<double>(imu_n_) / c.imu_rate <= due) {
    out.imu.samples.push_back(imu_sample());
    ++imu_n_;
  }
  while (static_cast<double>(odom_n_) / c.odom_rate <= due) {
    OdometrySample sample;
    sample.stamp = static_cast<double>(odom_n_) / c.odom_rate;
    sample.pose = Eigen::Translation3d(odom_x_, odom_y_, 0.0) *
                  Eigen::AngleAxisd(odom_yaw_, Eigen::Vector3d::UnitZ());
    sample.has_twist = true;
    sample.linear = Eigen::Vector3d((1.0 + c.odom_scale_error) * v_, 0.0, 0.0);
    sample.angular = Eigen::Vector3d(0.0, 0.0, w_ + c.odom_yaw_rate_bias);
    out.odometry.samples.push_back(sample);
    ++odom_n_;
  }
  while (static_cast<double>(visual_n_) / c.visual_rate <= due) {
    const std::int64_t n = visual_n_++;
    const double stamp = static_cast<double>(n) / c.visual_rate;
    const double period = c.visual_dropout_period, gap = c.visual_dropout_duration;
    if (period > 0.0 && gap > 0.0 && std::fmod(stamp, period) >= period - gap) {
      ++out.visual_dropped;
      continue;
    }
    const std::uint64_t seed = c.depth.seed;
    bool outlier = false;
    OdometrySample sample;
    sample.stamp = stamp;
    const Eigen::Isometry3d truth = world_from_base();
    Eigen::Vector3d dp, dr;
    for (int axis = 0; axis < 3; ++axis) {
      dp[axis] = c.visual_position_noise * normal_draw(seed, kVisual, n, axis);
      dr[axis] = c.visual_angle_noise * normal_draw(seed, kVisual, n, axis + 3);
    }
    if (uniform_draw(seed, kOutlier, n, 0) < c.visual_outlier_rate) {
      const double angle = 2.0 * kPi * uniform_draw(seed, kOutlier, n, 1);
      dp += c.visual_outlier_jump * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      outlier = true;
    }
    sample.pose.translation() = truth.translation() + dp;
    const double angle = dr.norm();
    const Eigen::Matrix3d delta =
        angle > 0.0 ? Eigen::AngleAxisd(angle, dr / angle).toRotationMatrix()
                    : Eigen::Matrix3d::Identity();
    sample.pose.linear() = delta * truth.linear();
    const double pos2 = c.visual_position_noise * c.visual_position_noise;
    const double ang2 = c.visual_angle_noise * c.visual_angle_noise;
    sample.pose_covariance.diagonal() << pos2, pos2, pos2, ang2, ang2, ang2;
    pending_visual_.push_back({sample, outlier});
  }
}

void G1Room::advance(double t, const VelocityCommand& command, G1RoomStreams& out) {
  const G1RoomConfig& c = config_;
  if (!started_) {
    started_ = true;
    t_ = 0.0;
    emit_due(out);
  }
  while (t_ < t) {
    const double next =
        std::min({t, static_cast<double>(imu_n_) / c.imu_rate,
                  static_cast<double>(odom_n_) / c.odom_rate,
                  static_cast<double>(visual_n_) / c.visual_rate});
    const double span = next - t_;
    const int steps = std::max(1, static_cast<int>(std::ceil(span / kMaxStep - 1e-9)));
    for (int i = 0; i < steps; ++i) step(span / steps, command);
    t_ = next;
    emit_due(out);
  }
  while (!pending_visual_.empty() &&
         pending_visual_.front().sample.stamp + c.visual_latency <= t + kStampSlack) {
    out.visual.samples.push_back(pending_visual_.front().sample);
    if (pending_visual_.front().outlier) ++out.visual_outliers;
    pending_visual_.pop_front();
  }
  out.truth.samples.push_back(truth_sample());
  for (auto* batch : {&out.odometry, &out.visual, &out.truth}) {
    batch->from = last_tick_;
    batch->to = t;
    batch->child_frame_id = "base";
  }
  out.imu.from = last_tick_;
  out.imu.to = t;
  out.imu.frame_id = "imu";
  out.odometry.frame_id = "odom";
  out.visual.frame_id = "world";
  out.truth.frame_id = "world";
  last_tick_ = t;
}

void G1Room::render(std::uint64_t frame, pcl::PointCloud<pcl::PointXYZ>& cloud) const {
  const Eigen::Isometry3d camera = world_from_camera();
  const Eigen::Matrix3d r = camera.linear();
  const Eigen::Vector3d o = camera.translation();
  const RoomPillar pillar;
  const RoomPerson person;
  const Eigen::Vector2d p = person_at(t_);
  const Eigen::Vector3d head(p.x(), p.y(), person.height - person.radius);
  const Eigen::Vector3d foot(p.x(), p.y(), person.radius);
  const Eigen::Vector3d pillar_origin =
      o - Eigen::Vector3d(pillar.centre.x(), pillar.centre.y(), 0.5 * pillar.height);
  const std::vector<RoomBox>& boxes = room_boxes();
  std::vector<Eigen::Vector3d> box_origins;
  for (const RoomBox& box : boxes) box_origins.push_back(o - box.centre);

  std::vector<double> depth(rays_.pixels(), kNoHit);
  for (int v = 0; v < rays_.height(); ++v) {
    for (int u = 0; u < rays_.width(); ++u) {
      const Eigen::Vector3d d = r * rays_.direction(u, v);
      double best = d.z() < -1e-12 ? -o.z() / d.z() : kNoHit;
      for (std::size_t i = 0; i < boxes.size(); ++i)
        best = std::min(best, intersect_box(box_origins[i], d, boxes[i].half));
      best = std::min(best, intersect_cylinder(pillar_origin, d, pillar.radius,
                                               0.5 * pillar.height));
      best = std::min(best, intersect_capsule(o, d, foot, head, person.radius));
      depth[static_cast<std::size_t>(v) * rays_.width() + u] = best;
    }
  }
  std::vector<std::uint32_t> labels;
  depth_to_points(rays_, depth, config_.depth, frame, cloud, labels);
}

}  // namespace plexus::sources
