// plane_removal.hpp — removes supporting planes by sample consensus (seed 000, IV-B: "planes are
// removed using PCL's Sample Consensus Segmentation (based on RANSAC)"): a fast deterministic
// RANSAC, and PCL's SACSegmentation for comparison.
//
//   plexus::segmenters::PlaneRemovalOptions options;   // 2 cm threshold, planes >= 20 %, at most 2
//   options.axis = Eigen::Vector3d::UnitZ();           // only planes perpendicular to z
//   const auto r = plexus::segmenters::remove_planes(cloud.points, options);
//   // r.planes[k] = (a, b, c, d), unit normal; r.remaining: the other finite points' indices
//
// The loop (both methods): among the finite points not yet removed, find the best plane; if it
// holds at least min_plane_fraction of all the cloud's finite points (and 3 points), remove its
// inliers — the points closer to it than distance_threshold — and repeat, at most max_planes
// times. The fraction is of the whole cloud so that, once the floor is gone, the top of a box
// (a large share of what is left) is not taken for a supporting plane.
//
// With an axis, only planes whose normal is within eps_angle of ±axis count, as PCL's
// SACMODEL_PERPENDICULAR_PLANE ("perpendicular to the axis") accepts them.
//
// Normals are oriented towards the cloud's sensor_origin_ (to_world and voxel_grid carry it, so
// in the world frame the floor's normal is +z and d is minus its height); when the origin lies
// within distance_threshold of the plane, towards +z (then +y, then +x) instead.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::segmenters {

struct PlaneRemovalOptions {
  double distance_threshold = 0.02;  // m, > 0: inlier distance
  int max_iterations = 100;          // RANSAC hypotheses per plane, at most
  double min_plane_fraction = 0.2;   // of all the cloud's finite points, in [0, 1]
  int max_planes = 2;                // planes removed per cloud, at most (>= 0)
  std::optional<Eigen::Vector3d> axis;  // non-zero; planes perpendicular to it only
  double eps_angle = 0.15;           // rad, [0, pi/2]: normal within this of ±axis
  std::uint64_t seed = 0;            // fast method: the same seed gives the same planes
  std::size_t score_samples = 2000;  // fast method: points hypotheses are scored on
};

struct PlaneRemovalResult {
  std::vector<std::array<double, 4>> planes;  // a, b, c, d with unit (a, b, c), in found order
  std::vector<std::size_t> plane_points;      // inliers removed with each plane
  std::vector<int> remaining;                 // ascending: finite points on no removed plane
};

// Scratch buffers remove_planes reuses from call to call; one serves one call at a time.
class PlaneRemovalWorkspace {
 public:
  PlaneRemovalWorkspace();
  ~PlaneRemovalWorkspace();
  PlaneRemovalWorkspace(const PlaneRemovalWorkspace&) = delete;
  PlaneRemovalWorkspace& operator=(const PlaneRemovalWorkspace&) = delete;

  struct Buffers;  // defined in plane_removal.cpp
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// The fast method. Per plane: a fixed random subsample of score_samples remaining points
// (drawn with the seed and the plane's number, so the result is a pure function of cloud and
// options); hypotheses from 3 subsample points, scored by their inliers in the subsample, with
// PCL's adaptive stop (99 % confidence of one outlier-free sample) or max_iterations; the best
// one's inliers among all remaining points, a least-squares refit on them (as PCL's
// optimizeModelCoefficients), and the refit's inliers among all remaining points. Costs
// max_iterations × score_samples + 2 passes over the remaining points per plane.
// Throws plexus::Error for options out of range (see PlaneRemovalOptions).
PlaneRemovalResult remove_planes(const pcl::PointCloud<pcl::PointXYZ>& points,
                                 const PlaneRemovalOptions& options,
                                 PlaneRemovalWorkspace* workspace = nullptr);
// The same into `result`, whose storage is reused: a stage keeps one, so that a frame does not
// fault in a fresh index list.
void remove_planes(const pcl::PointCloud<pcl::PointXYZ>& points,
                   const PlaneRemovalOptions& options, PlaneRemovalWorkspace& workspace,
                   PlaneRemovalResult& result);

// The same loop with pcl::SACSegmentation (SACMODEL_PLANE, or SACMODEL_PERPENDICULAR_PLANE with
// an axis; SAC_RANSAC; optimized coefficients; same threshold and max_iterations) on the
// remaining indices. PCL seeds its own generator (12345): `seed` and `score_samples` are unused.
PlaneRemovalResult remove_planes_pcl(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                     const PlaneRemovalOptions& options);

// The indices of the finite points of `points`, ascending (into `indices`, reusing its storage).
std::vector<int> finite_indices(const pcl::PointCloud<pcl::PointXYZ>& points);
void finite_indices(const pcl::PointCloud<pcl::PointXYZ>& points, std::vector<int>& indices);

}  // namespace plexus::segmenters
