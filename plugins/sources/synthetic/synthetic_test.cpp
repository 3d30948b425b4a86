// synthetic_test.cpp — tests of the ray caster (geometry, labels, noise, determinism) and of the
// `synthetic` source stage as a pipeline loads it (parameters, pose, motion, end of stream).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/pose.hpp"
#include "scene.hpp"
#include "scene_objects.hpp"

namespace plexus::sources {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Shape = SceneObject::Shape;

DepthModel exact_depth(double resolution = 0.0) {
  DepthModel depth;
  depth.noise_k = 0.0;
  depth.resolution = resolution;
  return depth;
}

// An odd-sized camera whose principal point is a pixel centre, so the centre ray is a pixel.
PinholeCamera odd_camera() {
  PinholeCamera camera;
  camera.width = 641;
  camera.height = 481;
  camera.cx = 320.0;
  camera.cy = 240.0;
  return camera;
}

std::size_t centre_index(const PinholeCamera& c) {
  return static_cast<std::size_t>(c.cy) * c.width + static_cast<std::size_t>(c.cx);
}

SceneObject object_at(Shape shape, const Eigen::Vector3d& center, double size, double yaw = 0) {
  SceneObject o;
  o.label = 1;
  o.shape = shape;
  o.center = center;
  o.size = Eigen::Vector3d::Constant(size);
  o.yaw = yaw;
  return o;
}

// Signed distance from a world point to an object's surface, written independently of the
// ray caster (Quilez's box and capped-cylinder distances).
double signed_distance(const SceneObject& o, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q =
      Eigen::AngleAxisd(-o.yaw, Eigen::Vector3d::UnitZ()) * (p - o.center);
  const Eigen::Vector3d half = o.size / 2.0;
  switch (o.shape) {
    case Shape::sphere: return q.norm() - half.x();
    case Shape::box: {
      const Eigen::Vector3d d = q.cwiseAbs() - half;
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case Shape::cylinder: {
      const Eigen::Vector2d d(std::hypot(q.x(), q.y()) - half.x(), std::abs(q.z()) - half.z());
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
  }
  return std::numeric_limits<double>::infinity();
}

bool finite(const pcl::PointXYZ& p) { return std::isfinite(p.z); }

TEST(RayCaster, StraightDownAtTheFloorSeesTheCameraHeight) {
  const PinholeCamera camera = odd_camera();
  RayCaster caster(camera);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  const double h = 1.3;
  caster.render({}, true, walking_camera_pose(h, kPi / 2, 0.0), exact_depth(1e-3), 0, cloud,
                labels);
  ASSERT_EQ(cloud.width, 641u);
  ASSERT_EQ(cloud.height, 481u);
  EXPECT_NEAR(cloud.points[centre_index(camera)].z, h, 0.5e-3);
  EXPECT_NEAR(cloud.points[centre_index(camera)].x, 0.0, 1e-9);
  // A plane facing the camera has the same depth everywhere; the corner ray spans x_n·z.
  const pcl::PointXYZ& corner = cloud.points[0];
  EXPECT_NEAR(corner.z, h, 0.5e-3);
  EXPECT_NEAR(corner.x, (0 - camera.cx) / camera.fx * corner.z, 1e-6);
  EXPECT_NEAR(corner.y, (0 - camera.cy) / camera.fy * corner.z, 1e-6);
  ASSERT_EQ(labels.size(), cloud.size());
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 0u), static_cast<long>(labels.size()))
      << "nothing but the floor";
}

TEST(RayCaster, CentreRayHitsEachShapeAtDistanceMinusHalfItsSize) {
  const PinholeCamera camera = odd_camera();
  RayCaster caster(camera);
  const Eigen::Isometry3d pose = walking_camera_pose(1.0, 0.0, 0.0);  // looking along +x
  const double d = 3.0, r = 0.25;
  for (const Shape shape : {Shape::sphere, Shape::box, Shape::cylinder}) {
    SCOPED_TRACE(static_cast<int>(shape));
    const SceneObject o = object_at(shape, {d, 0.0, 1.0}, 2 * r);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    caster.render({o}, false, pose, exact_depth(), 0, cloud, labels);
    EXPECT_NEAR(cloud.points[centre_index(camera)].z, d - r, 1e-6);
    EXPECT_EQ(labels[centre_index(camera)], 1u);
    caster.render({o}, false, pose, exact_depth(1e-3), 0, cloud, labels);
    EXPECT_NEAR(cloud.points[centre_index(camera)].z, d - r, 0.5e-3 + 1e-6);
  }
}

TEST(RayCaster, ThePixelRectanglesMissNoHit) {
  // Each shape alone, at places where it is whole, cut by the image border, close and tilted:
  // the pixels the caster labels are exactly those whose ray hits the shape.
  const PinholeCamera camera = odd_camera();
  RayCaster caster(camera);
  const Eigen::Isometry3d pose = walking_camera_pose(1.2, 0.5, 0.0);
  const std::vector<Eigen::Vector3d> centres = {
      {3.0, 0.0, 0.3}, {2.0, 1.2, 0.2}, {1.5, -0.9, 0.6}, {0.6, 0.0, 0.5}, {6.0, 2.5, 0.3}};
  for (const Shape shape : {Shape::sphere, Shape::box, Shape::cylinder}) {
    for (const Eigen::Vector3d& c : centres) {
      SCOPED_TRACE(::testing::Message() << static_cast<int>(shape) << " at " << c.transpose());
      const SceneObject o = object_at(shape, c, 0.5, 0.4);
      pcl::PointCloud<pcl::PointXYZ> cloud;
      std::vector<std::uint32_t> labels;
      caster.render({o}, false, pose, exact_depth(), 0, cloud, labels);
      Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
      world_from_object.translation() = c;
      world_from_object.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).matrix();
      const Eigen::Isometry3d object_from_camera = world_from_object.inverse() * pose;
      std::size_t hits = 0, mismatches = 0;
      for (int v = 0; v < camera.height; ++v) {
        for (int u = 0; u < camera.width; ++u) {
          const Eigen::Vector3d dir = object_from_camera.linear() *
              Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
          const Eigen::Vector3d origin = object_from_camera.translation();
          double s = 0;
          switch (shape) {
            case Shape::sphere: s = intersect_sphere(origin, dir, 0.25); break;
            case Shape::box: s = intersect_box(origin, dir, Eigen::Vector3d::Constant(0.25)); break;
            case Shape::cylinder: s = intersect_cylinder(origin, dir, 0.25, 0.25); break;
          }
          const bool hit = std::isfinite(s);
          hits += hit;
          mismatches += hit != (labels[static_cast<std::size_t>(v) * camera.width + u] == 1);
        }
      }
      EXPECT_GT(hits, 0u);
      EXPECT_EQ(mismatches, 0u);
    }
  }
}

TEST(RayCaster, LabelledPixelsLieOnTheirObjects) {
  const Scene scene = lola_walk_scene(0.3);
  RayCaster caster(PinholeCamera{});
  for (const double t : {0.0, kCrossingTime}) {
    SCOPED_TRACE(t);
    const std::vector<SceneObject> objects = scene.objects_at(t);
    const Eigen::Isometry3d pose = walking_camera_pose(1.75, 40.0 * kPi / 180, 0.4 * t);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    caster.render(objects, true, pose, exact_depth(1e-3), 0, cloud, labels);
    ASSERT_EQ(labels.size(), cloud.size());
    std::set<std::uint32_t> seen;
    double worst = 0.0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!finite(cloud.points[i])) {
        EXPECT_EQ(labels[i], 0u);
        continue;
      }
      const Eigen::Vector3d p = pose * cloud.points[i].getVector3fMap().cast<double>();
      const double error = labels[i] == 0 ? std::abs(p.z())
                                          : std::abs(signed_distance(objects[labels[i] - 1], p));
      worst = std::max(worst, error);
      seen.insert(labels[i]);
    }
    // 0.5 mm depth steps along rays up to 1.2 times longer than their depth.
    EXPECT_LT(worst, 1e-3);
    if (t == 0.0) {
      EXPECT_EQ(seen.size(), objects.size() + 1);  // the floor and every object
    }
  }
}

TEST(RayCaster, SeesTheFloorFromUnderOneMetreToSixMetresAhead) {
  // The default 40° pitch at 1.75 m: seed 000 (VI-A) sees objects 0.8–3.5 m ahead.
  const PinholeCamera camera;
  RayCaster caster(camera);
  const Eigen::Isometry3d pose = walking_camera_pose(1.75, 40.0 * kPi / 180, 0.0);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  caster.render({}, true, pose, exact_depth(), 0, cloud, labels);
  const Eigen::Vector3d bottom = pose * cloud.at(320, 479).getVector3fMap().cast<double>();
  const Eigen::Vector3d top = pose * cloud.at(320, 0).getVector3fMap().cast<double>();
  EXPECT_NEAR(bottom.x(), 0.83, 0.05);
  EXPECT_NEAR(top.x(), 6.35, 0.1);
  EXPECT_NEAR(bottom.z(), 0.0, 1e-5);
  EXPECT_NEAR(top.y(), 0.0, 0.02);  // column 320 is half a pixel right of the centre
}

TEST(RayCaster, SameSeedSameBytesWhateverCameBefore) {
  const Scene scene = lola_walk_scene(0.3);
  const Eigen::Isometry3d pose = walking_camera_pose(1.75, 0.7, 0.5);
  const auto objects = scene.objects_at(1.0);
  auto render = [&](RayCaster& caster, std::uint64_t seed, std::uint64_t frame) {
    DepthModel depth;
    depth.seed = seed;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    caster.render(objects, true, pose, depth, frame, cloud, labels);
    return cloud;
  };
  auto same_bytes = [](const pcl::PointCloud<pcl::PointXYZ>& a,
                       const pcl::PointCloud<pcl::PointXYZ>& b) {
    return a.size() == b.size() &&
           std::memcmp(a.points.data(), b.points.data(), a.size() * sizeof(pcl::PointXYZ)) == 0;
  };
  RayCaster fresh(PinholeCamera{}), used(PinholeCamera{});
  render(used, 5, 3);
  render(used, 9, 6);
  const auto a = render(fresh, 42, 7);
  EXPECT_TRUE(same_bytes(a, render(used, 42, 7)));
  EXPECT_FALSE(same_bytes(a, render(fresh, 43, 7)));
  EXPECT_FALSE(same_bytes(a, render(fresh, 42, 8)));
}

TEST(RayCaster, NoiseGrowsWithTheSquareOfDepthAndZIsInMillimetreSteps) {
  const PinholeCamera camera;
  RayCaster caster(camera);
  DepthModel depth;  // k = 1.5e-3 1/m, 1 mm steps
  for (const double h : {2.0, 4.0}) {
    SCOPED_TRACE(h);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    caster.render({}, true, walking_camera_pose(h, kPi / 2, 0.0), depth, 1, cloud, labels);
    double sum = 0, sum_sq = 0;
    std::size_t n = 0, off_grid = 0;
    for (const auto& p : cloud.points) {
      ASSERT_TRUE(finite(p));
      const double error = p.z - h;
      sum += error;
      sum_sq += error * error;
      ++n;
      const double mm = p.z * 1000.0;
      off_grid += std::abs(mm - std::round(mm)) > 1e-3;
    }
    const double mean = sum / n;
    const double sigma = std::sqrt(sum_sq / n - mean * mean);
    const double expected = depth.noise_k * h * h;  // 6 mm at 2 m, 24 mm at 4 m
    EXPECT_NEAR(sigma, expected, 0.03 * expected);
    EXPECT_NEAR(mean, 0.0, 0.02 * expected);
    EXPECT_EQ(off_grid, 0u);
  }
}

TEST(RayCaster, NoiseIsGaussian) {
  // Without rounding, the share of errors within 1, 2, 3 sigma is the normal distribution's.
  RayCaster caster(PinholeCamera{});
  DepthModel depth;
  depth.resolution = 0.0;
  const double h = 3.0, sigma = depth.noise_k * h * h;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  caster.render({}, true, walking_camera_pose(h, kPi / 2, 0.0), depth, 2, cloud, labels);
  std::size_t within[3] = {0, 0, 0};
  for (const auto& p : cloud.points) {
    const double e = std::abs(p.z - h) / sigma;
    for (int k = 0; k < 3; ++k) within[k] += e < k + 1;
  }
  const double n = static_cast<double>(cloud.size());
  EXPECT_NEAR(within[0] / n, 0.6827, 0.005);
  EXPECT_NEAR(within[1] / n, 0.9545, 0.003);
  EXPECT_NEAR(within[2] / n, 0.9973, 0.001);
}

TEST(RayCaster, NothingBeyondMaxRange) {
  RayCaster caster(PinholeCamera{});
  DepthModel depth = exact_depth();
  depth.max_range = 3.0;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  caster.render({}, true, walking_camera_pose(1.75, 40.0 * kPi / 180, 0.0), depth, 0, cloud,
                labels);
  std::size_t valid = 0;
  for (const auto& p : cloud.points) {
    if (!finite(p)) continue;
    ++valid;
    EXPECT_LE(p.z, 3.0f);
  }
  EXPECT_GT(valid, 0u);
  EXPECT_LT(valid, cloud.size());  // the top rows look further than 3 m
  EXPECT_FALSE(cloud.is_dense);
}

TEST(Scene, TheCrossingObjectIsOnThePathAtTheCrossingTime) {
  const Scene scene = lola_walk_scene(0.3);
  ASSERT_GE(scene.objects.size(), 7u);
  for (const Shape shape : {Shape::box, Shape::cylinder, Shape::sphere}) {
    const auto n = std::count_if(scene.objects.begin(), scene.objects.end(),
                                 [&](const SceneObject& o) { return o.shape == shape; });
    EXPECT_GE(n, 2) << static_cast<int>(shape);
  }
  const SceneObject crossing = scene.objects_at(kCrossingTime).back();
  EXPECT_NEAR(crossing.center.y(), 0.0, 1e-12);
  EXPECT_NEAR(crossing.velocity.y(), -0.3, 1e-12);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_EQ(scene.objects[i].label, i + 1);
    EXPECT_NEAR(scene.objects[i].center.z(), scene.objects[i].size.z() / 2, 1e-12);  // on floor
  }
}

// --- The stage, loaded by name as a pipeline loads it. ---------------------------------------

TEST(SyntheticSource, DefaultsGiveAnOrganizedVgaFrameWithGroundTruth) {
  plexus::testing::StageHarness source("synthetic");
  source.run();
  ASSERT_FALSE(source.ended());
  const auto cloud = source.output<Cloud>("cloud");
  const auto labels = source.output<Labels>("labels");
  const auto pose = source.output<Pose>("pose");
  const auto objects = source.output<SceneObjects>("objects");
  EXPECT_EQ(cloud->points.width, 640u);
  EXPECT_EQ(cloud->points.height, 480u);
  EXPECT_EQ(cloud->frame_id, "camera");
  EXPECT_EQ(labels->values.size(), cloud->size());
  EXPECT_EQ(pose->frame_id, kWorldFrame);
  EXPECT_EQ(pose->sensor_frame_id, "camera");
  EXPECT_EQ(objects->objects.size(), 9u);
  const std::uint32_t max_label = *std::max_element(labels->values.begin(), labels->values.end());
  EXPECT_EQ(max_label, 9u);
  source.run();
  EXPECT_EQ(source.output<Cloud>("cloud")->stamp, 1.0 / 30.0);
  EXPECT_EQ(source.output<Labels>("labels")->stamp, 1.0 / 30.0);
}

TEST(SyntheticSource, ThePoseWalksForwardAtWalkSpeedAtCameraHeight) {
  plexus::testing::StageHarness source("synthetic", "{walk_speed: 0.5, rate_hz: 10.0}");
  for (int k = 0; k < 4; ++k) {
    source.run();
    const auto pose = source.output<Pose>("pose");
    EXPECT_NEAR(pose->world_from_sensor.translation().x(), k * 0.5 / 10.0, 1e-12);
    EXPECT_NEAR(pose->world_from_sensor.translation().y(), 0.0, 1e-12);
    EXPECT_NEAR(pose->world_from_sensor.translation().z(), 1.75, 1e-12);
    EXPECT_EQ(pose->stamp, k / 10.0);
    // The optical axis points forward and 40° down.
    const Eigen::Vector3d forward = pose->world_from_sensor.linear().col(2);
    EXPECT_NEAR(forward.x(), std::cos(40.0 * kPi / 180), 1e-12);
    EXPECT_NEAR(forward.z(), -std::sin(40.0 * kPi / 180), 1e-12);
    EXPECT_NO_THROW(require_valid(*pose, "test"));
  }
}

TEST(SyntheticSource, TheCrossingObjectMovesByCrossingSpeedOverRatePerFrame) {
  plexus::testing::StageHarness source("synthetic", "{crossing_speed: 0.6, rate_hz: 20.0}");
  source.run();
  const auto first = source.output<SceneObjects>("objects");
  source.run();
  const auto second = source.output<SceneObjects>("objects");
  ASSERT_EQ(first->objects.size(), second->objects.size());
  const SceneObject& a = first->objects.back();
  const SceneObject& b = second->objects.back();
  EXPECT_NEAR(b.center.y() - a.center.y(), -0.6 / 20.0, 1e-12);
  EXPECT_NEAR(b.center.x() - a.center.x(), 0.0, 1e-12);
  EXPECT_EQ(second->stamp, 1.0 / 20.0);
  for (std::size_t i = 0; i + 1 < first->objects.size(); ++i)
    EXPECT_EQ(first->objects[i].center, second->objects[i].center) << "static object " << i;
}

TEST(SyntheticSource, TheSameSeedGivesTheSameFrames) {
  auto frame_bytes = [](const std::string& params, int ticks) {
    plexus::testing::StageHarness source("synthetic", params);
    for (int k = 0; k < ticks; ++k) source.run();
    const auto cloud = source.output<Cloud>("cloud");
    const auto* bytes = reinterpret_cast<const char*>(cloud->points.points.data());
    return std::vector<char>(bytes, bytes + cloud->size() * sizeof(pcl::PointXYZ));
  };
  EXPECT_EQ(frame_bytes("{seed: 3}", 2), frame_bytes("{seed: 3}", 2));
  EXPECT_NE(frame_bytes("{seed: 3}", 2), frame_bytes("{seed: 4}", 2));
}

TEST(SyntheticSource, FramesEndsTheStream) {
  plexus::testing::StageHarness source("synthetic", "{frames: 3, width: 64, height: 48}");
  for (int k = 0; k < 3; ++k) {
    source.run();
    EXPECT_FALSE(source.ended()) << "tick " << k;
    EXPECT_TRUE(source.has_output("cloud")) << "tick " << k;
  }
  source.run();
  EXPECT_TRUE(source.ended());
  EXPECT_FALSE(source.has_output("cloud"));
}

TEST(SyntheticSource, EmptyFloorHasNoObjects) {
  plexus::testing::StageHarness source("synthetic", "{preset: empty_floor}");
  source.run();
  EXPECT_TRUE(source.output<SceneObjects>("objects")->objects.empty());
  const auto cloud = source.output<Cloud>("cloud");
  const auto& labels = source.output<Labels>("labels")->values;
  ASSERT_EQ(labels.size(), 640u * 480u);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 0u), static_cast<long>(labels.size()));
  const auto floor_points = std::count_if(cloud->points.begin(), cloud->points.end(), finite);
  EXPECT_GT(floor_points, 640 * 480 / 2) << "the floor is in view";
}

TEST(SyntheticSource, BadParametersAreErrors) {
  // Contract ranges fail at construction, configure()'s own checks by the first tick at latest.
  auto first_tick = [](const std::string& params) {
    plexus::testing::StageHarness source("synthetic", params);
    source.run();
  };
  EXPECT_THROW(first_tick("{width: -640}"), plexus::Error);
  EXPECT_THROW(first_tick("{frames: -1}"), plexus::Error);
  EXPECT_THROW(first_tick("{rate_hz: 0.0}"), plexus::Error);
  EXPECT_THROW(first_tick("{preset: tabletop}"), plexus::Error);
  EXPECT_THROW(first_tick("{camera_pitch: 120.0}"), plexus::Error);
  EXPECT_THROW(first_tick("{width: 64, cx: 100.0}"), plexus::Error);
  EXPECT_NO_THROW(first_tick("{width: 64, height: 48, cx: 40.0}"));
}

}  // namespace
}  // namespace plexus::sources
