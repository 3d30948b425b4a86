// scene.cpp — the synthetic scenes and the depth ray caster that renders them.
#include "scene.hpp"

#include <algorithm>
#include <cmath>

namespace plexus::sources {

namespace {

constexpr double kInf = kNoHit;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

SceneObject make_object(SceneObject::Shape shape, double x, double y, Eigen::Vector3d size,
                        double yaw_deg = 0.0) {
  SceneObject o;
  o.shape = shape;
  o.size = size;
  o.center = Eigen::Vector3d(x, y, size.z() / 2.0);  // standing on the floor
  o.yaw = yaw_deg * kDeg;
  return o;
}

double bounding_radius(const SceneObject& o) {
  switch (o.shape) {
    case SceneObject::Shape::box: return o.size.norm() / 2.0;
    case SceneObject::Shape::cylinder: return std::hypot(o.size.x() / 2.0, o.size.z() / 2.0);
    case SceneObject::Shape::sphere: return o.size.x() / 2.0;
  }
  return 0.0;
}

}  // namespace

std::vector<SceneObject> Scene::objects_at(double t) const {
  std::vector<SceneObject> moved = objects;
  for (auto& o : moved) o.center += o.velocity * t;
  return moved;
}

Scene lola_walk_scene(double crossing_speed) {
  using Shape = SceneObject::Shape;
  Scene scene;
  scene.objects = {
      make_object(Shape::box, 2.0, 1.0, {0.4, 0.4, 0.4}, 20.0),
      make_object(Shape::box, 3.8, -1.3, {0.6, 0.3, 0.3}, -35.0),
      make_object(Shape::box, 5.5, 0.3, {0.2, 0.2, 0.15}, 45.0),
      make_object(Shape::cylinder, 1.5, -0.8, {0.2, 0.2, 0.5}),
      make_object(Shape::cylinder, 3.2, 1.6, {0.5, 0.5, 0.6}),
      make_object(Shape::sphere, 2.6, -0.5, {0.3, 0.3, 0.3}),
      make_object(Shape::sphere, 5.4, -0.6, {0.6, 0.6, 0.6}),
      make_object(Shape::sphere, 3.6, 0.6, {0.1, 0.1, 0.1}),
  };
  // The crossing object reaches the path (y = 0) at kCrossingTime, when the camera is
  // 0.4 m/s · 5 s = 2 m along and the object 2.5 m ahead of it, inside seed 000's 0.8–3.5 m
  // detection band (VI).
  SceneObject crossing = make_object(Shape::cylinder, 4.5, crossing_speed * kCrossingTime,
                                     {0.35, 0.35, 0.6});
  crossing.velocity = Eigen::Vector3d(0.0, -crossing_speed, 0.0);
  scene.objects.push_back(crossing);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    scene.objects[i].label = static_cast<std::uint32_t>(i + 1);
  return scene;
}

Scene empty_floor_scene() { return Scene{}; }

Eigen::Isometry3d walking_camera_pose(double height, double pitch, double x) {
  // Optical axes in the world: z (forward) tilted down by `pitch`, x (right) = −y, and
  // y (down) = z × x completing the right-handed frame.
  const Eigen::Vector3d forward(std::cos(pitch), 0.0, -std::sin(pitch));
  const Eigen::Vector3d right(0.0, -1.0, 0.0);
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = forward;
  pose.translation() = Eigen::Vector3d(x, 0.0, height);
  return pose;
}

RayCaster::RayCaster(const PinholeCamera& camera) : rays_(camera) {
  depth_.resize(rays_.pixels());
}

void RayCaster::render(const std::vector<SceneObject>& objects, bool floor,
                       const Eigen::Isometry3d& world_from_camera, const DepthModel& depth,
                       std::uint64_t frame, pcl::PointCloud<pcl::PointXYZ>& cloud,
                       std::vector<std::uint32_t>& labels) {
  const int width = rays_.width(), height = rays_.height();
  const std::size_t n = depth_.size();
  labels.assign(n, 0);
  std::fill(depth_.begin(), depth_.end(), kInf);

  // The floor z = 0 for every pixel: the ray C + s·R·(x_n, y_n, 1) reaches it at
  // s = −C_z / (R·d)_z, which is affine in x_n along a row.
  if (floor) {
    const Eigen::Matrix3d& r = world_from_camera.linear();
    const double camera_z = world_from_camera.translation().z();
    for (int v = 0; v < height; ++v) {
      const double row_term = r(2, 1) * rays_.y(v) + r(2, 2);
      double* out = &depth_[static_cast<std::size_t>(v) * width];
      for (int u = 0; u < width; ++u) {
        const double dz = r(2, 0) * rays_.x(u) + row_term;
        const double s = -camera_z / dz;
        out[u] = s > 0.0 ? s : kInf;
      }
    }
  }

  // Each object only over the pixels its bounding sphere can cover, nearest hit wins.
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  for (const SceneObject& object : objects) {
    const PixelRect rect =
        project_sphere(rays_.camera(), camera_from_world * object.center, bounding_radius(object));
    if (rect.empty()) continue;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    world_from_object.translation() = object.center;
    world_from_object.linear() = Eigen::AngleAxisd(object.yaw, Eigen::Vector3d::UnitZ()).matrix();
    const Eigen::Isometry3d object_from_camera = world_from_object.inverse() * world_from_camera;
    const Eigen::Vector3d origin = object_from_camera.translation();
    const Eigen::Matrix3d& rotation = object_from_camera.linear();
    const Eigen::Vector3d half = object.size / 2.0;
    for (int v = rect.v0; v <= rect.v1; ++v) {
      const Eigen::Vector3d row_dir = rotation.col(1) * rays_.y(v) + rotation.col(2);
      const std::size_t row = static_cast<std::size_t>(v) * width;
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const Eigen::Vector3d dir = rotation.col(0) * rays_.x(u) + row_dir;
        double s = kInf;
        switch (object.shape) {
          case SceneObject::Shape::box: s = intersect_box(origin, dir, half); break;
          case SceneObject::Shape::cylinder:
            s = intersect_cylinder(origin, dir, half.x(), half.z());
            break;
          case SceneObject::Shape::sphere: s = intersect_sphere(origin, dir, half.x()); break;
        }
        if (s < depth_[row + u]) {
          depth_[row + u] = s;
          labels[row + u] = object.label;
        }
      }
    }
  }

  depth_to_points(rays_, depth_, depth, frame, cloud, labels);
}

}  // namespace plexus::sources
