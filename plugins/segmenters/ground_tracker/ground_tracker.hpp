// ground_tracker.hpp — the ground plane of seed 002, III, tracked over frames: RANSAC on the
// nearby points near the predicted plane, a Kalman filter with gating on the plane
// (ground_kalman.hpp), re-acquisition from the nearest patch (within a window of the last
// height) after `reacquire_after` frames without an accepted fit, and the rectification that
// puts the ground at z = 0, z up.
//
//   plexus::segmenters::GroundTracker tracker(options);
//   plexus::segmenters::GroundStep step = tracker.step(cloud);     // one frame
//   if (step.has_ground) {
//     Eigen::Isometry3d ground_from_input = rectification(step.plane);
//     // z of ground_from_input * p is p's height above the ground
//   }
//
// The input frame's +z must point roughly up (merge_clouds's "head", a base or world frame):
// a plane whose normal is more than max_tilt from it is never ground.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "ground_kalman.hpp"
#include "ground_plane.hpp"
#include "plexus/types/cloud.hpp"

namespace plexus::segmenters {

struct GroundTrackerOptions {
  double range = 3.0;             // m, tracking fits use the finite points this near the origin
  // m: ... and this near the predicted plane (0: all). Walking up to the vehicle (seed 002, V)
  // its floor (0.15-0.40 m up, III) fills the lower view and the ground is a strip at the feet:
  // among all points the strip is never one of the largest planes, among these it is the only.
  double track_band = 0.1;
  double reacquire_range = 2.0;   // m, (re-)acquisition fits use the nearest patch only
  double distance_threshold = 0.02;  // m, RANSAC inlier distance
  int max_iterations = 200;          // RANSAC iterations per candidate plane
  std::size_t max_points = 5000;     // nearby points sampled (evenly) for RANSAC
  std::size_t min_inliers = 300;     // of the sampled points, for a candidate plane
  double max_tilt = 0.5236;          // rad, a ground normal's largest angle from +z
  int candidates = 3;                // planes tried per frame (each gated one is removed)
  int reacquire_after = 15;          // frames without an accepted fit before re-acquiring
  // m: a re-acquired plane's height is within this of the last estimate's (0: any). Standing
  // at the vehicle (seed 002, V) the nearest patch is its floor, 0.15-0.40 m up (III): a
  // window under 0.15 m keeps the re-acquisition off it.
  double reacquire_window = 0.1;
  GroundKalmanOptions kalman;

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

// A RANSAC plane among `indices` of `points` (pcl::SACSegmentation, SACMODEL_PLANE,
// coefficients refit to the inliers); found is false with fewer than 3 points or no model.
struct PlaneFit {
  bool found = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, as PCL gives it
  double d = 0.0;
  std::vector<int> inliers;  // into `points`
};
PlaneFit fit_plane(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<int>& indices,
                   double distance_threshold, int max_iterations);

// What one frame did.
struct GroundStep {
  bool has_ground = false;   // an estimate exists (acquired on this or an earlier frame)
  bool accepted = false;     // this frame's fit updated it (or acquired it)
  bool acquired = false;     // first acquisition on this frame
  bool reacquired = false;   // re-acquisition on this frame, after reacquire_after misses
  int gated = 0;             // candidate planes the gate rejected on this frame
  int too_tilted = 0;        // candidate planes steeper than max_tilt
  std::size_t outside_band = 0;  // points within range but farther than track_band from the
                                 // predicted plane (the vehicle floor beside the ground)
  GroundPlane plane;         // the estimate after this frame, in the cloud's frame
};

class GroundTracker {
 public:
  explicit GroundTracker(const GroundTrackerOptions& options = {});
  GroundStep step(const Cloud& cloud);
  int misses() const { return misses_; }  // consecutive frames without an accepted fit

 private:
  GroundTrackerOptions options_;
  GroundKalman kalman_;
  int misses_ = 0;
};

// Ground from input: rotates the plane's normal onto +z (the smallest rotation) and lifts by d,
// so a point's z is its height above the plane.
Eigen::Isometry3d rectification(const GroundPlane& plane);

}  // namespace plexus::segmenters
