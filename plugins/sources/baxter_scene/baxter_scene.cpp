// baxter_scene.cpp — Baxter's shapes, motion, ground truth and ray caster (baxter_scene.hpp).
#include "baxter_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "plexus/error.hpp"

namespace plexus::sources {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Baxter's published DH table (data README, baxter_description row): d, a, alpha, theta_offset.
const DhRow kBaxterRows[7] = {
    {0.27035, 0.069, -kPi / 2, 0.0}, {0.0, 0.0, kPi / 2, kPi / 2},
    {0.36435, 0.069, -kPi / 2, 0.0}, {0.0, 0.0, kPi / 2, 0.0},
    {0.37429, 0.010, -kPi / 2, 0.0}, {0.0, 0.0, kPi / 2, 0.0},
    {0.229525, 0.0, 0.0, 0.0}};
const char* const kJointSuffixes[7] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};

// The arm's polyline has 7 segments: the S0 column, the S1 offset, the upper arm, the elbow
// offset, the forearm, the wrist offset, the wrist and hand. Their radii (m), realistic for
// Baxter (shoulder housing ~0.18 m across, upper arm ~0.12, forearm ~0.10, wrist ~0.09).
constexpr int kArmSegments = 7;
constexpr double kSegmentRadius[kArmSegments] = {0.09, 0.09, 0.06, 0.06, 0.05, 0.045, 0.045};
constexpr int kForearm = 4;
// Bulky joints (why a fixed radius around the skeleton fails, seed 001 section 5): spheres
// standing 3.5 cm beyond the upper arm at the elbow and 3.5 cm beyond the wrist link.
constexpr int kElbowSegment = 3;
constexpr double kElbowRadius = 0.095;
constexpr int kWristSegment = 5;
constexpr double kWristRadius = 0.08;

// The working pose (rad, left arm; the right arm mirrors s0, e0, w0, w2) and the motion:
// q_j(t) = pose_j + amplitude_j · sin(2π·cycles_j·t / period + phase_j).
constexpr double kWorkingPose[7] = {-0.45, -0.30, 0.0, 1.35, 0.0, 0.55, 0.0};
constexpr double kAmplitude[7] = {0.25, 0.15, 0.20, 0.25, 0.30, 0.25, 0.40};
constexpr int kCycles[7] = {1, 2, 1, 1, 2, 1, 2};
constexpr double kPhase[7] = {0.0, 0.5, 1.3, 2.1, 0.7, 2.9, 1.7};
constexpr double kMirror[7] = {-1, 1, -1, 1, -1, 1, -1};  // right = mirror · left

// The human's hand (a sphere) and forearm (a capsule trailing toward the camera and outward),
// reaching in along −x beside the left forearm, through the pass point and back once per
// period, `lift` outward (+y) of the forearm's midpoint.
constexpr double kHandRadius = 0.05;
constexpr double kHumanForearmRadius = 0.04;
constexpr double kHumanForearmStart = 0.07;   // from the hand's centre, m
constexpr double kHumanForearmLength = 0.26;  // m
constexpr double kHandSweep = 0.45;           // m either side of the pass point

ScenePrimitive capsule(BaxterPart part, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double radius, bool movable = false) {
  ScenePrimitive p;
  p.kind = ScenePrimitive::Kind::capsule;
  p.part = part;
  p.movable = movable;
  p.a = a;
  p.b = b;
  p.radius = radius;
  return p;
}

ScenePrimitive box(BaxterPart part, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                   double yaw = 0.0) {
  ScenePrimitive p;
  p.kind = ScenePrimitive::Kind::box;
  p.part = part;
  p.robot_from_box = Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  p.half = size / 2.0;
  return p;
}

// Closest points of segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection, 5.1.9).
void closest_points_of_segments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                const Eigen::Vector3d& p2, const Eigen::Vector3d& q2,
                                Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
  constexpr double kEps = 1e-18;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
}

Eigen::Vector3d closest_point_of_box(const ScenePrimitive& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = b.robot_from_box.inverse() * p;
  return b.robot_from_box * local.cwiseMax(-b.half).cwiseMin(b.half);
}

// Surfaces from the cores' closest points: move each out by its radius along the line
// joining them.
NearestPair surfaces(const Eigen::Vector3d& core1, double radius1, const Eigen::Vector3d& core2,
                     double radius2) {
  const Eigen::Vector3d gap = core2 - core1;
  const double length = gap.norm();
  const Eigen::Vector3d unit = length > 1e-12 ? Eigen::Vector3d(gap / length)
                                              : Eigen::Vector3d::UnitZ();
  return {length - radius1 - radius2, core1 + unit * radius1, core2 - unit * radius2};
}

}  // namespace

std::uint32_t ScenePrimitive::category() const {
  switch (part) {
    case BaxterPart::left_arm:
    case BaxterPart::right_arm:
    case BaxterPart::torso: return robot_category::robot;
    case BaxterPart::held_box: return robot_category::operated;
    default: return robot_category::other;
  }
}

bool ScenePrimitive::obstacle() const { return category() == robot_category::other; }

NearestPair nearest_between(const ScenePrimitive& first, const ScenePrimitive& other) {
  if (first.kind != ScenePrimitive::Kind::capsule)
    throw Error("nearest_between: the first shape must be a capsule");
  if (other.kind == ScenePrimitive::Kind::capsule) {
    Eigen::Vector3d c1, c2;
    closest_points_of_segments(first.a, first.b, other.a, other.b, c1, c2);
    return surfaces(c1, first.radius, c2, other.radius);
  }
  // The distance from a point to a convex set is convex in the point, so along the segment it
  // has one minimum: golden-section search.
  const auto at = [&](double s) { return Eigen::Vector3d(first.a + (first.b - first.a) * s); };
  const auto gap = [&](double s) {
    const Eigen::Vector3d p = at(s);
    return (closest_point_of_box(other, p) - p).squaredNorm();
  };
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = 1.0;
  double m1 = hi - ratio * (hi - lo), m2 = lo + ratio * (hi - lo);
  double g1 = gap(m1), g2 = gap(m2);
  while (hi - lo > 1e-12) {
    if (g1 <= g2) {
      hi = m2; m2 = m1; g2 = g1;
      m1 = hi - ratio * (hi - lo); g1 = gap(m1);
    } else {
      lo = m1; m1 = m2; g1 = g2;
      m2 = lo + ratio * (hi - lo); g2 = gap(m2);
    }
  }
  double best = 0.5 * (lo + hi);
  for (const double end : {0.0, 1.0})
    if (gap(end) < gap(best)) best = end;
  const Eigen::Vector3d p = at(best);
  return surfaces(p, first.radius, closest_point_of_box(other, p), 0.0);
}

NearestPair nearest_to_floor(const ScenePrimitive& c, double floor_z) {
  const Eigen::Vector3d low = c.a.z() <= c.b.z() ? c.a : c.b;
  return surfaces(low, c.radius, Eigen::Vector3d(low.x(), low.y(), floor_z), 0.0);
}

DhChain baxter_arm_chain(bool left) {
  const double side = left ? 1.0 : -1.0;
  DhChain chain;
  chain.name = left ? "left" : "right";
  // The mount on the base (xyz, then yaw ±0.7854), then S0 in the mount.
  chain.base_from_chain = Eigen::Translation3d(0.024645, side * 0.219645, 0.118588) *
                          Eigen::AngleAxisd(side * 0.7854, Eigen::Vector3d::UnitZ()) *
                          Eigen::Translation3d(0.055695, 0.0, 0.011038);
  chain.rows.assign(std::begin(kBaxterRows), std::end(kBaxterRows));
  for (const char* suffix : kJointSuffixes) chain.joints.push_back(chain.name + "_" + suffix);
  return chain;
}

Eigen::Isometry3d pose_from_xyz_rpy(const std::vector<double>& v) {
  if (v.size() != 6)
    throw Error("a pose needs 6 numbers [x, y, z, roll, pitch, yaw], got " +
                std::to_string(v.size()));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                      .matrix();
  return pose;
}

std::vector<double> default_camera_from_robot() {
  // Optical axes: x = the robot's +y, z = (−cos φ, 0, −sin φ) with φ = π/2 − 0.9 (38.4°
  // down), y = z × x; the camera at (2.2, 0, 1.2) in the base frame, so t = −R·(2.2, 0, 1.2).
  return {0.0, -0.427550, 2.469251, kPi, 0.9, kPi / 2};
}

BaxterScene::BaxterScene(const BaxterSceneConfig& config)
    : config_(config), left_(baxter_arm_chain(true)), right_(baxter_arm_chain(false)) {
  if (!(config_.period > 0.0) || !(config_.rate_hz > 0.0))
    throw Error("baxter scene: period and rate_hz must be positive");
  // The pass point: the left forearm's midpoint when the hand is at the middle of its sweep.
  std::vector<ScenePrimitive> shapes;
  const double t_pass = config_.period / 4.0;
  add_arm(true, joints_at(t_pass), shapes);
  const ScenePrimitive& forearm = shapes[kForearm];
  pass_point_ = 0.5 * (forearm.a + forearm.b);

  // The lift above the pass point at which the closest pass over a period is hand_clearance:
  // bisection (the distance grows with the lift once the hand is above the arm).
  double lo = 0.0, hi = 1.0;
  if (hand_distance(lo) >= config_.hand_clearance || hand_distance(hi) <= config_.hand_clearance)
    throw Error("baxter scene: the hand cannot pass the left arm at hand_clearance = " +
                std::to_string(config_.hand_clearance) + " m");
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hand_distance(mid) < config_.hand_clearance ? lo : hi) = mid;
  }
  hand_lift_ = 0.5 * (lo + hi);
}

std::int64_t BaxterScene::frames_per_period() const {
  return std::max<std::int64_t>(1, std::llround(config_.period * config_.rate_hz));
}

double BaxterScene::hand_distance(double lift) const {
  double best = std::numeric_limits<double>::infinity();
  std::vector<ScenePrimitive> shapes;
  const std::int64_t frames = frames_per_period();
  for (std::int64_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / config_.rate_hz;
    shapes.clear();
    add_arm(true, joints_at(t), shapes);
    const std::size_t arm_end = shapes.size();
    add_hand(t, lift, shapes);
    for (std::size_t i = 0; i < arm_end; ++i) {
      if (!shapes[i].movable) continue;
      for (std::size_t j = arm_end; j < shapes.size(); ++j)
        best = std::min(best, nearest_between(shapes[i], shapes[j]).distance);
    }
  }
  return best;
}

JointState BaxterScene::joints_at(double t) const {
  JointState q;
  q.stamp = t;
  for (int side = 0; side < 2; ++side) {
    const DhChain& chain = side == 0 ? left_ : right_;
    for (int j = 0; j < 7; ++j) {
      const double left_angle =
          kWorkingPose[j] +
          kAmplitude[j] * std::sin(2.0 * kPi * kCycles[j] * t / config_.period + kPhase[j] +
                                   (side == 0 ? 0.0 : 0.9));
      q.names.push_back(chain.joints[j]);
      q.positions.push_back(side == 0 ? left_angle : kMirror[j] * left_angle);
    }
  }
  return q;
}

void BaxterScene::add_arm(bool left, const JointState& joints,
                          std::vector<ScenePrimitive>& out) const {
  const DhChain& chain = left ? left_ : right_;
  std::vector<double> angles(chain.joints.size());
  for (std::size_t j = 0; j < angles.size(); ++j) {
    const auto value = joints.position(chain.joints[j]);
    if (!value) throw Error("baxter scene: the joint state has no '" + chain.joints[j] + "'");
    angles[j] = *value;
  }
  const ChainPolyline line = dh_polyline(chain, angles);
  if (line.link_movable.size() != kArmSegments)
    throw Error("baxter scene: Baxter's arm polyline should have 7 links");
  const BaxterPart part = left ? BaxterPart::left_arm : BaxterPart::right_arm;
  for (int s = 0; s < kArmSegments; ++s) {
    double radius = kSegmentRadius[s];
    if (left && s == kForearm) radius += config_.clothing;
    out.push_back(capsule(part, line.vertices[s], line.vertices[s + 1], radius,
                          line.link_movable[s] != 0));
  }
  for (const auto& [segment, radius] : {std::pair{kElbowSegment, kElbowRadius},
                                        std::pair{kWristSegment, kWristRadius}}) {
    const Eigen::Vector3d centre = 0.5 * (line.vertices[segment] + line.vertices[segment + 1]);
    out.push_back(capsule(part, centre, centre, radius, line.link_movable[segment] != 0));
  }
  // The gripper: a bar across the fingers, 0.03 m beyond X_n.
  const Eigen::Isometry3d& end = line.base_from_end;
  out.push_back(capsule(part, end * Eigen::Vector3d(0.0, -0.05, 0.03),
                        end * Eigen::Vector3d(0.0, 0.05, 0.03), 0.025, true));
}

void BaxterScene::add_hand(double t, double lift, std::vector<ScenePrimitive>& out) const {
  const double sweep = kHandSweep * std::cos(2.0 * kPi * t / config_.period);
  const Eigen::Vector3d centre = pass_point_ + Eigen::Vector3d(sweep, lift, 0.0);
  const Eigen::Vector3d trailing = Eigen::Vector3d(1.0, 0.5, 0.2).normalized();
  out.push_back(capsule(BaxterPart::hand, centre, centre, kHandRadius));
  out.push_back(capsule(BaxterPart::hand, centre + trailing * kHumanForearmStart,
                        centre + trailing * (kHumanForearmStart + kHumanForearmLength),
                        kHumanForearmRadius));
}

void BaxterScene::primitives_at(double t, const JointState& joints,
                                std::vector<ScenePrimitive>& out) const {
  out.clear();
  add_arm(true, joints, out);
  add_arm(false, joints, out);
  // The body: torso, head (the screen) and pedestal, all robot.
  out.push_back(box(BaxterPart::torso, {-0.07, 0.0, 0.08}, {0.28, 0.30, 0.80}));
  out.push_back(box(BaxterPart::torso, {0.02, 0.0, 0.62}, {0.06, 0.30, 0.20}));
  out.push_back(box(BaxterPart::torso, {-0.07, 0.0, 0.5 * (config_.floor_z - 0.32)},
                    {0.44, 0.44, -0.32 - config_.floor_z}));
  // The operated object: a box held in the right gripper, its centre 0.09 m beyond X_n.
  {
    const Eigen::Isometry3d end = dh_polyline(right_, [&] {
      std::vector<double> a;
      for (const auto& name : right_.joints) a.push_back(*joints.position(name));
      return a;
    }()).base_from_end;
    ScenePrimitive held;
    held.kind = ScenePrimitive::Kind::box;
    held.part = BaxterPart::held_box;
    held.robot_from_box = end * Eigen::Translation3d(0.0, 0.0, 0.10);
    held.half = Eigen::Vector3d(0.05, 0.05, 0.05);
    out.push_back(held);
  }
  // A table in front of the robot, 0.45 m below the base (0.48 m above the floor).
  const double top = -0.45;
  out.push_back(box(BaxterPart::table, {0.95, 0.0, top - 0.02}, {0.60, 1.40, 0.04}));
  for (const double x : {0.70, 1.20})
    for (const double y : {-0.65, 0.65})
      out.push_back(box(BaxterPart::table, {x, y, 0.5 * (top - 0.04 + config_.floor_z)},
                        {0.05, 0.05, top - 0.04 - config_.floor_z}));
  // Clutter on the table, 0.3–0.6 m from the arms.
  out.push_back(box(BaxterPart::clutter, {1.20, 0.45, top + 0.10}, {0.14, 0.10, 0.20}, 0.4));
  out.push_back(box(BaxterPart::clutter, {1.15, -0.47, top + 0.06}, {0.20, 0.14, 0.12}, -0.3));
  out.push_back(capsule(BaxterPart::clutter, {1.15, 0.0, top + 0.04}, {1.15, 0.0, top + 0.18},
                        0.04));
  {
    const Eigen::Vector3d ball(0.95, -0.05, top + 0.06);
    out.push_back(capsule(BaxterPart::clutter, ball, ball, 0.06));
  }
  add_hand(t, hand_lift_, out);
}

NearestPair BaxterScene::nearest_obstacle(const std::vector<ScenePrimitive>& shapes,
                                          bool left) const {
  const BaxterPart arm = left ? BaxterPart::left_arm : BaxterPart::right_arm;
  NearestPair best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const ScenePrimitive& s : shapes) {
    if (s.part != arm || !s.movable || s.kind != ScenePrimitive::Kind::capsule) continue;
    const NearestPair floor = nearest_to_floor(s, config_.floor_z);
    if (floor.distance < best.distance) best = floor;
    for (const ScenePrimitive& o : shapes) {
      if (!o.obstacle()) continue;
      const NearestPair pair = nearest_between(s, o);
      if (pair.distance < best.distance) best = pair;
    }
  }
  return best;
}

CollisionPoints BaxterScene::truth(const std::vector<ScenePrimitive>& shapes, double stamp) const {
  CollisionPoints truth;
  truth.frame_id = "camera";
  truth.stamp = stamp;
  for (const bool left : {true, false}) {
    ArmCollision arm;
    arm.chain = left ? "left" : "right";
    const NearestPair pair = nearest_obstacle(shapes, left);
    if (pair.distance <= config_.d_obs) {
      CollisionPoint point;
      point.distance = static_cast<float>(pair.distance);
      point.p_cr = (config_.camera_from_robot * pair.on_first).cast<float>();
      point.p_co = (config_.camera_from_robot * pair.on_second).cast<float>();
      point.p_co_filtered = point.p_co;
      arm.nearest = point;
    }
    truth.arms.push_back(arm);
  }
  return truth;
}

BaxterRenderer::BaxterRenderer(const PinholeCamera& camera) : rays_(camera) {
  depth_.resize(rays_.pixels());
}

void BaxterRenderer::render(const std::vector<ScenePrimitive>& shapes,
                            const BaxterSceneConfig& config, const DepthModel& depth,
                            std::uint64_t frame, pcl::PointCloud<pcl::PointXYZ>& cloud,
                            std::vector<std::uint32_t>& labels) {
  const int width = rays_.width(), height = rays_.height();
  labels.assign(rays_.pixels(), 0);
  std::fill(depth_.begin(), depth_.end(), kNoHit);
  const Eigen::Isometry3d& camera_from_robot = config.camera_from_robot;
  const Eigen::Isometry3d robot_from_camera = camera_from_robot.inverse();

  // The floor z = floor_z of the robot frame: the ray s·(x_n, y_n, 1) of the camera reaches it
  // at s = (floor_z − C_z) / (R·d)_z, C and R the camera's position and axes in the robot.
  {
    const Eigen::Matrix3d& r = robot_from_camera.linear();
    const double drop = config.floor_z - robot_from_camera.translation().z();
    for (int v = 0; v < height; ++v) {
      const double row_term = r(2, 1) * rays_.y(v) + r(2, 2);
      double* out = &depth_[static_cast<std::size_t>(v) * width];
      std::uint32_t* label = &labels[static_cast<std::size_t>(v) * width];
      for (int u = 0; u < width; ++u) {
        const double s = drop / (r(2, 0) * rays_.x(u) + row_term);
        if (s > 0.0) {
          out[u] = s;
          label[u] = robot_category::other;
        }
      }
    }
  }

  // Each shape only over the pixels its bounding spheres can cover; the nearest hit wins.
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const ScenePrimitive& shape : shapes) {
    const std::uint32_t category = shape.category();
    if (shape.kind == ScenePrimitive::Kind::capsule) {
      const Eigen::Vector3d a = camera_from_robot * shape.a;
      const Eigen::Vector3d b = camera_from_robot * shape.b;
      const PixelRect rect = bounding_union(project_sphere(rays_.camera(), a, shape.radius),
                                            project_sphere(rays_.camera(), b, shape.radius));
      for (int v = rect.v0; v <= rect.v1; ++v) {
        const std::size_t row = static_cast<std::size_t>(v) * width;
        for (int u = rect.u0; u <= rect.u1; ++u) {
          const double s = intersect_capsule(origin, rays_.direction(u, v), a, b, shape.radius);
          if (s < depth_[row + u]) {
            depth_[row + u] = s;
            labels[row + u] = category;
          }
        }
      }
      continue;
    }
    const Eigen::Isometry3d camera_from_box = camera_from_robot * shape.robot_from_box;
    const PixelRect rect =
        project_sphere(rays_.camera(), camera_from_box.translation(), shape.half.norm());
    if (rect.empty()) continue;
    const Eigen::Isometry3d box_from_camera = camera_from_box.inverse();
    const Eigen::Vector3d box_origin = box_from_camera.translation();
    const Eigen::Matrix3d& rotation = box_from_camera.linear();
    for (int v = rect.v0; v <= rect.v1; ++v) {
      const Eigen::Vector3d row_dir = rotation.col(1) * rays_.y(v) + rotation.col(2);
      const std::size_t row = static_cast<std::size_t>(v) * width;
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const double s =
            intersect_box(box_origin, rotation.col(0) * rays_.x(u) + row_dir, shape.half);
        if (s < depth_[row + u]) {
          depth_[row + u] = s;
          labels[row + u] = category;
        }
      }
    }
  }

  depth_to_points(rays_, depth_, depth, frame, cloud, labels);
}

}  // namespace plexus::sources
