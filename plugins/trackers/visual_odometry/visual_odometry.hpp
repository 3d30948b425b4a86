// visual_odometry.hpp — RGB-D visual odometry against a keyframe (seed 002, IV): Good Features
// to Track, pyramidal Lucas–Kanade with a forward-backward check, a RANSAC fundamental-matrix
// filter, and a RANSAC rigid fit of the features' 3-D points to their keyframe's.
//
//   plexus::trackers::VisualOdometry vo(plexus::trackers::VisualOdometryParams{});
//   plexus::trackers::VoFrame f = vo.process(gray, depth_metres, intrinsics);
//   Eigen::Isometry3d odom_from_camera = f.odom_from_camera;
//
//   plexus::trackers::RigidRansacResult r = plexus::trackers::ransac_rigid(from, to, {});
//   // r.to_from_from maps `from` points onto `to` points; r.inliers are indices
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "dense_alignment.hpp"
#include "plexus/types/images.hpp"

namespace plexus::trackers {

struct RigidRansacParams {
  int iterations = 200;           // hypotheses of 3 pairs each
  double inlier_threshold = 0.03; // m, distance between T·from and to
  int min_inliers = 8;            // fewer: the fit fails
  std::uint64_t seed = 1;         // the sampler's seed (deterministic)
};

struct RigidRansacResult {
  bool ok = false;
  Eigen::Isometry3d to_from_from = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;  // indices into from / to
  double rms = 0.0;          // m, of the inliers after the refit
  // 6 × 6 covariance of a left perturbation (translation, rotation vector) of to_from_from,
  // in the `to` frame: sigma² (Σ JᵢᵀJᵢ)⁻¹, sigma² = Σ rᵢ² / (3n − 6) over the inliers.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// The least-squares rigid transform (Kabsch/Umeyama, no scale) mapping from[idx] onto to[idx];
// false when the points are degenerate (fewer than 3, or collinear within 1 mm²).
bool fit_rigid(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
               const std::vector<int>& idx, Eigen::Isometry3d& to_from_from);

// RANSAC over minimal sets of 3 pairs, the best hypothesis by inlier count (then by the sum of
// squared inlier residuals), refit on its inliers, inliers recomputed and refit once more.
RigidRansacResult ransac_rigid(const std::vector<Eigen::Vector3d>& from,
                               const std::vector<Eigen::Vector3d>& to,
                               const RigidRansacParams& params);

// The rigid fit after its refinement by the points' noise model.
struct RefinedFit {
  bool ok = false;
  Eigen::Isometry3d to_from_from = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;    // pairs within the chi² bound
  double rms_mahalanobis = 0;  // of the inliers, per coordinate (1 = as noisy as the model)
  // sigma² (Σ wᵢ JᵢᵀWᵢJᵢ)⁻¹ over a left perturbation (translation, rotation vector) in the `to`
  // frame, sigma² the inliers' weighted squared Mahalanobis residual per degree of freedom.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// The rigid fit refined by Gauss-Newton on the pairs' 3-D residuals T·current − key, each
// weighted by the inverse of its covariance: the two points' noise, along the viewing ray
// depth_noise · z² (structured-light depth, seed 002 §IV's registered depth) and across it
// z · pixel_noise / f; Huber-weighted beyond 1 σ. Gauss-Newton runs over the pairs `use` from
// `start`; the inliers are then all pairs with Mahalanobis distance² ≤ chi2 (3 dof), and the fit
// fails (ok false) with fewer than min_inliers of them.
struct DepthNoiseModel {
  double depth_noise = 0.003;  // σ_z / z², 1/m
  double pixel_noise = 1.0;    // px, across the ray
};
RefinedFit refine_by_depth_noise(const std::vector<Eigen::Vector3d>& from,
                                 const std::vector<Eigen::Vector3d>& to,
                                 const PinholeIntrinsics& k, const Eigen::Isometry3d& start,
                                 const std::vector<int>& use, int iterations, double chi2,
                                 int min_inliers, const DepthNoiseModel& noise);

struct VisualOdometryParams {
  int max_features = 300;          // tracks kept at most
  double quality_level = 0.01;     // goodFeaturesToTrack's, relative to the best corner
  double min_distance = 8.0;       // px between features
  int refill_below = 200;          // detect new features when fewer tracks than this remain
  int window = 21;                 // LK window side, px at 640 px wide (scaled with the width)
  int pyramid_levels = 3;          // LK pyramid levels above the image
  double fb_threshold = 1.0;       // px, forward-backward error allowed
  double f_threshold = 1.0;        // px, fundamental-matrix RANSAC distance to the epipolar line
  int keyframe_min_tracks = 250;   // a new keyframe when fewer viable tracks remain
  double min_depth = 0.3;          // m, depth outside [min_depth, max_depth] is no return
  double max_depth = 6.0;          // m
  // A feature's depth counts only when its 3 × 3 neighbours all have a return within
  // depth_edge · z of its own: a feature on a depth discontinuity gets the wrong surface's point.
  double depth_edge = 0.05;
  // The RANSAC fit's refinement weighting each pair by its noise (refine_by_depth_noise): depth
  // is poor along the ray (σ_z ∝ z²) and good across it, which 3-D distances treat alike.
  int refine_iterations = 5;       // 0: the RANSAC refit as it is
  double chi2 = 11.3;              // refined inlier bound on the Mahalanobis distance² (3 dof, 99 %)
  DepthNoiseModel noise;
  RigidRansacParams rigid;
  // The feature fit refined by the direct alignment of the frame to the keyframe
  // (dense_alignment.hpp); dense.levels 0: none.
  DenseAlignmentParams dense;
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();  // odom_from_camera at start
};

// What one frame gave.
struct VoFrame {
  Eigen::Isometry3d odom_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  // (t, rot)
  int tracks = 0;           // tracks alive after this frame's tracking and filtering
  int viable = 0;           // of them, with a 3-D point in the keyframe and in this frame
  int inliers = 0;          // rigid-fit inliers (0 when the fit failed or on the first frame)
  double rms = 0.0;         // m, rigid-fit inlier RMS
  bool failed = false;      // the rigid fit failed: the pose is the last one
  bool new_keyframe = false;
  int detected = 0;         // features added this frame
  bool dense = false;       // the dense alignment refined the feature fit
};

class VisualOdometry {
 public:
  explicit VisualOdometry(const VisualOdometryParams& params);

  // gray: CV_8UC1; depth: CV_32FC1 metres (0 or NaN = no return), same size; registered.
  VoFrame process(const cv::Mat& gray, const cv::Mat& depth, const PinholeIntrinsics& k);

  int keyframes() const { return keyframes_; }

 private:
  struct Track {
    cv::Point2f px;
    bool has_key = false;
    Eigen::Vector3d key_point = Eigen::Vector3d::Zero();  // in the keyframe's camera frame
  };
  bool back_project(const cv::Mat& depth, const PinholeIntrinsics& k, cv::Point2f px,
                    Eigen::Vector3d& p) const;
  void refill(const cv::Mat& gray, VoFrame& f);
  void make_keyframe(const cv::Mat& depth, const PinholeIntrinsics& k);

  VisualOdometryParams params_;
  std::vector<Track> tracks_;
  std::vector<cv::Mat> previous_;  // the previous frame's LK pyramid
  DenseFrame key_dense_, dense_;   // the keyframe's and this frame's, with dense alignment
  Eigen::Isometry3d pose_;           // odom_from_camera
  Eigen::Matrix<double, 6, 6> covariance_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Isometry3d key_pose_;       // odom_from_keyframe
  Eigen::Matrix<double, 6, 6> key_covariance_ = Eigen::Matrix<double, 6, 6>::Zero();
  int keyframes_ = 0;
  std::uint64_t frame_ = 0;
};

// The SE(3) adjoint for (translation, rotation) perturbations: Ad(T) = [R, [t]×R; 0, R].
Eigen::Matrix<double, 6, 6> adjoint(const Eigen::Isometry3d& T);
// The Gauss-Newton step of a left perturbation delta = (translation, rotation vector): the
// motion that premultiplies the estimate (translation as is, rotation by its angle-axis).
Eigen::Isometry3d exp_left(const Eigen::Matrix<double, 6, 1>& delta);

}  // namespace plexus::trackers
