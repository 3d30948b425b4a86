// normal_region_test.cpp — normal_region on ray-cast boxes (touching, stacked), an unorganized
// scene, NaN handling, the 12 mosd_learn scenes, and the stage's ports and parameters.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Geometry>

#include "normal_region.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/labels.hpp"

namespace plexus::segmenters {
namespace {

using plexus::segmenters::NormalRegionOptions;
using plexus::segmenters::NormalRegionResult;
using plexus::segmenters::NormalRegionWorkspace;
using plexus::testing::StageHarness;
using ClusterList = std::vector<std::vector<int>>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---- scoring (as sinks/segmentation_eval will do it) ----------------------------------------

// Per-frame F1: a ground-truth segment (label >= 20) is found when a cluster overlaps it with
// IoU > 0.5; a cluster of at least min_points matching no segment is a false positive.
double frame_f1(const std::vector<std::uint32_t>& labels, const ClusterList& clusters,
                std::size_t min_points) {
  std::map<std::uint32_t, std::size_t> segment_size;
  for (std::uint32_t l : labels)
    if (l >= 20) ++segment_size[l];
  std::map<std::uint32_t, bool> found;
  std::size_t counted = 0, matched = 0;
  for (const auto& cluster : clusters) {
    if (cluster.size() < min_points) continue;
    ++counted;
    std::map<std::uint32_t, std::size_t> overlap;
    for (int i : cluster)
      if (labels[i] >= 20) ++overlap[labels[i]];
    bool matches = false;
    for (const auto& [label, common] : overlap) {
      const double iou = static_cast<double>(common) /
                         static_cast<double>(cluster.size() + segment_size[label] - common);
      if (iou > 0.5) matches = found[label] = true;
    }
    matched += matches;
  }
  if (segment_size.empty()) return counted == 0 ? 1.0 : 0.0;
  const double precision = counted ? static_cast<double>(matched) / counted : 0.0;
  const double recall = static_cast<double>(found.size()) / segment_size.size();
  return precision + recall > 0.0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
}

// ---- a ray-cast organized scene ---------------------------------------------------------------

struct Box {
  Eigen::Vector3f center, half;
  float yaw;  // rad about the world z axis
};

// Distance along the ray to the box, or infinity (slab test in the box's frame).
float hit_box(const Box& box, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) {
  const Eigen::Matrix3f to_local = Eigen::AngleAxisf(-box.yaw, Eigen::Vector3f::UnitZ()).matrix();
  const Eigen::Vector3f o = to_local * (origin - box.center), d = to_local * dir;
  float near = -std::numeric_limits<float>::infinity(), far = -near;
  for (int k = 0; k < 3; ++k) {
    const float t1 = (-box.half[k] - o[k]) / d[k], t2 = (box.half[k] - o[k]) / d[k];
    near = std::max(near, std::min(t1, t2));
    far = std::min(far, std::max(t1, t2));
  }
  return near <= far && near > 0.f ? near : std::numeric_limits<float>::infinity();
}

struct Scene {
  plexus::Cloud cloud;               // camera frame, 640 × 480
  std::vector<std::uint32_t> labels; // 0 none, 1 table, 20 + k box k
};

// A table (world z = 0, 1.2 × 0.8 m, NaN beyond) seen from 0.8 m up and 0.8 m back, with boxes
// on it; a Kinect-like camera (f = 525 px).
Scene render(const std::vector<Box>& boxes) {
  const int w = 640, h = 480;
  const float f = 525.f, cx = 319.5f, cy = 239.5f;
  const Eigen::Vector3f eye(0.f, -0.5f, 1.0f), target(0.f, 0.05f, 0.05f);
  const Eigen::Vector3f forward = (target - eye).normalized();
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  Scene s;
  s.cloud.frame_id = "camera";
  s.cloud.points.resize(static_cast<std::size_t>(w) * h);
  s.cloud.points.width = w;
  s.cloud.points.height = h;
  s.cloud.points.is_dense = false;
  s.labels.assign(s.cloud.size(), 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3f ray((u - cx) / f, (v - cy) / f, 1.f);
      const Eigen::Vector3f dir = ray.x() * right + ray.y() * down + ray.z() * forward;
      float best = std::numeric_limits<float>::infinity();
      std::uint32_t label = 0;
      const float t_table = -eye.z() / dir.z();
      const Eigen::Vector3f on_table = eye + t_table * dir;
      if (t_table > 0.f && std::abs(on_table.x()) < 0.6f && std::abs(on_table.y()) < 0.4f) {
        best = t_table;
        label = 1;
      }
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        const float t = hit_box(boxes[k], eye, dir);
        if (t < best) {
          best = t;
          label = static_cast<std::uint32_t>(20 + k);
        }
      }
      pcl::PointXYZ& p = s.cloud.points[v * w + u];
      if (label == 0) {
        p.x = p.y = p.z = kNaN;
      } else {
        p.getVector3fMap() = best * ray;  // |ray| = |dir|: the same distance in camera axes
        s.labels[v * w + u] = label;
      }
    }
  return s;
}

// A small box turned by 0.6 rad touching the front face of a tall one with an edge, and a small
// box stacked on a wide one, turned by 0.3 rad.
std::vector<Box> touching_and_stacked() {
  const float yaw = 0.6f;
  const float reach = 0.05f * (std::cos(yaw) + std::sin(yaw));  // the small box's y extent
  return {{{-0.25f, 0.05f, 0.1f}, {0.08f, 0.08f, 0.1f}, 0.f},
          {{-0.25f, 0.05f - 0.08f - reach, 0.06f}, {0.05f, 0.05f, 0.06f}, yaw},
          {{0.08f, 0.05f, 0.06f}, {0.1f, 0.1f, 0.06f}, 0.f},
          {{0.08f, 0.05f, 0.17f}, {0.06f, 0.06f, 0.05f}, 0.7f}};
}

NormalRegionResult segment(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                           const NormalRegionOptions& options = {}) {
  NormalRegionWorkspace workspace;
  NormalRegionResult result;
  plexus::segmenters::segment_normal_regions(cloud, options, workspace, result);
  return result;
}

// The index of the cluster overlapping label's points with IoU > 0.5, or -1.
int matching_cluster(const std::vector<std::uint32_t>& labels, std::uint32_t label,
                     const ClusterList& clusters) {
  const auto size = static_cast<std::size_t>(std::count(labels.begin(), labels.end(), label));
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    std::size_t common = 0;
    for (int i : clusters[c]) common += labels[i] == label;
    if (static_cast<double>(common) / (clusters[c].size() + size - common) > 0.5)
      return static_cast<int>(c);
  }
  return -1;
}

void expect_well_formed(const pcl::PointCloud<pcl::PointXYZ>& cloud, const ClusterList& clusters,
                        std::size_t min_points) {
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    EXPECT_GE(clusters[c].size(), min_points);
    if (c > 0) {
      EXPECT_GE(clusters[c - 1].size(), clusters[c].size()) << "largest first";
    }
    EXPECT_TRUE(std::is_sorted(clusters[c].begin(), clusters[c].end()));
    for (int i : clusters[c]) {
      ASSERT_LT(static_cast<std::size_t>(i), cloud.size());
      ASSERT_TRUE(std::isfinite(cloud[i].x) && std::isfinite(cloud[i].y) &&
                  std::isfinite(cloud[i].z));
    }
  }
}

// ---- the algorithm ----------------------------------------------------------------------------

TEST(NormalRegion, SeparatesTouchingAndStackedBoxes) {
  const Scene scene = render(touching_and_stacked());
  const NormalRegionResult r = segment(scene.cloud.points);
  expect_well_formed(scene.cloud.points, r.objects, NormalRegionOptions{}.min_points);
  std::vector<int> matched;
  for (std::uint32_t label = 20; label < 24; ++label) {
    const int c = matching_cluster(scene.labels, label, r.objects);
    EXPECT_GE(c, 0) << "box " << label - 20 << " has no cluster of its own";
    matched.push_back(c);
  }
  std::sort(matched.begin(), matched.end());
  EXPECT_EQ(std::unique(matched.begin(), matched.end()), matched.end()) << "boxes merged";
  EXPECT_EQ(r.objects.size(), 4u);
  EXPECT_DOUBLE_EQ(frame_f1(scene.labels, r.objects, 1), 1.0);
  // The table is the one support; its plane, in the camera frame, faces the camera.
  ASSERT_EQ(r.planes.size(), 1u);
  const auto& plane = r.planes[0];
  EXPECT_NEAR(std::hypot(plane[0], plane[1], plane[2]), 1.0, 1e-9);
  EXPECT_GT(plane[3], 0.0) << "normal towards the sensor at the origin";
  EXPECT_NEAR(plane[3], 1.0, 0.005) << "the camera is 1 m above the table";
}

TEST(NormalRegion, NanPixelsAreNeverInClusters) {
  Scene scene = render(touching_and_stacked());
  // Holes across every box and the table, as a depth sensor leaves them.
  for (std::size_t i = 0; i < scene.cloud.size(); i += 7)
    scene.cloud.points[i].x = scene.cloud.points[i].y = scene.cloud.points[i].z = kNaN;
  const NormalRegionResult r = segment(scene.cloud.points);
  expect_well_formed(scene.cloud.points, r.objects, 1);
  EXPECT_GE(r.objects.size(), 4u);

  plexus::Cloud empty = scene.cloud;
  for (auto& p : empty.points) p.x = p.y = p.z = kNaN;
  const NormalRegionResult none = segment(empty.points);
  EXPECT_TRUE(none.objects.empty());
  EXPECT_TRUE(none.planes.empty());
  EXPECT_EQ(none.finite_points, 0u);
}

// Points every `step` over the visible (sensor-facing) faces of a box, and a table.
pcl::PointCloud<pcl::PointXYZ> sampled_scene(const std::vector<Box>& boxes,
                                             const Eigen::Vector3f& sensor, float step) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const auto add = [&](const Eigen::Vector3f& p) {
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  };
  for (float x = -0.4f; x <= 0.4f; x += step)
    for (float y = -0.3f; y <= 0.3f; y += step) {
      bool under_box = false;
      for (const Box& b : boxes)
        under_box |= std::abs(x - b.center.x()) < b.half.x() && std::abs(y - b.center.y()) < b.half.y();
      if (!under_box) add({x, y, 0.f});
    }
  for (const Box& b : boxes) {  // axis-aligned boxes standing on the table
    for (int axis = 0; axis < 3; ++axis)
      for (float sign : {-1.f, 1.f}) {
        if (axis == 2 && sign < 0.f) continue;  // the bottom face lies on the table
        Eigen::Vector3f normal = Eigen::Vector3f::Zero();
        normal[axis] = sign;
        const Eigen::Vector3f face = b.center + sign * b.half[axis] * normal;
        if (normal.dot(sensor - face) <= 0.f) continue;
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (float s1 = -b.half[a1]; s1 <= b.half[a1] + 1e-6f; s1 += step)
          for (float s2 = -b.half[a2]; s2 <= b.half[a2] + 1e-6f; s2 += step) {
            Eigen::Vector3f p = face;
            p[a1] += s1;
            p[a2] += s2;
            add(p);
          }
      }
  }
  cloud.sensor_origin_ = Eigen::Vector4f(sensor.x(), sensor.y(), sensor.z(), 0.f);
  return cloud;
}

TEST(NormalRegion, UnorganizedCloudUsesNeighbourhoodNormals) {
  const std::vector<Box> boxes = {{{-0.15f, 0.f, 0.1f}, {0.06f, 0.06f, 0.1f}, 0.f},
                                  {{0.15f, 0.05f, 0.05f}, {0.08f, 0.05f, 0.05f}, 0.f}};
  const pcl::PointCloud<pcl::PointXYZ> cloud =
      sampled_scene(boxes, Eigen::Vector3f(0.f, -0.8f, 0.8f), 0.005f);
  ASSERT_EQ(cloud.height, 1u);
  const NormalRegionResult r = segment(cloud);
  expect_well_formed(cloud, r.objects, NormalRegionOptions{}.min_points);
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_NEAR(std::abs(r.planes[0][2]), 1.0, 1e-3) << "the table z = 0";
  EXPECT_NEAR(r.planes[0][3], 0.0, 2e-3);
  EXPECT_GT(r.planes[0][2], 0.0) << "normal towards the sensor above the table";
  for (const auto& object : r.objects) {
    int box = -1;  // which box holds the cluster's points, all of them
    for (int i : object) {
      const Eigen::Vector3f p = cloud[i].getVector3fMap();
      int inside = -1;
      for (std::size_t k = 0; k < boxes.size(); ++k)
        if (((p - boxes[k].center).cwiseAbs() - boxes[k].half).maxCoeff() < 1e-4f)
          inside = static_cast<int>(k);
      ASSERT_GE(inside, 0) << "a table point in an object";
      if (box < 0) box = inside;
      ASSERT_EQ(inside, box) << "one cluster spans both boxes";
    }
    EXPECT_GT(object.size(), 500u) << "most of the box's visible faces";
  }
}

// ---- mosd_learn -------------------------------------------------------------------------------

// Fold A of the cross-validation (bench/tune_segmenters.py, docs/segmenters.md), held out:
// segmented with the parameters tuned on fold B, which are the defaults: mean F1 0.906. Two
// objects merge in learn25 and the pot of learn38 is cut up; the rest is found whole.
TEST(NormalRegionStage, KeepsItsScoreOnTheHeldOutFold) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  StageHarness stage("normal_region");
  double sum = 0.0;
  for (const char* scene : {"learn0", "learn10", "learn20", "learn25", "learn32", "learn38"}) {
    StageHarness source("pcd_sequence",
                        "{path: '" + (dir / (std::string(scene) + ".pcd")).string() + "'}");
    source.run();
    const auto cloud = source.output<plexus::Cloud>("cloud");
    const auto labels = source.output<plexus::Labels>("labels");
    ASSERT_TRUE(cloud && labels) << scene;
    stage.set_input("cloud", cloud);
    stage.run();
    const auto out = stage.output<plexus::Clusters>("clusters");
    ASSERT_TRUE(out);
    EXPECT_EQ(out->cloud, cloud);
    expect_well_formed(cloud->points, out->indices, NormalRegionOptions{}.min_points);
    EXPECT_GE(out->planes.size(), 1u) << "the table, " << scene;
    const double f1 = frame_f1(labels->values, out->indices, NormalRegionOptions{}.min_points);
    if (std::string(scene) != "learn25" && std::string(scene) != "learn38") {
      EXPECT_DOUBLE_EQ(f1, 1.0) << scene;
    }
    sum += f1;
  }
  EXPECT_NEAR(sum / 6, 0.906, 0.001);
  EXPECT_EQ(stage.results().series().at("clusters").values().size(), 6u);
  EXPECT_EQ(stage.results().series().at("supports").values().size(), 6u);
}

// ---- the stage ----------------------------------------------------------------------------------

TEST(NormalRegionStage, OutputsClustersOfTheInputCloud) {
  auto scene = render(touching_and_stacked());
  scene.cloud.stamp = 4.5;
  const auto cloud = std::make_shared<const plexus::Cloud>(scene.cloud);
  StageHarness stage("normal_region");
  stage.set_input<plexus::Cloud>("cloud", cloud);
  stage.run();
  const auto out = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->cloud, cloud) << "the input's shared pointer, not a copy";
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 4.5);
  EXPECT_EQ(out->indices.size(), 4u);
  EXPECT_EQ(out->planes.size(), 1u);
  EXPECT_EQ(stage.results().series().at("clusters").values(), std::vector<double>{4.0});
  EXPECT_EQ(stage.results().series().at("supports").values(), std::vector<double>{1.0});

  plexus::Cloud nothing;
  nothing.frame_id = "camera";
  stage.set_input("cloud", nothing);
  stage.run();
  const auto empty = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->indices.empty());
  EXPECT_EQ(stage.results().counters().at("frames_without_points"), 1);
}

TEST(NormalRegionStage, RejectsBadParameters) {
  EXPECT_NO_THROW(StageHarness("normal_region", "{smoothness: 0.2, window: 3, min_points: 50}"));
  for (const char* bad : {"{smoothness: -0.1}", "{smoothness: 2}", "{curvature: 0}",
                          "{support_fraction: 1.5}", "{window: 0}", "{min_points: 0}",
                          "{radius: -1}", "{depth_jump: 0}", "{concavity: x}",
                          "{no_such_param: 1}"})
    EXPECT_THROW(StageHarness("normal_region", bad), plexus::Error) << bad;
}

}  // namespace
}  // namespace plexus::segmenters
