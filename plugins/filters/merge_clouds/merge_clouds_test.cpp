// merge_clouds_test.cpp — merge_clouds on clouds built here: known points through known mounts,
// the index maps' round trip, seed 002's two cameras seeing one floor, and the errors.
//
//   ninja -C build merge_clouds_test && build/plugins/filters/merge_clouds/merge_clouds_test
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "merge_clouds.hpp"
#include "plexus/camera_mount.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

const float kNaN = std::numeric_limits<float>::quiet_NaN();

plexus::Cloud cloud_of(std::initializer_list<pcl::PointXYZ> points, double stamp = 1.0) {
  plexus::Cloud c;
  c.frame_id = "camera";
  c.stamp = stamp;
  for (const auto& p : points) c.points.push_back(p);
  return c;
}

void expect_point(const pcl::PointXYZ& p, double x, double y, double z) {
  EXPECT_NEAR(p.x, x, 1e-5);
  EXPECT_NEAR(p.y, y, 1e-5);
  EXPECT_NEAR(p.z, z, 1e-5);
}

// Camera 0 one metre forward looking ahead; camera 1 at the origin looking straight down.
const char* kTwoMounts = "{mount_0: [1, 0, 0, 0, 0, 0], mount_1: [0, 0, 0, 0, 90, 0]}";

TEST(MergeClouds, PointsLandWhereTheMountsPutThem) {
  StageHarness merge("merge_clouds", kTwoMounts);
  // Optical frame: x right, y down, z forward.
  merge.set_input("cloud_0", cloud_of({pcl::PointXYZ(0, 0, 2), pcl::PointXYZ(kNaN, kNaN, kNaN),
                                       pcl::PointXYZ(1, 0, 2), pcl::PointXYZ(0, 0.5f, 3)}));
  merge.set_input("cloud_1", cloud_of({pcl::PointXYZ(0, 0, 1.5f), pcl::PointXYZ(0, 0.5f, 1.5f),
                                       pcl::PointXYZ(0.25f, kNaN, 1)}));
  merge.run();
  const auto out = merge.output<plexus::Cloud>("cloud");
  ASSERT_EQ(out->size(), 5u);
  EXPECT_EQ(out->frame_id, "head");
  EXPECT_FALSE(out->organized());
  // Camera 0: forward is +x, right is -y, down is -z, all from x = 1.
  expect_point(out->points[0], 3, 0, 0);
  expect_point(out->points[1], 3, -1, 0);
  expect_point(out->points[2], 4, 0, -0.5);
  // Camera 1 looks down: its forward is -z, its down (top of the image) is -x.
  expect_point(out->points[3], 0, 0, -1.5);
  expect_point(out->points[4], -0.5, 0, -1.5);
  const auto map0 = merge.output<plexus::IndexMap>("index_map_0");
  const auto map1 = merge.output<plexus::IndexMap>("index_map_1");
  EXPECT_EQ(map0->target, (std::vector<std::int32_t>{0, -1, 1, 2}));
  EXPECT_EQ(map1->target, (std::vector<std::int32_t>{3, 4, -1}));
  EXPECT_EQ(map0->target_size, 5u);
  EXPECT_EQ(map1->target_size, 5u);
  EXPECT_FALSE(merge.has_output("index_map_2"));
  EXPECT_EQ(merge.results().series().at("dropped").values(), std::vector<double>{2.0});
}

// Seed 002, II: 320 x 240 pixels per camera, ~58° x 45° field of view. A pixel's ray from the
// camera mounted at `head_from_camera` hits the floor `height` below the head, or NaN.
plexus::Cloud floor_view(const Eigen::Isometry3d& head_from_camera, double height) {
  plexus::Cloud c;
  c.frame_id = "camera";
  c.points.width = 320;
  c.points.height = 240;
  c.points.resize(320 * 240);
  const double f = 285.0, cx = 159.5, cy = 119.5;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d ray((u - cx) / f, (v - cy) / f, 1.0);
      const Eigen::Vector3d dir = head_from_camera.linear() * ray;
      const double t = (-height - head_from_camera.translation().z()) / dir.z();
      auto& p = c.points.points[v * 320 + u];
      if (dir.z() < 0 && t * ray.norm() < 6.0) {
        p = pcl::PointXYZ(float(t * ray.x()), float(t * ray.y()), float(t));
      } else {
        p = pcl::PointXYZ(kNaN, kNaN, kNaN);
      }
    }
  return c;
}

TEST(MergeClouds, SeedTwoCamerasSeeOneFloorAndTheMapsRoundTrip) {
  StageHarness merge("merge_clouds");  // the defaults: seed 002's two Xtions
  const auto upper = plexus::camera_mount({0, 0, 0.03}, {0, 7.5, 0});
  const auto lower = plexus::camera_mount({0, 0, -0.03}, {0, 52.5, 0});
  const plexus::Cloud c0 = floor_view(upper, 1.2), c1 = floor_view(lower, 1.2);
  merge.set_input("cloud_0", c0);
  merge.set_input("cloud_1", c1);
  merge.run();
  const auto out = merge.output<plexus::Cloud>("cloud");
  ASSERT_GT(out->size(), 320u * 240u);  // the lower camera sees floor everywhere
  for (const auto& p : out->points) ASSERT_NEAR(p.z, -1.2, 1e-4);
  const plexus::Cloud* inputs[] = {&c0, &c1};
  const Eigen::Isometry3d mounts[] = {upper, lower};
  std::size_t mapped = 0;
  for (int k = 0; k < 2; ++k) {
    const auto map = merge.output<plexus::IndexMap>("index_map_" + std::to_string(k));
    ASSERT_EQ(map->target.size(), inputs[k]->size());
    for (std::size_t i = 0; i < map->target.size(); ++i) {
      const auto& p = inputs[k]->points[i];
      if (map->target[i] < 0) {
        EXPECT_TRUE(std::isnan(p.z));
        continue;
      }
      ++mapped;
      const Eigen::Vector3d expected = mounts[k] * Eigen::Vector3d(p.x, p.y, p.z);
      const auto& q = out->points[map->target[i]];
      ASSERT_NEAR(q.x, expected.x(), 1e-4);
      ASSERT_NEAR(q.y, expected.y(), 1e-4);
    }
  }
  EXPECT_EQ(mapped, out->size());
}

TEST(MergeClouds, AThirdCameraNeedsItsMount) {
  StageHarness merge("merge_clouds");
  merge.set_input("cloud_0", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  merge.set_input("cloud_1", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  merge.set_input("cloud_2", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  try {
    merge.run();
    FAIL() << "a cloud_2 without mount_2 was merged";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mount_2 is not set"), std::string::npos) << e.what();
  }
}

TEST(MergeClouds, AnOptionalCameraLeftEmptyGivesAnEmptyMap) {
  StageHarness merge("merge_clouds", "{mount_2: [0, 0, 0, 0, 90, 0]}");
  merge.set_input("cloud_0", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  merge.set_input("cloud_1", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  merge.run();
  EXPECT_EQ(merge.output<plexus::Cloud>("cloud")->size(), 2u);
  const auto map2 = merge.output<plexus::IndexMap>("index_map_2");
  EXPECT_TRUE(map2->target.empty());
  EXPECT_EQ(map2->target_size, 2u);
}

TEST(MergeClouds, RefusesACloudInAnotherFrameThanItsMount) {
  StageHarness merge("merge_clouds", "{camera_frame_1: lower_camera}");
  merge.set_input("cloud_0", cloud_of({pcl::PointXYZ(0, 0, 1)}));
  merge.set_input("cloud_1", cloud_of({pcl::PointXYZ(0, 0, 1)}));  // frame "camera"
  try {
    merge.run();
    FAIL() << "a cloud in the wrong frame was merged";
  } catch (const plexus::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'cloud_1' is in frame 'camera' but mount_1 places frame "
                        "'lower_camera'"),
              std::string::npos)
        << what;
  }
}

TEST(MergeClouds, RefusesNaNMountsAndShortMounts) {
  const std::string nan = plexus::testing::params_error("merge_clouds",
                                                        "{mount_1: [0, 0, .nan, 0, 45, 0]}");
  // The parameter reader refuses a NaN before configure() sees it (read_config checks again).
  EXPECT_NE(nan.find("parameter 'mount_1': list elements must be numbers"), std::string::npos)
      << nan;
  const std::string shorter = plexus::testing::params_error("merge_clouds",
                                                            "{mount_0: [0, 0, 0, 0, 45]}");
  EXPECT_NE(shorter.find("mount_0"), std::string::npos) << shorter;
  EXPECT_EQ(plexus::testing::params_error("merge_clouds", "{frame: base}"), "");
}

}  // namespace
}  // namespace plexus::filters
