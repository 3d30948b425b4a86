// ssv.hpp — approximating one cluster of points by swept-sphere volumes (SSVs): identification,
// splitting and fitting (seed 000, IV-C, IV-D, IV-E; parameters VI-A, Table II).
//
//   plexus::approximators::SsvOptions options;              // Table II defaults
//   plexus::approximators::SsvApproximator approximator(options);
//   plexus::Obstacle object;
//   approximator.approximate(cloud.points, clusters.indices[k], robot_position, object);
//   // object.centroid: centroid of the cluster's points;
//   // object.point_ssvs / object.line_ssvs: one SSV per part. id, state, velocity untouched.
//
// Shape invariants. The seed defines ξ1 = I_min/I_max and ξ2 = I_mid/I_max from the inertia
// tensor I = Σ (|r|² 1 − r rᵀ), r = p − centroid. Those cannot carry its thresholds: with the
// scatter (covariance) eigenvalues λmin ≤ λmid ≤ λmax, I's eigenvalues are n·(λmid + λmin),
// n·(λmax + λmin), n·(λmax + λmid), so I_mid/I_max ≥ 1/2 for every cloud and cond. 2
// (ξ2 < 0.25) could never hold. The thresholds are those of the scatter eigenvalue ratios, as
// the authors' own implementation (am-lola/lepp3, ShapeSplitCondition) computes them:
//
//   cond. 1 (point-like): λmid/λmax > xi1_point  and  λmin/λmax > xi2_point   (0.8, 0.1)
//   cond. 2 (line-like):  λmid/λmax < xi2_line                                 (0.25)
//
// so a hollow, one-sided ball (its visible half: ratios 1 and 1/4) still counts as point-like,
// while a plate (λmin ≈ 0) does not. The eigenvectors are shared, in reverse order: the I_min
// axis is the λmax axis (w of the line-SSV, eqs. 6–8), the I_mid axis is the λmid axis, the
// I_max axis the λmin axis. `split_axis` is named in inertia terms as in the seed (IV-D, VI-A).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/obstacles.hpp"

namespace plexus::approximators {

// The principal axis of inertia the splitting plane is perpendicular to (seed 000, IV-D).
enum class SplitAxis {
  inertia_mid,  // VI-A's choice: favours line-like parts (Table I); = the λmid scatter axis
  inertia_min,  // favours point-like parts (Table I); = the λmax scatter axis
  inertia_max,  // = the λmin scatter axis
};

// "mid", "min", "max" → SplitAxis; throws std::invalid_argument otherwise.
SplitAxis split_axis_from_name(const std::string& name);

struct SsvOptions {
  double xi1_point = 0.8;    // cond. 1: λmid/λmax above this ...
  double xi2_point = 0.1;    // ... and λmin/λmax above this
  double xi2_line = 0.25;    // cond. 2: λmid/λmax below this → line-SSV
  double d_min = 1.5;        // cond. 3: ground (x, y) distance robot → part centroid above, m
  double v_min = 0.003;      // cond. 4: axis-aligned bounding-box volume below, m³
  int n_steps = 2;           // cond. 5: parts after this many splitting steps are not split
  SplitAxis split_axis = SplitAxis::inertia_mid;
  std::size_t min_part_points = 3;  // smaller parts: a point-SSV, never split further
};

// Centroid, scatter and bounding box of a set of points, accumulated in double.
struct ScatterMoments {
  std::size_t count = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (1/n) Σ (p − c)(p − c)ᵀ
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // ascending λmin, λmid, λmax; ≥ 0
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();     // unit eigenvector k in column k
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();      // axis-aligned, in the cloud's frame
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();

  // λmid/λmax and λmin/λmax; both 1 for coincident points (a perfect point-SSV).
  double mid_over_max() const;
  double min_over_max() const;
  double box_volume() const;
  // w of eqs. 6–8: the principal axis of inertia of I_min, i.e. the λmax scatter axis.
  Eigen::Vector3d line_axis() const { return axes.col(2); }
  // The normal of the splitting plane for `axis`, mapped from inertia to scatter axes.
  Eigen::Vector3d split_normal(SplitAxis axis) const;
};

// Moments of cloud[*first], ..., cloud[*(last − 1)]; the range must not be empty and the
// indices must be valid (not checked here).
ScatterMoments scatter_moments(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                               const int* last);

// Eqs. 4–5: o = centroid, r = max |p − centroid|.
PointSsv fit_point_ssv(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                       const int* last, const Eigen::Vector3d& centroid);

// Eqs. 6–8: o1/o2 = centroid + λ1/λ2 · w with λ1 = max, λ2 = min of (p − c)·w, and
// r = max |(p − c) × w|. `w` must be a unit vector.
LineSsv fit_line_ssv(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                     const int* last, const Eigen::Vector3d& centroid, const Eigen::Vector3d& w);

// Identification, splitting and fitting of whole clusters. Keeps its scratch buffers from call
// to call, so one instance serves one call at a time.
class SsvApproximator {
 public:
  explicit SsvApproximator(SsvOptions options = {});

  // Fills object.centroid, object.point_ssvs and object.line_ssvs (cleared first) for the
  // points cloud[i], i in `cluster`; every point lies inside the union of the SSVs. A part is
  // split in two through its centroid unless one of cond. 1–5 holds or it has fewer than
  // min_part_points points, and then fitted with a line-SSV under cond. 2, else a point-SSV.
  // `robot` is the reference point of cond. 3 (only its x and y count). Throws plexus::Error
  // for an empty cluster, an index outside the cloud or a non-finite point.
  void approximate(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<int>& cluster,
                   const Eigen::Vector3d& robot, Obstacle& object);

  const SsvOptions& options() const { return options_; }

 private:
  struct Part {
    std::size_t begin, end;  // range of indices_
    int depth;               // splitting steps that produced it
  };
  SsvOptions options_;
  std::vector<int> indices_;  // the cluster's indices, partitioned in place by the splits
  std::vector<Part> stack_;
};

}  // namespace plexus::approximators
