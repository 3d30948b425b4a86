// skeleton_roi_test.cpp — eqs. 6–7 of seed 001: the grid method against the brute force, the
// strict boundary, NaN points, and the stage through StageHarness.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"
#include "skeleton_roi.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

plexus::SkeletonChain chain_of(const std::string& name, std::vector<Eigen::Vector3f> points) {
  plexus::SkeletonChain c;
  c.name = name;
  c.joints = {points.front(), points.back()};
  c.link_movable = {1};
  c.end_effector = points.back();
  c.points = std::move(points);
  c.point_link.assign(c.points.size(), 0);
  return c;
}

// Three random polylines of 4 links with m = 6 points per link, in a 1.5 m cube.
plexus::Skeleton random_skeleton(std::mt19937& rng) {
  std::uniform_real_distribution<float> coord(-0.75f, 0.75f);
  plexus::Skeleton s;
  s.frame_id = "camera";
  for (const char* name : {"left", "right", "torso"}) {
    Eigen::Vector3f a(coord(rng), coord(rng), coord(rng) + 1.5f);
    std::vector<Eigen::Vector3f> points;
    for (int link = 0; link < 4; ++link) {
      const Eigen::Vector3f b = a + 0.4f * Eigen::Vector3f(coord(rng), coord(rng), coord(rng));
      for (int j = 0; j < 6; ++j) points.push_back(a + (static_cast<float>(j) / 6.0f) * (b - a));
      a = b;
    }
    points.push_back(a);
    s.chains.push_back(chain_of(name, std::move(points)));
  }
  return s;
}

// Points in a 3 m cube around the skeleton, some NaN, some on the skeleton's points.
pcl::PointCloud<pcl::PointXYZ> random_cloud(std::mt19937& rng, const std::vector<Eigen::Vector3f>& x,
                                            std::size_t n) {
  std::uniform_real_distribution<float> coord(-1.5f, 1.5f);
  std::uniform_real_distribution<float> near(-0.05f, 0.05f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 97 == 0) {
      cloud.push_back(pcl::PointXYZ(nan, nan, nan));
    } else if (i % 89 == 0) {
      cloud.push_back(pcl::PointXYZ(x[i % x.size()].x(), x[i % x.size()].y(), x[i % x.size()].z()));
    } else if (i % 3 == 0) {
      const auto& q = x[i % x.size()];
      cloud.push_back(pcl::PointXYZ(q.x() + 8 * near(rng), q.y() + 8 * near(rng), q.z() + 8 * near(rng)));
    } else {
      cloud.push_back(pcl::PointXYZ(coord(rng), coord(rng), coord(rng) + 1.5f));
    }
  }
  return cloud;
}

void expect_same(const RoiPoints& fast, const RoiPoints& brute) {
  ASSERT_EQ(fast.index_of, brute.index_of);
  ASSERT_EQ(fast.points.size(), brute.points.size());
  EXPECT_EQ(fast.finite, brute.finite);
  for (std::size_t i = 0; i < fast.points.size(); ++i) {
    // Bitwise: the same float, not merely close.
    ASSERT_EQ(std::memcmp(&fast.distance[i], &brute.distance[i], sizeof(float)), 0)
        << "roi point " << i << ": " << fast.distance[i] << " vs " << brute.distance[i];
    ASSERT_EQ(fast.points[i].x, brute.points[i].x);
    ASSERT_EQ(fast.nearest[i], brute.nearest[i]) << "roi point " << i;
  }
}

// Both vector paths: AVX2 (where the CPU has it) and the baseline one.
class SkeletonRoiPaths : public plexus::testing::SimdPaths {};
INSTANTIATE_TEST_SUITE_P(Lanes, SkeletonRoiPaths, plexus::testing::kSimdPaths);

TEST_P(SkeletonRoiPaths, GridEqualsBruteForceOnRandomSkeletonsAndClouds) {
  std::mt19937 rng(7);
  SkeletonRoi roi(0.4f);
  RoiPoints fast, brute;
  std::size_t kept = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto skeleton = random_skeleton(rng);
    const auto x = skeleton_points(skeleton);
    auto cloud = random_cloud(rng, x, 20000);
    // Half the clouds in x order, as an organized cloud's rows are: long runs of points in
    // one cell, scanned a whole vector at a time.
    if (trial % 2 == 1)
      std::sort(cloud.begin(), cloud.end(),
                [](const pcl::PointXYZ& a, const pcl::PointXYZ& b) { return a.x < b.x; });
    const float r = (trial % 3 == 0) ? 0.4f : std::uniform_real_distribution<float>(0.02f, 0.9f)(rng);
    SkeletonRoi roi_r(r);
    roi_r.select(cloud, x, fast);
    skeleton_roi_brute_force(cloud, x, r, brute);
    expect_same(fast, brute);
    kept += brute.points.size();
    if (trial % 3 == 0) {  // the same object again: buffers reused across calls
      roi.select(cloud, x, fast);
      expect_same(fast, brute);
    }
  }
  EXPECT_GT(kept, 30u * 1000u) << "the random clouds must put many points in the ROI";
}

TEST(SkeletonRoi, TheBoundaryIsStrict) {
  // One x_k at the origin: a point at exactly r along x has d = r (sqrtf(r·r) = r) and is out
  // (eq. 7: d < r); one float below r is in.
  const float r = 0.4f;
  const std::vector<Eigen::Vector3f> x = {Eigen::Vector3f::Zero()};
  const float below = std::nextafter(r, 0.0f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(r, 0, 0));
  cloud.push_back(pcl::PointXYZ(0, -r, 0));
  cloud.push_back(pcl::PointXYZ(0, 0, below));
  cloud.push_back(pcl::PointXYZ(-below, 0, 0));
  cloud.push_back(pcl::PointXYZ(0.3f, 0.4f, 0));  // 0.5 m
  RoiPoints fast, brute;
  SkeletonRoi roi(r);
  roi.select(cloud, x, fast);
  skeleton_roi_brute_force(cloud, x, r, brute);
  EXPECT_EQ(brute.index_of, (std::vector<std::int32_t>{-1, -1, 0, 1, -1}));
  expect_same(fast, brute);
  EXPECT_EQ(fast.distance[0], below);
  EXPECT_GE(std::sqrt(std::nextafter(roi.squared_threshold(), 1.0f)), r);
  EXPECT_LT(std::sqrt(roi.squared_threshold()), r);
}

TEST(SkeletonRoi, DistanceIsToTheNearestPointOfAnyChain) {
  // seed 001, eq. 6: the minimum over all x_k of all chains, not per chain or to the segment.
  plexus::Skeleton s;
  s.chains.push_back(chain_of("left", {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0)}));
  s.chains.push_back(chain_of("right", {Eigen::Vector3f(0, 1, 0)}));
  const auto x = skeleton_points(s);
  ASSERT_EQ(x.size(), 3u);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0.5f, 0.3f, 0));  // 0.583 to x_0 and x_1: not the 0.3 to the segment
  cloud.push_back(pcl::PointXYZ(0, 0.9f, 0));     // 0.1 to right's point
  RoiPoints out;
  SkeletonRoi(0.7f).select(cloud, x, out);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_FLOAT_EQ(out.distance[0], std::sqrt(0.25f + 0.09f));
  EXPECT_NEAR(out.distance[1], 0.1f, 1e-6f);
  // The nearest x_k by index over all chains, the first of a tie: x_0 and x_1 are equally far
  // from the first point.
  EXPECT_EQ(out.nearest, (std::vector<std::uint32_t>{0, 2}));
}

TEST(SkeletonRoi, SkipsNonFinitePointsAndRefusesABadSkeleton) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(nan, 0, 0));
  cloud.push_back(pcl::PointXYZ(0, inf, 0));
  cloud.push_back(pcl::PointXYZ(0.1f, 0, 0));
  RoiPoints out;
  SkeletonRoi(0.4f).select(cloud, {Eigen::Vector3f::Zero()}, out);
  EXPECT_EQ(out.index_of, (std::vector<std::int32_t>{-1, -1, 0}));
  EXPECT_EQ(out.finite, 1u);

  plexus::Skeleton empty;
  EXPECT_THROW(skeleton_points(empty), plexus::Error);
  plexus::Skeleton bad;
  bad.chains.push_back(chain_of("left", {Eigen::Vector3f(0, nan, 0)}));
  EXPECT_THROW(skeleton_points(bad), plexus::Error);
}

// --- the stage ---

plexus::Cloud organized_cloud() {
  plexus::Cloud c;
  c.frame_id = "camera";
  c.stamp = 3.5;
  c.points.resize(4);
  c.points.width = 2;
  c.points.height = 2;
  c.points[0] = pcl::PointXYZ(0.1f, 0, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points[1] = pcl::PointXYZ(nan, nan, nan);
  c.points[2] = pcl::PointXYZ(2, 0, 1);
  c.points[3] = pcl::PointXYZ(0, 0.3f, 1);
  return c;
}

plexus::Skeleton one_point_skeleton(const std::string& frame) {
  plexus::Skeleton s;
  s.frame_id = frame;
  s.chains.push_back(chain_of("left", {Eigen::Vector3f(0, 0, 1)}));
  return s;
}

TEST(SkeletonRoiStage, OutputsTheRoiCloudIndexMapAndDistances) {
  StageHarness stage("skeleton_roi");
  stage.set_input("cloud", organized_cloud());
  stage.set_input("skeleton", one_point_skeleton("camera"));
  stage.run();
  const auto cloud = stage.output<plexus::Cloud>("cloud");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->size(), 2u);
  EXPECT_FALSE(cloud->organized());
  EXPECT_EQ(cloud->frame_id, "camera");
  EXPECT_EQ(cloud->stamp, 3.5);
  const auto map = stage.output<plexus::IndexMap>("index_map");
  EXPECT_EQ(map->target, (std::vector<std::int32_t>{0, -1, -1, 1}));
  EXPECT_EQ(map->target_size, 2u);
  const auto d = stage.output<plexus::PointScalars>("distance");
  ASSERT_EQ(d->values.size(), 2u);
  EXPECT_FLOAT_EQ(d->values[0], 0.1f);
  EXPECT_NEAR(d->values[1], 0.3f, 1e-6f);
  EXPECT_EQ(d->quantity, "distance to the skeleton");
  EXPECT_EQ(d->unit, "m");
  EXPECT_EQ(d->frame_id, "camera");
  EXPECT_EQ(d->stamp, 3.5);
  EXPECT_EQ(stage.results().series().at("roi_points").values(), std::vector<double>{2.0});
  EXPECT_EQ(stage.results().series().at("roi_fraction").values(), std::vector<double>{2.0 / 3.0});
}

// An empty ROI is what a wrong camera_from_robot gives: an error saying so, unless the
// pipeline accepts it with min_points: 0.
TEST(SkeletonRoiStage, AnEmptyRoiIsAnErrorUnlessMinPointsIsZero) {
  StageHarness strict("skeleton_roi", "{r_roi: 0.05}");
  strict.set_input("cloud", organized_cloud());
  strict.set_input("skeleton", one_point_skeleton("camera"));
  try {
    strict.run();
    FAIL() << "an empty ROI was accepted";
  } catch (const plexus::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("0 of the cloud's 3 finite points lie within r_roi = 0.05 m"),
              std::string::npos) << msg;
    EXPECT_NE(msg.find("check the transform from robot to camera"), std::string::npos) << msg;
  }
}

TEST(SkeletonRoiStage, RRoiSetsTheRadiusAndAnEmptyRoiIsZeroPoints) {
  StageHarness stage("skeleton_roi", "{r_roi: 0.05, min_points: 0}");
  stage.set_input("cloud", organized_cloud());
  stage.set_input("skeleton", one_point_skeleton("camera"));
  stage.run();
  EXPECT_EQ(stage.output<plexus::Cloud>("cloud")->size(), 0u);
  EXPECT_EQ(stage.output<plexus::IndexMap>("index_map")->target,
            (std::vector<std::int32_t>{-1, -1, -1, -1}));
  EXPECT_TRUE(stage.output<plexus::PointScalars>("distance")->values.empty());
  EXPECT_EQ(stage.results().counters().at("frames_with_empty_roi"), 1);
}

TEST(SkeletonRoiStage, AFrameMismatchIsAnError) {
  StageHarness stage("skeleton_roi");
  stage.set_input("cloud", organized_cloud());
  stage.set_input("skeleton", one_point_skeleton("base"));
  try {
    stage.run();
    FAIL() << "expected an error";
  } catch (const plexus::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'base'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'camera'"), std::string::npos) << msg;
  }
}

TEST(SkeletonRoiStage, AnEmptySkeletonIsAnErrorNamingThePort) {
  StageHarness stage("skeleton_roi");
  stage.set_input("cloud", organized_cloud());
  plexus::Skeleton empty;
  empty.frame_id = "camera";
  stage.set_input("skeleton", empty);
  try {
    stage.run();
    FAIL() << "expected an error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'skeleton'"), std::string::npos) << e.what();
  }
}

TEST(SkeletonRoiStage, RefusesAnRRoiOutOfRange) {
  EXPECT_THROW(StageHarness("skeleton_roi", "{r_roi: 0}"), plexus::Error);
  EXPECT_THROW(StageHarness("skeleton_roi", "{r_roi: -1}"), plexus::Error);
}

}  // namespace
}  // namespace plexus::filters
