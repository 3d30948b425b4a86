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

// std::lround's result (halves away from zero) without the library call: the truncation is
// exact, and so is x minus it (|x| < 2^52 here: colour levels and millimetres).
long round_half_away(double x) {
  const long t = static_cast<long>(x);
  const double rest = x - static_cast<double>(t);
  return t + (rest >= 0.5 ? 1 : 0) - (rest <= -0.5 ? 1 : 0);
}

// static_cast<std::int64_t>(std::floor(x)) without the library call (exact for |x| < 2^63).
std::int64_t floor_to_int(double x) {
  const auto t = static_cast<std::int64_t>(x);
  return t - (static_cast<double>(t) > x ? 1 : 0);
}

// The ray cast's tiles: each ray tests the primitives whose image bounds meet its tile.
constexpr int kTile = 16;
// m: a corner this close to the camera's plane or behind it makes the bounds the whole image;
// the bounds' depths are widened by kDepthMargin against rounding (hits are 1e-15-accurate).
constexpr double kFront = 1e-3;
constexpr double kDepthMargin = 1e-6;

Eigen::Isometry3d planar(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// Where a hit lies in a surface's texture: coordinates (s, t) on its face, the face (boxes:
// 2·axis + 1 on the negative side), the normal n (world) and the base colour (BGR).
struct TexturePoint {
  double s = 0.0, t = 0.0;
  int face = 0;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d base = Eigen::Vector3d(0.35, 0.5, 0.45);  // the ground: grey-green asphalt
};

TexturePoint ground_point(const Eigen::Vector3d& hit) {
  TexturePoint point;
  point.s = hit.x();
  point.t = hit.y();
  return point;
}

// A primitive's: a box's through its inverse pose, a capsule's through its unit axis and length.
TexturePoint texture_point(const HuboIngress::Primitive& p, const Eigen::Vector3d& hit,
                           const Eigen::Isometry3d& local_from_world, const Eigen::Vector3d& axis,
                           double length) {
  TexturePoint point;
  point.base = p.color;
  if (p.capsule) {
    const Eigen::Vector3d r = hit - p.a;
    const double along = std::clamp(r.dot(axis), 0.0, length);
    point.n = (r - along * axis).normalized();
    point.s = std::atan2(point.n.y(), point.n.x()) * p.radius;
    point.t = along;
    return point;
  }
  const Eigen::Vector3d l = local_from_world * hit;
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
  point.n = p.world_from_local.linear() * nl;
  point.face = 2 * k + (l[k] < 0.0 ? 1 : 0);
  point.s = l[(k + 1) % 3] + p.half[(k + 1) % 3];
  point.t = l[(k + 2) % 3] + p.half[(k + 2) % 3];
  return point;
}

// The colour (BGR, 0-255) of a texture point whose coarse and fine cells drew a and b: their
// brightness times Lambert shading from a fixed light.
const Eigen::Vector3d kLight = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
Eigen::Vector3d lit(const TexturePoint& point, double a, double b) {
  const double brightness = 0.3 + 0.45 * a + 0.25 * b;
  const double lambert = 0.6 + 0.4 * std::max(0.0, point.n.dot(kLight));
  return 255.0 * brightness * lambert * point.base;
}

// A ray's nearest hit so far: its parameter (the optical z) and surface (-1 none, 0 the ground,
// i + 1 primitive i).
struct Hit {
  double s = kNoHit;
  int surface = -1;
};

Hit ground_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit hit;
  hit.s = d.z() < -1e-12 ? -o.z() / d.z() : kNoHit;
  hit.surface = hit.s < kNoHit ? 0 : -1;
  return hit;
}

// The camera's centre and rotation in a box's frame, per camera frame.
struct BoxRay {
  Eigen::Matrix3d local_from_world;
  Eigen::Vector3d origin;
};

BoxRay box_ray(const HuboIngress::Primitive& p, const Eigen::Vector3d& o) {
  const Eigen::Matrix3d rt = p.world_from_local.linear().transpose();
  return {rt, rt * (o - p.world_from_local.translation())};
}

// Primitive i's hit by o + s·d replaces `hit` only when strictly nearer: the first of equally
// near hits in the scene's order wins.
void keep_nearer(const HuboIngress::Primitive& p, std::size_t i, const BoxRay& box,
                 const Eigen::Vector3d& o, const Eigen::Vector3d& d, Hit& hit) {
  const double s = p.capsule ? intersect_capsule(o, d, p.a, p.b, p.radius)
                             : intersect_box(box.origin, box.local_from_world * d, p.half);
  if (s < hit.s) {
    hit.s = s;
    hit.surface = static_cast<int>(i) + 1;
  }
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
  for (const Primitive& p : primitives_) {
    ShadingFrame f;
    std::array<Eigen::Vector3d, 8> corners;
    if (p.capsule) {
      f.axis = (p.b - p.a).normalized();
      f.length = (p.b - p.a).norm();
      const Eigen::Vector3d lo = p.a.cwiseMin(p.b).array() - p.radius;
      const Eigen::Vector3d hi = p.a.cwiseMax(p.b).array() + p.radius;
      for (int c = 0; c < 8; ++c)
        corners[c] = Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                     c & 4 ? hi.z() : lo.z());
    } else {
      f.local_from_world = p.world_from_local.inverse();
      for (int c = 0; c < 8; ++c)
        corners[c] = p.world_from_local * Eigen::Vector3d(c & 1 ? p.half.x() : -p.half.x(),
                                                          c & 2 ? p.half.y() : -p.half.y(),
                                                          c & 4 ? p.half.z() : -p.half.z());
    }
    shading_.push_back(f);
    corners_.push_back(corners);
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

Eigen::Vector3d HuboIngress::shade_reference(int surface, const Eigen::Vector3d& hit) const {
  TexturePoint point;
  if (surface > 0) {
    const Primitive& p = primitives_[static_cast<std::size_t>(surface - 1)];
    point = p.capsule ? texture_point(p, hit, Eigen::Isometry3d::Identity(),
                                      (p.b - p.a).normalized(), (p.b - p.a).norm())
                      : texture_point(p, hit, p.world_from_local.inverse(),
                                      Eigen::Vector3d::Zero(), 0.0);
  } else {
    point = ground_point(hit);
  }
  const std::uint64_t key = static_cast<std::uint64_t>(surface * 8 + point.face);
  const double coarse = config_.texture_cell, fine = coarse / 3.0;
  const double a = unit_hash(config_.depth.seed, key,
                             static_cast<std::int64_t>(std::floor(point.s / coarse)),
                             static_cast<std::int64_t>(std::floor(point.t / coarse)));
  const double b = unit_hash(config_.depth.seed, key + 1000003,
                             static_cast<std::int64_t>(std::floor(point.s / fine)),
                             static_cast<std::int64_t>(std::floor(point.t / fine)));
  return lit(point, a, b);
}

void HuboIngress::cast_reference(const Eigen::Isometry3d& camera, std::vector<double>& depth,
                                 std::vector<int>& surface) const {
  const Eigen::Matrix3d r = camera.linear();
  const Eigen::Vector3d o = camera.translation();
  std::vector<BoxRay> boxes;
  for (const Primitive& p : primitives_) boxes.push_back(box_ray(p, o));
  const int width = rays_.width(), height = rays_.height();
  depth.assign(rays_.pixels(), kNoHit);
  surface.assign(rays_.pixels(), -1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d d = r * rays_.direction(u, v);
      Hit hit = ground_hit(o, d);
      for (std::size_t i = 0; i < primitives_.size(); ++i)
        keep_nearer(primitives_[i], i, boxes[i], o, d, hit);
      const std::size_t k = static_cast<std::size_t>(v) * width + u;
      depth[k] = hit.s;
      surface[k] = hit.surface;
    }
  }
}

template <bool kReference>
void HuboIngress::develop(int index, std::uint64_t frame, const Eigen::Isometry3d& camera,
                          const std::vector<double>& depth, HuboCameraFrame& out) const {
  const Eigen::Matrix3d r = camera.linear();
  const Eigen::Vector3d o = camera.translation();
  const int width = rays_.width(), height = rays_.height();
  DepthModel model = config_.depth;
  model.seed = splitmix64(config_.depth.seed * 2 + static_cast<std::uint64_t>(index));
  std::vector<std::uint32_t> labels;
  depth_to_points(rays_, depth, model, frame, out.cloud, labels);

  out.depth.create(height, width, CV_16UC1);
  out.color.create(height, width, CV_8UC3);
  const std::uint64_t noise_key = splitmix64(model.seed ^ splitmix64(frame + 0x51ED));
  const auto round = [](double x) {
    if constexpr (kReference) return std::lround(x);
    else return round_half_away(x);
  };
  TextureCells cells;
  for (int v = 0; v < height; ++v) {
    auto* drow = out.depth.ptr<std::uint16_t>(v);
    auto* crow = out.color.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * width + u;
      const float z = out.cloud.points[k].z;
      drow[u] = std::isfinite(z) ? static_cast<std::uint16_t>(round(z * 1000.0)) : 0;
      Eigen::Vector3d bgr(235.0, 206.0, 170.0);  // the sky
      if (out.surface[k] >= 0) {
        const Eigen::Vector3d hit = o + depth[k] * (r * rays_.direction(u, v));
        if constexpr (kReference)
          bgr = shade_reference(out.surface[k], hit);
        else
          bgr = shade(out.surface[k], hit, cells);
      }
      for (int ch = 0; ch < 3; ++ch) {
        const double noise =
            config_.color_noise *
            standard_normal(splitmix64(noise_key + k * 3 + static_cast<std::uint64_t>(ch)));
        crow[u][ch] = static_cast<unsigned char>(std::clamp(round(bgr[ch] + noise), 0L, 255L));
      }
    }
  }
}

void HuboIngress::render_reference(int index, std::uint64_t frame, HuboCameraFrame& out) const {
  const Eigen::Isometry3d camera = world_from_optical(index);
  std::vector<double> depth;
  cast_reference(camera, depth, out.surface);
  develop<true>(index, frame, camera, depth, out);
}

void HuboIngress::render(int index, std::uint64_t frame, HuboCameraFrame& out) const {
  const Eigen::Isometry3d camera = world_from_optical(index);
  std::vector<double> depth;
  cast(camera, depth, out.surface);
  develop<false>(index, frame, camera, depth, out);
}

Eigen::Vector3d HuboIngress::shade(int surface, const Eigen::Vector3d& hit,
                                   TextureCells& cells) const {
  // shade_reference with what depends on the primitive only taken from shading_, the floors
  // inline and the last cells' hashes reused.
  TexturePoint point;
  if (surface > 0) {
    const std::size_t i = static_cast<std::size_t>(surface - 1);
    const ShadingFrame& f = shading_[i];
    point = texture_point(primitives_[i], hit, f.local_from_world, f.axis, f.length);
  } else {
    point = ground_point(hit);
  }
  const std::uint64_t key = static_cast<std::uint64_t>(surface * 8 + point.face);
  const double coarse = config_.texture_cell, fine = coarse / 3.0;
  const auto cell_value = [&](int level, std::uint64_t level_key, double size) {
    const std::int64_t i = floor_to_int(point.s / size), j = floor_to_int(point.t / size);
    if (cells.key[level] != level_key || cells.i[level] != i || cells.j[level] != j) {
      cells.key[level] = level_key;
      cells.i[level] = i;
      cells.j[level] = j;
      cells.value[level] = unit_hash(config_.depth.seed, level_key, i, j);
    }
    return cells.value[level];
  };
  const double a = cell_value(0, key, coarse);
  const double b = cell_value(1, key + 1000003, fine);
  return lit(point, a, b);
}

void HuboIngress::cast(const Eigen::Isometry3d& camera, std::vector<double>& depth,
                       std::vector<int>& surface) const {
  const Eigen::Matrix3d r = camera.linear();
  const Eigen::Vector3d o = camera.translation();
  const Eigen::Isometry3d optical_from_world = camera.inverse();
  const PinholeCamera& cam = rays_.camera();
  const int width = rays_.width(), height = rays_.height();
  // Per primitive: the ray's origin and rotation in the box's frame (render_reference's
  // expressions), the pixel rectangle its bounding box's corners project to, and a lower bound
  // of the ray parameter of any hit (the parameter is the hit's optical z).
  struct Bounds {
    BoxRay box;
    PixelRect rect;
    double nearest = -kInf;
  };
  std::vector<Bounds> bounds(primitives_.size());
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    Bounds& b = bounds[i];
    b.box = box_ray(p, o);
    double z_lo = kInf, z_hi = -kInf, x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
    for (const Eigen::Vector3d& corner : corners_[i]) {
      const Eigen::Vector3d q = optical_from_world * corner;
      z_lo = std::min(z_lo, q.z());
      z_hi = std::max(z_hi, q.z());
      x_lo = std::min(x_lo, q.x() / q.z());
      x_hi = std::max(x_hi, q.x() / q.z());
      y_lo = std::min(y_lo, q.y() / q.z());
      y_hi = std::max(y_hi, q.y() / q.z());
    }
    b.nearest = z_lo - kDepthMargin;
    if (z_hi < -kDepthMargin) {
      b.rect = PixelRect{};  // wholly behind the camera
    } else if (z_lo <= kFront) {
      b.rect = {0, 0, width - 1, height - 1};  // reaches the camera's plane: unbounded outline
    } else {
      // In front, the box's outline is the hull of its corners' projections; a pixel's ray
      // meets it only inside their range. One pixel wider against rounding.
      const auto clamp_to = [](double value, int lo, int hi) {
        return static_cast<int>(
            std::clamp(value, static_cast<double>(lo), static_cast<double>(hi)));
      };
      b.rect.u0 = clamp_to(std::floor(cam.cx + cam.fx * x_lo) - 1.0, 0, width);
      b.rect.u1 = clamp_to(std::ceil(cam.cx + cam.fx * x_hi) + 1.0, -1, width - 1);
      b.rect.v0 = clamp_to(std::floor(cam.cy + cam.fy * y_lo) - 1.0, 0, height);
      b.rect.v1 = clamp_to(std::ceil(cam.cy + cam.fy * y_hi) + 1.0, -1, height - 1);
    }
  }
  depth.assign(rays_.pixels(), kNoHit);
  surface.assign(rays_.pixels(), -1);
  std::vector<std::size_t> candidates;
  candidates.reserve(primitives_.size());
  for (int tv = 0; tv < height; tv += kTile) {
    const int tv1 = std::min(height, tv + kTile) - 1;
    for (int tu = 0; tu < width; tu += kTile) {
      const int tu1 = std::min(width, tu + kTile) - 1;
      // In the scene's order, so that the first of equally near hits wins as in the reference.
      candidates.clear();
      for (std::size_t i = 0; i < bounds.size(); ++i) {
        const PixelRect& rect = bounds[i].rect;
        if (rect.u0 <= tu1 && rect.u1 >= tu && rect.v0 <= tv1 && rect.v1 >= tv)
          candidates.push_back(i);
      }
      for (int v = tv; v <= tv1; ++v) {
        for (int u = tu; u <= tu1; ++u) {
          const Eigen::Vector3d d = r * rays_.direction(u, v);
          Hit hit = ground_hit(o, d);
          for (const std::size_t i : candidates) {
            // No hit of this primitive can be nearer than the hit so far: it would not replace it.
            if (bounds[i].nearest >= hit.s) continue;
            keep_nearer(primitives_[i], i, bounds[i].box, o, d, hit);
          }
          const std::size_t k = static_cast<std::size_t>(v) * width + u;
          depth[k] = hit.s;
          surface[k] = hit.surface;
        }
      }
    }
  }
}

}  // namespace plexus::sources
