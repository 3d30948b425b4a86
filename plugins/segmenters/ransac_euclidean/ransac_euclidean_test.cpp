// ransac_euclidean_test.cpp — plane removal, exact clustering against PCL, and the stage.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/SVD>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>

#include "euclidean_clustering.hpp"
#include "plane_removal.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::segmenters {
namespace {

using plexus::segmenters::ClusterOptions;
using plexus::segmenters::PlaneRemovalOptions;
using plexus::testing::StageHarness;
using PointCloud = pcl::PointCloud<pcl::PointXYZ>;
using ClusterList = std::vector<std::vector<int>>;

constexpr double kPi = 3.14159265358979323846;

// ---- scenes ---------------------------------------------------------------------------------

std::shared_ptr<PointCloud> voxelized(const PointCloud& cloud, float leaf) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(std::make_shared<PointCloud>(cloud));
  grid.setLeafSize(leaf, leaf, leaf);
  auto out = std::make_shared<PointCloud>();
  grid.filter(*out);
  out->sensor_origin_ = cloud.sensor_origin_;
  return out;
}

// Frame `frame` of the lola recording in the world frame, voxelized at 1 cm. params.txt holds per
// frame t (3) and, row by row, the matrix mapping world axes into camera axes: world from camera
// is its transpose, orthonormalised (see ../shared/data/README.md).
std::shared_ptr<PointCloud> lola_world_frame(const std::filesystem::path& dir, int frame) {
  PointCloud camera;
  std::ostringstream name;
  name << "cloud_000" << frame << ".pcd";
  if (pcl::io::loadPCDFile((dir / name.str()).string(), camera) != 0) return nullptr;
  std::ifstream params(dir / "params.txt");
  std::string line;
  int row = -1;
  while (std::getline(params, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (++row == frame) break;
  }
  std::istringstream values(line);
  Eigen::Vector3d t;
  Eigen::Matrix3d camera_from_world_axes;
  values >> t.x() >> t.y() >> t.z();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) values >> camera_from_world_axes(r, c);
  if (!values) return nullptr;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(camera_from_world_axes.transpose(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3f rotation = (svd.matrixU() * svd.matrixV().transpose()).cast<float>();
  const Eigen::Vector3f translation = t.cast<float>();
  PointCloud world = camera;
  for (auto& p : world) p.getVector3fMap() = rotation * p.getVector3fMap() + translation;
  world.sensor_origin_ = Eigen::Vector4f(translation.x(), translation.y(), translation.z(), 0.f);
  return voxelized(world, 0.01f);
}

const std::vector<std::shared_ptr<PointCloud>>& lola_frames(const std::filesystem::path& dir) {
  static const std::vector<std::shared_ptr<PointCloud>> frames = [&] {
    std::vector<std::shared_ptr<PointCloud>> f;
    for (int i = 0; i < 4; ++i) f.push_back(lola_world_frame(dir, i));
    return f;
  }();
  return frames;
}

// 20 frames of the synthetic lola_walk source over 6.7 s, through to_world and voxel_grid (1 cm),
// exactly as pipelines/lola.yaml chains them. Each entry: the organized world cloud and the
// voxelized one.
struct SyntheticFrame {
  std::shared_ptr<const plexus::Cloud> organized_world;
  std::shared_ptr<const plexus::Cloud> voxels;
};
const std::vector<SyntheticFrame>& synthetic_frames() {
  static const std::vector<SyntheticFrame> frames = [] {
    std::vector<SyntheticFrame> f;
    StageHarness source("synthetic", "{frames: 20, rate_hz: 3}");
    StageHarness to_world("to_world");
    StageHarness voxel("voxel_grid", "{leaf: 0.01}");
    for (;;) {
      source.run();
      if (source.ended()) break;
      to_world.set_input("cloud", source.output<plexus::Cloud>("cloud"));
      to_world.set_input("pose", source.output<plexus::Pose>("pose"));
      to_world.run();
      voxel.set_input("cloud", to_world.output<plexus::Cloud>("cloud"));
      voxel.run();
      f.push_back({to_world.output<plexus::Cloud>("cloud"), voxel.output<plexus::Cloud>("cloud")});
    }
    return f;
  }();
  return frames;
}

// Points on a regular grid of spacing `step` over the rectangle origin + [0, u] × [0, v].
void add_grid(PointCloud& cloud, const Eigen::Vector3f& origin, const Eigen::Vector3f& u,
              const Eigen::Vector3f& v, float step) {
  const int nu = static_cast<int>(u.norm() / step);
  const int nv = static_cast<int>(v.norm() / step);
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector3f p = origin + u * (static_cast<float>(i) / nu) +
                                v * (static_cast<float>(j) / nv);
      cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
}

// The surface of an axis-aligned box, sampled at `step`.
void add_box(PointCloud& cloud, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float step) {
  const Eigen::Vector3f e = hi - lo;
  const Eigen::Vector3f x(e.x(), 0, 0), y(0, e.y(), 0), z(0, 0, e.z());
  add_grid(cloud, lo, x, y, step);
  add_grid(cloud, lo + z, x, y, step);
  add_grid(cloud, lo, x, z, step);
  add_grid(cloud, lo + y, x, z, step);
  add_grid(cloud, lo, y, z, step);
  add_grid(cloud, lo + x, y, z, step);
}

// A floor z = 0 (3 m × 2 m), two boxes standing on it, their tops too far apart in height for a
// plane within 10° of horizontal to hold both; points every 1 cm, offset by 5 mm in z so that
// none lies exactly on the 2 cm inlier boundary.
PointCloud floor_and_boxes() {
  PointCloud c;
  add_grid(c, {0.5f, -1.f, 0.f}, {3.f, 0, 0}, {0, 2.f, 0}, 0.01f);
  add_box(c, {1.0f, -0.5f, 0.005f}, {1.3f, -0.2f, 0.305f}, 0.01f);
  add_box(c, {2.0f, 0.3f, 0.005f}, {2.2f, 0.6f, 0.605f}, 0.01f);
  c.sensor_origin_ = Eigen::Vector4f(0.f, 0.f, 1.7f, 0.f);
  return c;
}

// Angle, in degrees, between a plane's normal and +z.
double tilt_degrees(const std::array<double, 4>& plane) {
  return std::acos(std::clamp(plane[2], -1.0, 1.0)) * 180.0 / kPi;
}

// ---- clustering: the fast method equals PCL's EuclideanClusterExtraction ---------------------

ClusterList fast_clusters(const PointCloud& cloud, const std::vector<int>& indices,
                          const ClusterOptions& o) {
  return plexus::segmenters::euclidean_clusters(cloud, indices, o);
}
ClusterList pcl_clusters(const std::shared_ptr<const PointCloud>& cloud,
                         const std::vector<int>& indices, const ClusterOptions& o) {
  return plexus::segmenters::euclidean_clusters_pcl(cloud, indices, o);
}

// Compares the two clusterings of `indices` at `tolerance`: without limits, and with limits that
// drop both the smallest and the largest clusters. Returns the number of unlimited clusters.
std::size_t expect_same_clusters(const std::shared_ptr<const PointCloud>& cloud,
                                 const std::vector<int>& indices, double tolerance,
                                 const std::string& where) {
  ClusterOptions all;
  all.tolerance = tolerance;
  all.min_points = 1;
  all.max_points = std::numeric_limits<std::size_t>::max();
  const ClusterList fast_all = fast_clusters(*cloud, indices, all);
  EXPECT_EQ(fast_all, pcl_clusters(cloud, indices, all)) << where << ", no limits";
  std::size_t points = 0;
  for (const auto& c : fast_all) points += c.size();
  EXPECT_EQ(points, indices.size()) << where << ": every point is in one cluster";
  if (fast_all.size() < 3) return fast_all.size();

  // Limits between the sizes of the largest, a middle and the smallest clusters.
  ClusterOptions limited = all;
  limited.max_points = fast_all[0].size() - 1;
  limited.min_points = std::max<std::size_t>(2, fast_all[fast_all.size() / 2].size());
  if (limited.min_points > limited.max_points) limited.min_points = limited.max_points;
  const ClusterList fast_limited = fast_clusters(*cloud, indices, limited);
  EXPECT_LT(fast_limited.size(), fast_all.size()) << where << ": the limits drop clusters";
  for (const auto& c : fast_limited) {
    EXPECT_GE(c.size(), limited.min_points) << where;
    EXPECT_LE(c.size(), limited.max_points) << where;
  }
  EXPECT_EQ(fast_limited, pcl_clusters(cloud, indices, limited))
      << where << ", limits " << limited.min_points << ".." << limited.max_points;
  return fast_all.size();
}

const double kTolerances[] = {0.01, 0.02, 0.03, 0.05};

TEST(EuclideanClusters, EqualPclOnTheLolaRecording) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
  const auto& frames = lola_frames(dir);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(frames[f]) << "cannot read lola frame " << f;
    PlaneRemovalOptions planes;
    planes.axis = Eigen::Vector3d::UnitZ();
    const auto removed = plexus::segmenters::remove_planes(*frames[f], planes);
    ASSERT_GE(removed.planes.size(), 1u);
    ASSERT_GT(removed.remaining.size(), 1000u);
    for (const double tolerance : kTolerances) {
      const std::string where =
          "lola frame " + std::to_string(f) + ", tolerance " + std::to_string(tolerance);
      EXPECT_GE(expect_same_clusters(frames[f], removed.remaining, tolerance, where), 3u)
          << where;
    }
  }
}

TEST(EuclideanClusters, EqualPclOnSyntheticFrames) {
  const auto& frames = synthetic_frames();
  ASSERT_EQ(frames.size(), 20u);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto cloud = std::shared_ptr<const PointCloud>(frames[f].voxels,
                                                         &frames[f].voxels->points);
    const auto removed = plexus::segmenters::remove_planes(*cloud, PlaneRemovalOptions{});
    ASSERT_GE(removed.planes.size(), 1u);
    for (const double tolerance : kTolerances) {
      const std::string where =
          "synthetic frame " + std::to_string(f) + ", tolerance " + std::to_string(tolerance);
      EXPECT_GE(expect_same_clusters(cloud, removed.remaining, tolerance, where), 3u) << where;
    }
  }
}

// Points on a lattice whose spacing is the tolerance itself, in float: every neighbour pair sits
// on the boundary of PCL's criterion (float distance² < float radius²), which rounding decides
// one way or the other, pair by pair. A shifted, jittered lattice adds near-boundary pairs.
TEST(EuclideanClusters, EqualPclOnTheToleranceBoundary) {
  for (const double tolerance : kTolerances) {
    auto cloud = std::make_shared<PointCloud>();
    const float step = static_cast<float>(tolerance);
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j)
        for (int k = 0; k < 3; ++k)
          cloud->push_back(pcl::PointXYZ(1.37f + i * step, -0.71f + j * step, 0.2f + k * step));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> jitter(-0.02f * step, 0.02f * step);
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j)
        cloud->push_back(pcl::PointXYZ(5.0f + i * step * 1.001f + jitter(rng),
                                       2.0f + j * step * 0.999f + jitter(rng), -1.0f));
    std::vector<int> all(cloud->size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    expect_same_clusters(cloud, all, tolerance,
                         "lattice at tolerance " + std::to_string(tolerance));
  }
}

// Dense random blobs: many cells, pairs at every distance around the tolerance.
TEST(EuclideanClusters, EqualPclOnRandomBlobs) {
  std::mt19937 rng(3);
  std::normal_distribution<float> spread(0.0f, 0.05f);
  std::uniform_real_distribution<float> centre(-1.0f, 1.0f);
  auto cloud = std::make_shared<PointCloud>();
  for (int blob = 0; blob < 40; ++blob) {
    const Eigen::Vector3f c(centre(rng), centre(rng), centre(rng));
    const int n = 10 + blob * 20;
    for (int i = 0; i < n; ++i)
      cloud->push_back(
          pcl::PointXYZ(c.x() + spread(rng), c.y() + spread(rng), c.z() + spread(rng)));
  }
  std::vector<int> every_other;
  for (std::size_t i = 0; i < cloud->size(); i += 2) every_other.push_back(static_cast<int>(i));
  for (const double tolerance : kTolerances)
    expect_same_clusters(cloud, every_other, tolerance,
                         "random blobs at tolerance " + std::to_string(tolerance));
}

// Sparse uniform points near the percolation threshold (1 to 3 neighbours each): long chains,
// and many cells whose points are connected only through other cells, or not at all.
TEST(EuclideanClusters, EqualPclOnSparseUniformPoints) {
  std::mt19937 rng(11);
  for (const double tolerance : kTolerances) {
    const float side = static_cast<float>(tolerance * 22.0);  // 0.36 points per tolerance³
    std::uniform_real_distribution<float> coordinate(-side / 2, side / 2);
    auto cloud = std::make_shared<PointCloud>();
    for (int i = 0; i < 4000; ++i)
      cloud->push_back(pcl::PointXYZ(coordinate(rng), coordinate(rng), coordinate(rng)));
    const auto all = plexus::segmenters::finite_indices(*cloud);
    EXPECT_GE(expect_same_clusters(cloud, all, tolerance,
                                   "sparse points at tolerance " + std::to_string(tolerance)),
              100u);
  }
}

TEST(EuclideanClusters, SkipsNonFinitePointsAndKeepsTheOrder) {
  PointCloud cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.push_back(pcl::PointXYZ(0.f, 0.f, 0.f));     // 0: cluster A
  cloud.push_back(pcl::PointXYZ(nan, nan, nan));     // 1: skipped
  cloud.push_back(pcl::PointXYZ(1.f, 0.f, 0.f));     // 2: cluster B
  cloud.push_back(pcl::PointXYZ(0.02f, 0.f, 0.f));   // 3: cluster A
  cloud.push_back(pcl::PointXYZ(1.01f, 0.f, 0.f));   // 4: cluster B
  cloud.push_back(pcl::PointXYZ(1.02f, 0.f, 0.01f)); // 5: cluster B
  cloud.push_back(pcl::PointXYZ(5.f, 5.f, 5.f));     // 6: alone
  ClusterOptions o;
  o.tolerance = 0.03;
  o.min_points = 1;
  const std::vector<int> all = {0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(fast_clusters(cloud, all, o), (ClusterList{{2, 4, 5}, {0, 3}, {6}}));
  o.min_points = 2;
  o.max_points = 2;
  EXPECT_EQ(fast_clusters(cloud, all, o), (ClusterList{{0, 3}}));
  EXPECT_TRUE(fast_clusters(cloud, {1}, o).empty());
  EXPECT_TRUE(fast_clusters(cloud, {}, o).empty());
}

TEST(EuclideanClusters, RefusesBadInput) {
  PointCloud cloud;
  cloud.push_back(pcl::PointXYZ(0.f, 0.f, 0.f));
  cloud.push_back(pcl::PointXYZ(1e5f, 0.f, 0.f));
  ClusterOptions o;
  o.tolerance = 0.0;
  EXPECT_THROW(fast_clusters(cloud, {0}, o), plexus::Error);
  o.tolerance = 0.01;
  EXPECT_THROW(fast_clusters(cloud, {0, 5}, o), plexus::Error);  // index outside the cloud
  try {
    fast_clusters(cloud, {0, 1}, o);  // 100 km at 1 cm: more cells than the key holds
    ADD_FAILURE() << "no error for a cloud spanning 100 km at 1 cm";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("span"), std::string::npos) << e.what();
  }
}

// ---- plane removal --------------------------------------------------------------------------

TEST(PlaneRemoval, FindsTheSyntheticFloor) {
  for (const auto& frame : synthetic_frames()) {
    for (const bool with_axis : {false, true}) {
      PlaneRemovalOptions o;
      if (with_axis) o.axis = Eigen::Vector3d::UnitZ();
      const auto r = plexus::segmenters::remove_planes(frame.voxels->points, o);
      ASSERT_GE(r.planes.size(), 1u);
      EXPECT_LT(tilt_degrees(r.planes[0]), 2.0);
      EXPECT_NEAR(r.planes[0][3], 0.0, 0.01);
      EXPECT_GT(r.plane_points[0], frame.voxels->size() / 2);
    }
  }
}

TEST(PlaneRemoval, PclMethodFindsTheSyntheticFloorToo) {
  const auto& frame = synthetic_frames()[5];
  const auto r = plexus::segmenters::remove_planes_pcl(
      std::shared_ptr<const PointCloud>(frame.voxels, &frame.voxels->points), {});
  ASSERT_GE(r.planes.size(), 1u);
  EXPECT_LT(tilt_degrees(r.planes[0]), 2.0);
  EXPECT_NEAR(r.planes[0][3], 0.0, 0.01);
}

// Floor (2 m × 1 m), a larger wall x = 2.5 (2 m × 1.5 m) and a box: the wall is the largest
// plane.
PointCloud floor_wall_box() {
  PointCloud c;
  add_grid(c, {0.5f, -0.5f, 0.f}, {2.f, 0, 0}, {0, 1.f, 0}, 0.01f);
  add_grid(c, {2.5f, -1.f, 0.005f}, {0, 2.f, 0}, {0, 0, 1.5f}, 0.01f);
  add_box(c, {1.0f, -0.2f, 0.035f}, {1.2f, 0.f, 0.235f}, 0.01f);
  c.sensor_origin_ = Eigen::Vector4f(0.f, 0.f, 1.5f, 0.f);
  return c;
}

// The points of `indices` on the wall (x = 2.5) above the floor's inlier band.
std::size_t wall_points(const PointCloud& c, const std::vector<int>& indices) {
  return static_cast<std::size_t>(std::count_if(indices.begin(), indices.end(), [&](int i) {
    return c[i].x > 2.49f && c[i].z > 0.03f;
  }));
}

TEST(PlaneRemoval, AnAxisKeepsTheWall) {
  const PointCloud cloud = floor_wall_box();
  const std::size_t wall = wall_points(cloud, plexus::segmenters::finite_indices(cloud));
  ASSERT_GT(wall, 20000u);
  PlaneRemovalOptions o;
  o.max_planes = 1;
  const auto free = plexus::segmenters::remove_planes(cloud, o);
  ASSERT_EQ(free.planes.size(), 1u);
  EXPECT_NEAR(std::abs(free.planes[0][0]), 1.0, 1e-3) << "without an axis the wall goes first";
  EXPECT_EQ(wall_points(cloud, free.remaining), 0u);

  o.axis = Eigen::Vector3d(0, 0, 2);  // any length
  o.eps_angle = 0.1;
  o.max_planes = 3;
  o.min_plane_fraction = 0.05;
  const auto floors = plexus::segmenters::remove_planes(cloud, o);
  ASSERT_GE(floors.planes.size(), 1u);
  // The floor, its normal towards the sensor (+z); the refit is pulled a little by the lowest
  // rows of the wall and the box, which lie within the threshold.
  EXPECT_LT(tilt_degrees(floors.planes[0]), 0.1);
  EXPECT_NEAR(floors.planes[0][3], 0.0, 2e-3);
  for (const auto& p : floors.planes) EXPECT_LT(tilt_degrees(p), 0.1 * 180 / kPi);
  EXPECT_EQ(wall_points(cloud, floors.remaining), wall) << "the wall stays";

  const auto pcl_floors = plexus::segmenters::remove_planes_pcl(
      std::make_shared<const PointCloud>(cloud), o);
  ASSERT_GE(pcl_floors.planes.size(), 1u);
  EXPECT_LT(tilt_degrees(pcl_floors.planes[0]), 0.1);
  EXPECT_EQ(wall_points(cloud, pcl_floors.remaining), wall);
}

// The top of a wide flat box is most of what is left once the floor is gone, but a small part
// of the cloud: it is an obstacle, not a supporting plane.
TEST(PlaneRemoval, ABoxTopIsNoSupportingPlaneOnceTheFloorIsGone) {
  PointCloud cloud;
  add_grid(cloud, {0.5f, -1.f, 0.f}, {3.f, 0, 0}, {0, 2.f, 0}, 0.01f);
  add_box(cloud, {1.0f, -0.5f, 0.005f}, {2.0f, 0.5f, 0.105f}, 0.01f);
  cloud.sensor_origin_ = Eigen::Vector4f(0.f, 0.f, 1.7f, 0.f);
  std::size_t raised = 0, top = 0;
  for (const auto& p : cloud) {
    raised += p.z > 0.05f;
    top += p.z > 0.1f;
  }
  ASSERT_GT(top, raised / 2) << "the top must be most of what the floor leaves";
  PlaneRemovalOptions o;
  o.axis = Eigen::Vector3d(0, 0, 1);
  o.eps_angle = 0.1;
  o.max_planes = 2;
  o.min_plane_fraction = 0.2;
  ASSERT_LT(double(top), o.min_plane_fraction * double(cloud.size()));
  for (const bool pcl : {false, true}) {
    const auto r = pcl ? plexus::segmenters::remove_planes_pcl(
                             std::make_shared<const PointCloud>(cloud), o)
                       : plexus::segmenters::remove_planes(cloud, o);
    ASSERT_EQ(r.planes.size(), 1u) << (pcl ? "pcl" : "fast");
    std::size_t kept_raised = 0;
    for (int i : r.remaining) kept_raised += cloud[static_cast<std::size_t>(i)].z > 0.05f;
    EXPECT_EQ(kept_raised, raised) << (pcl ? "pcl" : "fast");
  }
}

TEST(PlaneRemoval, MinPlaneFractionStopsTheLoop) {
  const PointCloud cloud = floor_and_boxes();  // the floor is 82 % of the points
  const std::size_t n = cloud.size();
  PlaneRemovalOptions o;
  o.max_planes = 10;
  o.min_plane_fraction = 0.9;
  const auto none = plexus::segmenters::remove_planes(cloud, o);
  EXPECT_TRUE(none.planes.empty());
  EXPECT_EQ(none.remaining.size(), n);

  o.min_plane_fraction = 0.5;  // the floor, then no plane holds half of the boxes
  const auto floor = plexus::segmenters::remove_planes(cloud, o);
  ASSERT_EQ(floor.planes.size(), 1u);
  EXPECT_LT(tilt_degrees(floor.planes[0]), 0.1);
  EXPECT_EQ(floor.remaining.size() + floor.plane_points[0], n);

  o.min_plane_fraction = 0.0;  // and without a limit, faces of the boxes go too
  EXPECT_EQ(plexus::segmenters::remove_planes(cloud, o).planes.size(), 10u);
}

TEST(PlaneRemoval, MaxPlanesLimitsTheLoop) {
  const PointCloud cloud = floor_wall_box();
  PlaneRemovalOptions o;
  o.min_plane_fraction = 0.0;
  for (int max_planes : {0, 1, 2, 4}) {
    o.max_planes = max_planes;
    const auto r = plexus::segmenters::remove_planes(cloud, o);
    EXPECT_EQ(r.planes.size(), static_cast<std::size_t>(max_planes));
    EXPECT_EQ(r.plane_points.size(), r.planes.size());
  }
}

TEST(PlaneRemoval, IsDeterministicForASeed) {
  const auto& frame = synthetic_frames()[7].voxels->points;
  PlaneRemovalOptions o;
  o.max_planes = 3;
  o.min_plane_fraction = 0.0;
  o.seed = 42;
  const auto a = plexus::segmenters::remove_planes(frame, o);
  plexus::segmenters::PlaneRemovalWorkspace workspace;
  const auto b = plexus::segmenters::remove_planes(frame, o, &workspace);
  const auto c = plexus::segmenters::remove_planes(frame, o, &workspace);
  EXPECT_EQ(a.planes, b.planes);
  EXPECT_EQ(a.remaining, b.remaining);
  EXPECT_EQ(a.planes, c.planes);
  EXPECT_EQ(a.plane_points, c.plane_points);
  o.seed = 43;  // another seed: other samples, the same floor
  const auto d = plexus::segmenters::remove_planes(frame, o);
  ASSERT_FALSE(d.planes.empty());
  EXPECT_LT(tilt_degrees(d.planes[0]), 2.0);
}

TEST(PlaneRemoval, HandlesCloudsWithoutPlanes) {
  PointCloud cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.push_back(pcl::PointXYZ(nan, nan, nan));
  cloud.push_back(pcl::PointXYZ(1.f, 2.f, 3.f));
  cloud.push_back(pcl::PointXYZ(1.f, 2.f, 3.f));
  for (const PointCloud& c : {PointCloud(), cloud}) {
    const auto r = plexus::segmenters::remove_planes(c, {});
    EXPECT_TRUE(r.planes.empty());
    EXPECT_EQ(r.remaining, plexus::segmenters::finite_indices(c));
    const auto p = plexus::segmenters::remove_planes_pcl(std::make_shared<const PointCloud>(c), {});
    EXPECT_TRUE(p.planes.empty());
  }
  // Three identical points: every sample is degenerate, so no plane.
  cloud.push_back(pcl::PointXYZ(1.f, 2.f, 3.f));
  EXPECT_TRUE(plexus::segmenters::remove_planes(cloud, {}).planes.empty());
}

TEST(PlaneRemoval, RefusesBadOptions) {
  const PointCloud cloud = floor_and_boxes();
  PlaneRemovalOptions o;
  o.distance_threshold = 0.0;
  EXPECT_THROW(plexus::segmenters::remove_planes(cloud, o), plexus::Error);
  o = {};
  o.axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(plexus::segmenters::remove_planes(cloud, o), plexus::Error);
  o = {};
  o.min_plane_fraction = 1.5;
  EXPECT_THROW(plexus::segmenters::remove_planes(cloud, o), plexus::Error);
}

// ---- the stage ------------------------------------------------------------------------------

std::string params_error(const std::string& params_yaml) {
  try {
    StageHarness stage("ransac_euclidean", params_yaml);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

plexus::Cloud as_cloud(PointCloud points, const std::string& frame = plexus::kWorldFrame) {
  plexus::Cloud c;
  c.points = std::move(points);
  c.frame_id = frame;
  c.stamp = 2.5;
  return c;
}

TEST(RansacEuclideanStage, OutputsClustersIntoTheInputCloud) {
  StageHarness stage("ransac_euclidean", "{axis: [0, 0, 1], eps_angle: 0.17, min_points: 50}");
  const auto input = std::make_shared<const plexus::Cloud>(as_cloud(floor_and_boxes()));
  stage.set_input<plexus::Cloud>("cloud", input);
  stage.run();
  const auto out = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->cloud.get(), input.get()) << "the input cloud, shared, not a copy";
  EXPECT_EQ(out->frame_id, plexus::kWorldFrame);
  EXPECT_EQ(out->stamp, 2.5);
  ASSERT_EQ(out->indices.size(), 2u) << "the two boxes";
  EXPECT_GT(out->indices[0].size(), out->indices[1].size());
  for (const auto& cluster : out->indices) {
    EXPECT_TRUE(std::is_sorted(cluster.begin(), cluster.end()));
    for (int i : cluster) EXPECT_GT(input->points[i].z, 0.02f);
  }
  ASSERT_EQ(out->planes.size(), 1u);
  EXPECT_NEAR(out->planes[0][2], 1.0, 1e-6);  // +z, towards the sensor
  EXPECT_NEAR(out->planes[0][3], 0.0, 2e-3);  // the boxes' lowest rows pull the refit a little

  const auto& series = stage.results().series();
  for (const char* name : {"clusters", "planes", "plane_points", "plane_ms", "cluster_ms"})
    ASSERT_EQ(series.count(name), 1u) << name;
  EXPECT_EQ(series.at("clusters").values(), std::vector<double>{2.0});
  EXPECT_EQ(series.at("planes").values(), std::vector<double>{1.0});
  EXPECT_GT(series.at("plane_points").values()[0], 60000.0);
  EXPECT_EQ(stage.results().counters().count("frames_without_points"), 0u);
}

TEST(RansacEuclideanStage, ValidatesParameters) {
  EXPECT_EQ(params_error("{}"), "");
  EXPECT_EQ(params_error("{method: pcl, axis: [0, 0, 1], eps_angle: 0.1}"), "");
  EXPECT_NE(params_error("{method: octree}").find("method"), std::string::npos);
  EXPECT_NE(params_error("{eps_angle: 0.1}").find("needs axis"), std::string::npos);
  EXPECT_NE(params_error("{axis: [0, 0, 0]}").find("non-zero"), std::string::npos);
  EXPECT_NE(params_error("{axis: [0, 1]}").find("axis"), std::string::npos);
  EXPECT_NE(params_error("{min_points: 500, max_points: 100}").find("max_points"),
            std::string::npos);
  EXPECT_NE(params_error("{tolerance: 0}").find("tolerance"), std::string::npos);
  EXPECT_NE(params_error("{min_plane_fraction: 1.5}").find("min_plane_fraction"),
            std::string::npos);
  EXPECT_NE(params_error("{distance_treshold: 0.02}").find("distance_treshold"),
            std::string::npos);
}

TEST(RansacEuclideanStage, EmptyAndAllNanCloudsGiveNoClusters) {
  for (const char* method : {"fast", "pcl"}) {
    StageHarness stage("ransac_euclidean", std::string("{method: ") + method + "}");
    stage.set_input("cloud", as_cloud(PointCloud()));
    stage.run();
    PointCloud nan_cloud(4, 3, pcl::PointXYZ(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f));
    stage.set_input("cloud", as_cloud(nan_cloud, "camera"));
    stage.run();
    const auto out = stage.output<plexus::Clusters>("clusters");
    ASSERT_TRUE(out) << method;
    EXPECT_TRUE(out->indices.empty()) << method;
    EXPECT_TRUE(out->planes.empty()) << method;
    EXPECT_EQ(out->frame_id, "camera");
    EXPECT_EQ(stage.results().counters().at("frames_without_points"), 2) << method;
    EXPECT_EQ(stage.results().series().at("clusters").values(), (std::vector<double>{0.0, 0.0}));
  }
}

TEST(RansacEuclideanStage, TakesOrganizedAndUnorganizedClouds) {
  const SyntheticFrame& frame = synthetic_frames()[10];
  ASSERT_TRUE(frame.organized_world->organized());
  ASSERT_FALSE(frame.voxels->organized());
  for (const auto& cloud : {frame.organized_world, frame.voxels}) {
    StageHarness stage("ransac_euclidean", "{axis: [0, 0, 1]}");
    stage.set_input<plexus::Cloud>("cloud", cloud);
    stage.run();
    const auto out = stage.output<plexus::Clusters>("clusters");
    ASSERT_TRUE(out);
    EXPECT_EQ(out->cloud, cloud);
    ASSERT_FALSE(out->planes.empty());
    EXPECT_LT(tilt_degrees(out->planes[0]), 2.0);
    EXPECT_GE(out->indices.size(), 3u) << "objects of the lola_walk scene";
    for (const auto& cluster : out->indices) {
      EXPECT_GE(cluster.size(), 100u);
      EXPECT_LE(cluster.size(), 25000u);
      for (int i : cluster) {
        ASSERT_LT(static_cast<std::size_t>(i), cloud->size());
        ASSERT_TRUE(std::isfinite(cloud->points[i].z));
      }
    }
  }
}

TEST(RansacEuclideanStage, PclAndFastMethodsAgreeOnAnUnambiguousScene) {
  const auto input = std::make_shared<const plexus::Cloud>(as_cloud(floor_and_boxes()));
  std::vector<std::shared_ptr<const plexus::Clusters>> outs;
  for (const char* method : {"fast", "pcl"}) {
    StageHarness stage("ransac_euclidean",
                       std::string("{method: ") + method +
                           ", max_planes: 1, min_points: 10, tolerance: 0.02}");
    stage.set_input<plexus::Cloud>("cloud", input);
    stage.run();
    outs.push_back(stage.output<plexus::Clusters>("clusters"));
    ASSERT_TRUE(outs.back()) << method;
  }
  ASSERT_EQ(outs[0]->planes.size(), 1u);
  ASSERT_EQ(outs[1]->planes.size(), 1u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(outs[0]->planes[0][k], outs[1]->planes[0][k], 1e-5);
  EXPECT_EQ(outs[0]->indices.size(), 2u);
  EXPECT_EQ(outs[0]->indices, outs[1]->indices);
}

}  // namespace
}  // namespace plexus::segmenters
