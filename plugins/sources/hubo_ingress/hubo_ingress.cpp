// hubo_ingress.cpp — the ingress scene: the vehicle's parts and the obstacles as primitives,
// the robot's unicycle walk with its sway and contacts, the two head cameras' ray cast with
// registered depth and procedurally textured colour (hubo_ingress.hpp).
#include "hubo_ingress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plexus/camera_mount.hpp"

namespace plexus::sources {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxStep = 2e-3;         // s: the integration step
constexpr double kContactRelease = 0.01;  // m
constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double unit_hash(std::uint64_t a, std::uint64_t b, std::int64_t i, std::int64_t j) {
  const std::uint64_t key =
      splitmix64(a ^ splitmix64(b * 0x9E3779B97F4A7C15ULL ^
                                splitmix64(static_cast<std::uint64_t>(i) * 0x100000001b3ULL ^
                                           static_cast<std::uint64_t>(j))));
  return static_cast<double>(key >> 11) * 0x1.0p-53;
}

// Distance from (x, y) to the footprint of a box of half sizes (hx, hy) centred at the
// origin, negative inside.
double rect_distance(double x, double y, double hx, double hy) {
  const double dx = std::abs(x) - hx, dy = std::abs(y) - hy;
  if (dx <= 0.0 && dy <= 0.0) return std::max(dx, dy);
  return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
}

Eigen::Isometry3d planar(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

}  // namespace

HuboIngressConfig::HuboIngressConfig()
    : camera(hubo_camera(320, 240, 60.0 * kPi / 180.0, 45.0 * kPi / 180.0)) {
  depth.max_range = 6.0;
}

PinholeCamera hubo_camera(int width, int height, double hfov, double vfov) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = 0.5 * width / std::tan(0.5 * hfov);
  camera.fy = 0.5 * height / std::tan(0.5 * vfov);
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  return camera;
}

HuboIngress::HuboIngress(const HuboIngressConfig& config)
    : config_(config), rays_(config.camera) {
  x_ = config.start_x;
  y_ = config.start_y;
  yaw_ = config.start_yaw;
  build_scene();
}

void HuboIngress::build_scene() {
  const double h = config_.floor_height;
  const Eigen::Isometry3d vehicle = world_from_vehicle();
  const auto box = [&](double x0, double x1, double y0, double y1, double z0, double z1,
                       const Eigen::Vector3d& bgr) {
    Primitive p;
    p.world_from_local =
        vehicle * Eigen::Translation3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
    p.half = Eigen::Vector3d(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * (z1 - z0));
    p.color = bgr;
    primitives_.push_back(p);
  };
  const Eigen::Vector3d body(0.85, 0.9, 0.92), dark(0.35, 0.3, 0.3), floor_mat(0.45, 0.5, 0.55);
  const Eigen::Vector3d seat(0.25, 0.3, 0.6), metal(0.7, 0.7, 0.7);
  const double L = kHalfLength, W = kHalfWidth;
  // Chassis up to the floor (its top between seat and dashboard is the floor rectangle).
  box(-L, L, -W, W, std::min(0.12, h - 0.03), h, floor_mat);
  box(-0.75, kFloorX0, -W + 0.02, W - 0.02, h, 0.62, seat);   // seat base
  box(-0.85, -0.75, -W + 0.02, W - 0.02, 0.62, 1.1, seat);    // seat back
  box(-L, -0.85, -W, W, h, 0.75, body);                       // rear deck
  box(kFloorX1, 0.7, -W, W, h, 0.95, dark);                   // dashboard
  box(0.7, L, -W, W, h, 0.75, body);                          // hood
  box(0.38, 0.46, 0.12, 0.22, h, h + 0.12, metal);            // accelerator pedal
  box(0.38, 0.46, 0.28, 0.38, h, h + 0.12, metal);            // brake pedal
  box(-1.0, 0.8, -W - 0.05, W + 0.05, 1.85, 1.9, body);       // roof
  for (const double side : {-1.0, 1.0}) {
    for (const auto& [x, z0] : {std::pair<double, double>{0.65, 0.95}, {-0.95, 0.75}}) {
      Primitive p;
      p.capsule = true;
      p.a = vehicle * Eigen::Vector3d(x, side * (W - 0.05), z0);
      p.b = vehicle * Eigen::Vector3d(x, side * (W - 0.05), 1.85);
      p.radius = 0.025;
      p.color = metal;
      primitives_.push_back(p);
    }
  }
  int k = 0;
  for (const GroundBox& o : config_.obstacles) {
    Primitive p;
    p.world_from_local = planar(o.x, o.y, 0.5 * o.height, o.yaw);
    p.half = Eigen::Vector3d(0.5 * o.length, 0.5 * o.width, 0.5 * o.height);
    const double hue = unit_hash(config_.depth.seed, 77, k++, 0);
    p.color = Eigen::Vector3d(0.3 + 0.6 * hue, 0.5, 0.9 - 0.6 * hue);
    primitives_.push_back(p);
  }
}

Eigen::Isometry3d HuboIngress::world_from_vehicle() const {
  return planar(config_.vehicle_x, config_.vehicle_y, 0.0, config_.vehicle_yaw);
}

std::array<Eigen::Vector2d, 4> HuboIngress::floor_corners() const {
  const Eigen::Isometry3d v = world_from_vehicle();
  const auto at = [&](double x, double y) {
    return Eigen::Vector2d((v * Eigen::Vector3d(x, y, 0.0)).head<2>());
  };
  return {at(kFloorX0, -kHalfWidth), at(kFloorX1, -kHalfWidth), at(kFloorX1, kHalfWidth),
          at(kFloorX0, kHalfWidth)};
}

Eigen::Isometry3d HuboIngress::entry_pose() const {
  const double mid = 0.5 * (kFloorX0 + kFloorX1);
  return world_from_vehicle() *
         planar(mid, -kHalfWidth - config_.standoff, 0.0, 0.5 * kPi);
}

EntryError HuboIngress::entry_error() const {
  const Eigen::Isometry3d entry = entry_pose();
  const Eigen::Vector3d local = entry.inverse() * Eigen::Vector3d(x_, y_, 0.0);
  const Eigen::Matrix3d r = entry.linear();
  EntryError e;
  e.dx = local.x();
  e.dy = local.y();
  e.dtheta = wrap(yaw_ - std::atan2(r(1, 0), r(0, 0)));
  e.in_zone = std::abs(e.dx) <= config_.zone_x && std::abs(e.dy) <= config_.zone_y &&
              std::abs(e.dtheta) <= config_.zone_theta;
  return e;
}

double HuboIngress::clearance(double x, double y) const {
  const auto local = [&](const Eigen::Isometry3d& frame) {
    return Eigen::Vector3d(frame.inverse() * Eigen::Vector3d(x, y, 0.0));
  };
  const Eigen::Vector3d v = local(world_from_vehicle());
  double nearest = rect_distance(v.x(), v.y(), kHalfLength, kHalfWidth);
  for (const GroundBox& o : config_.obstacles) {
    const Eigen::Vector3d p = local(planar(o.x, o.y, 0.0, o.yaw));
    nearest = std::min(nearest, rect_distance(p.x(), p.y(), 0.5 * o.length, 0.5 * o.width));
  }
  return nearest;
}

void HuboIngress::advance(double dt, const Eigen::Vector2d& command) {
  advance(dt, command.x(), 0.0, command.y());
}

void HuboIngress::advance(double dt, double body_vx, double body_vy, double body_w) {
  const HuboIngressConfig& c = config_;
  const double vx = std::clamp(body_vx, -c.max_linear_speed, c.max_linear_speed);
  const double vy = std::clamp(body_vy, -c.max_linear_speed, c.max_linear_speed);
  const double w = std::clamp(body_w, -c.max_angular_speed, c.max_angular_speed);
  const double walking =
      (std::abs(vx) > 1e-3 || std::abs(vy) > 1e-3 || std::abs(w) > 1e-3) ? 1.0 : 0.0;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / kMaxStep - 1e-9)));
  const double h = dt / steps;
  for (int i = 0; i < steps && dt > 0.0; ++i) {
    // The exact motion over h at a constant body velocity: the integral of R(yaw(s)) (vx, vy).
    double nx, ny;
    if (std::abs(w) > 1e-12) {
      const double ds = std::sin(yaw_ + w * h) - std::sin(yaw_);
      const double dc = std::cos(yaw_ + w * h) - std::cos(yaw_);
      nx = x_ + (vx * ds + vy * dc) / w;
      ny = y_ + (vy * ds - vx * dc) / w;
    } else {
      nx = x_ + h * (vx * std::cos(yaw_) - vy * std::sin(yaw_));
      ny = y_ + h * (vx * std::sin(yaw_) + vy * std::cos(yaw_));
    }
    const double here = clearance(x_, y_), there = clearance(nx, ny);
    bool contact;
    if (there < c.robot_radius && there <= here) {
      contact = true;
    } else {
      distance_ += std::hypot(nx - x_, ny - y_);
      x_ = nx;
      y_ = ny;
      contact = there < c.robot_radius + (blocked_ ? kContactRelease : 0.0);
    }
    if (contact && !blocked_) ++contacts_;
    blocked_ = contact;
    yaw_ = wrap(yaw_ + w * h);
    amplitude_ += (walking - amplitude_) * (1.0 - std::exp(-h / c.sway_ramp));
  }
  t_ += dt;
}

Eigen::Isometry3d HuboIngress::world_from_base() const {
  const double s = std::sin(2.0 * kPi * config_.sway_frequency * t_);
  const double co = std::cos(2.0 * kPi * config_.sway_frequency * t_);
  const double lateral = config_.sway_lateral * amplitude_ * s;
  const double pitch = config_.sway_pitch * amplitude_ * co;
  Eigen::Isometry3d pose = planar(x_ - std::sin(yaw_) * lateral, y_ + std::cos(yaw_) * lateral,
                                  0.0, yaw_);
  pose.rotate(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return pose;
}

Eigen::Isometry3d HuboIngress::world_from_head() const {
  return world_from_base() * Eigen::Translation3d(0.0, 0.0, config_.head_height);
}

Eigen::Isometry3d HuboIngress::head_from_camera(int index) const {
  const double sign = index == 0 ? -1.0 : 1.0;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 0.0, -sign * config_.camera_offset);
  mount.linear() =
      Eigen::AngleAxisd(config_.head_pitch + sign * 0.5 * config_.pitch_difference,
                        Eigen::Vector3d::UnitY())
          .toRotationMatrix();
  return mount;
}

Eigen::Isometry3d HuboIngress::world_from_optical(int index) const {
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() = plexus::camera_mount({0, 0, 0}, {0, 0, 0}).linear();
  return world_from_head() * head_from_camera(index) * optical;
}

Eigen::Vector3d HuboIngress::shade(int surface, const Eigen::Vector3d& hit) const {
  // Texture coordinates (s, t) on the surface and its normal n, world.
  double s, t;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d base(0.35, 0.5, 0.45);  // the ground: grey-green asphalt
  int face = 0;
  if (surface == 0) {
    s = hit.x();
    t = hit.y();
  } else {
    const Primitive& p = primitives_[static_cast<std::size_t>(surface - 1)];
    base = p.color;
    if (p.capsule) {
      const Eigen::Vector3d axis = (p.b - p.a).normalized();
      const Eigen::Vector3d r = hit - p.a;
      const double along = std::clamp(r.dot(axis), 0.0, (p.b - p.a).norm());
      n = (r - along * axis).normalized();
      s = std::atan2(n.y(), n.x()) * p.radius;
      t = along;
    } else {
      const Eigen::Vector3d l = p.world_from_local.inverse() * hit;
      int k = 0;
      double best = -1.0;
      for (int i = 0; i < 3; ++i) {
        const double q = std::abs(l[i]) / p.half[i];
        if (q > best) {
          best = q;
          k = i;
        }
      }
      Eigen::Vector3d nl = Eigen::Vector3d::Zero();
      nl[k] = l[k] < 0.0 ? -1.0 : 1.0;
      n = p.world_from_local.linear() * nl;
      face = 2 * k + (l[k] < 0.0 ? 1 : 0);
      s = l[(k + 1) % 3] + p.half[(k + 1) % 3];
      t = l[(k + 2) % 3] + p.half[(k + 2) % 3];
    }
  }
  const std::uint64_t key = static_cast<std::uint64_t>(surface * 8 + face);
  const double coarse = config_.texture_cell, fine = coarse / 3.0;
  const double a = unit_hash(config_.depth.seed, key, static_cast<std::int64_t>(std::floor(s / coarse)),
                             static_cast<std::int64_t>(std::floor(t / coarse)));
  const double b = unit_hash(config_.depth.seed, key + 1000003,
                             static_cast<std::int64_t>(std::floor(s / fine)),
                             static_cast<std::int64_t>(std::floor(t / fine)));
  const double brightness = 0.3 + 0.45 * a + 0.25 * b;
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
  const double lambert = 0.6 + 0.4 * std::max(0.0, n.dot(light));
  return 255.0 * brightness * lambert * base;
}

void HuboIngress::render(int index, std::uint64_t frame, HuboCameraFrame& out) const {
  const Eigen::Isometry3d camera = world_from_optical(index);
  const Eigen::Matrix3d r = camera.linear();
  const Eigen::Vector3d o = camera.translation();
  struct Local {
    Eigen::Matrix3d local_from_world;
    Eigen::Vector3d origin;
  };
  std::vector<Local> locals;
  for (const Primitive& p : primitives_) {
    const Eigen::Matrix3d rt = p.world_from_local.linear().transpose();
    locals.push_back({rt, rt * (o - p.world_from_local.translation())});
  }
  const int width = rays_.width(), height = rays_.height();
  std::vector<double> depth(rays_.pixels(), kNoHit);
  out.surface.assign(rays_.pixels(), -1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d d = r * rays_.direction(u, v);
      double best = d.z() < -1e-12 ? -o.z() / d.z() : kNoHit;
      int which = best < kNoHit ? 0 : -1;
      for (std::size_t i = 0; i < primitives_.size(); ++i) {
        const Primitive& p = primitives_[i];
        const double s =
            p.capsule ? intersect_capsule(o, d, p.a, p.b, p.radius)
                      : intersect_box(locals[i].origin, locals[i].local_from_world * d, p.half);
        if (s < best) {
          best = s;
          which = static_cast<int>(i) + 1;
        }
      }
      const std::size_t k = static_cast<std::size_t>(v) * width + u;
      depth[k] = best;
      out.surface[k] = which;
    }
  }
  DepthModel model = config_.depth;
  model.seed = splitmix64(config_.depth.seed * 2 + static_cast<std::uint64_t>(index));
  std::vector<std::uint32_t> labels;
  depth_to_points(rays_, depth, model, frame, out.cloud, labels);

  out.depth.create(height, width, CV_16UC1);
  out.color.create(height, width, CV_8UC3);
  const std::uint64_t noise_key = splitmix64(model.seed ^ splitmix64(frame + 0x51ED));
  for (int v = 0; v < height; ++v) {
    auto* drow = out.depth.ptr<std::uint16_t>(v);
    auto* crow = out.color.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * width + u;
      const float z = out.cloud.points[k].z;
      drow[u] = std::isfinite(z) ? static_cast<std::uint16_t>(std::lround(z * 1000.0)) : 0;
      const Eigen::Vector3d bgr =
          out.surface[k] >= 0 ? shade(out.surface[k], o + depth[k] * (r * rays_.direction(u, v)))
                              : Eigen::Vector3d(235.0, 206.0, 170.0);  // the sky
      for (int ch = 0; ch < 3; ++ch) {
        const double noise =
            config_.color_noise *
            standard_normal(splitmix64(noise_key + k * 3 + static_cast<std::uint64_t>(ch)));
        crow[u][ch] = static_cast<unsigned char>(std::clamp(std::lround(bgr[ch] + noise), 0L, 255L));
      }
    }
  }
}

}  // namespace plexus::sources
