// dense_alignment.hpp — direct RGB-D alignment of a frame to its keyframe on an image pyramid,
// the optional dense refinement after visual_odometry's feature fit (seed 002, IV keeps the
// features as the method; this refines their estimate). Photometric residuals
// I_cur(π(T·X)) − I_key(x) and depth residuals Z_cur(π(T·X)) − [T·X]_z of the keyframe's pixels
// with depth, Student-t weighted, Gauss-Newton on SE(3) from coarse to fine (Kerl, Sturm,
// Cremers, "Robust Odometry Estimation for RGB-D Cameras", ICRA 2013, and "Dense Visual SLAM for
// RGB-D Cameras", IROS 2013: the depth residual).
//
//   plexus::trackers::DenseFrame key(gray, depth_metres, intrinsics, params);
//   plexus::trackers::DenseFrame now(gray2, depth2, intrinsics, params);
//   plexus::trackers::DenseResult r = plexus::trackers::align_dense(key, now, start, params);
//   if (r.ok) key_from_current = r.key_from_current;
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "plexus/types/images.hpp"

namespace plexus::trackers {

struct DenseAlignmentParams {
  int levels = 3;               // pyramid levels aligned, coarsest first (0: no dense step)
  int finest_level = 0;         // the finest level aligned (0: full resolution)
  int iterations = 5;           // Gauss-Newton iterations per level at most
  int max_points = 1500;        // keyframe pixels used per level at most (a regular subsample)
  double min_gradient = 2.0;    // grey levels per px: flatter keyframe pixels have no
                                // photometric residual (their depth residual stays)
  double depth_weight = 1.0;    // the depth residuals' weight against the photometric ones
  double depth_noise = 0.003;   // σ_z / z², 1/m: a depth residual is divided by it · z²
  double student_nu = 2.0;      // the Student-t weights' degrees of freedom
  // the feature fit as a prior: its information (the inverse of its covariance) times this
  // (0: the dense residuals alone)
  double prior_weight = 1.0;
  double max_depth_jump = 0.05; // relative: a depth sample across a larger step is no sample
  double min_depth = 0.3, max_depth = 6.0;  // m, depth outside is no return
  // the dense result is kept only within this of the feature fit (else it diverged)
  double max_translation_change = 0.03;  // m
  double max_rotation_change = 0.035;    // rad (2°)
};

// One frame's pyramid: grey (float), its gradients, depth (metres, 0 = none) and its gradients
// (NaN across a step or a hole), and the intrinsics at every level.
class DenseFrame {
 public:
  DenseFrame() = default;
  DenseFrame(const cv::Mat& gray, const cv::Mat& depth, const PinholeIntrinsics& k,
             const DenseAlignmentParams& params);
  // The same, reusing this frame's buffers.
  void assign(const cv::Mat& gray, const cv::Mat& depth, const PinholeIntrinsics& k,
              const DenseAlignmentParams& params);
  bool empty() const { return levels_.empty(); }

  struct Level {
    cv::Mat gray, gx, gy;     // CV_32F
    cv::Mat depth, dx, dy;    // CV_32F, metres; depth 0 = no return; dx, dy NaN = none
    PinholeIntrinsics k;
  };
  const Level& level(int i) const { return levels_[std::size_t(i)]; }
  int size() const { return int(levels_.size()); }

 private:
  std::vector<Level> levels_;
};

struct DenseResult {
  bool ok = false;
  Eigen::Isometry3d key_from_current = Eigen::Isometry3d::Identity();
  int points = 0;      // residuals at the finest level's last iteration
  int iterations = 0;  // Gauss-Newton steps taken, all levels
};

// Aligns `current` to `key` from `start` (key_from_current, the feature fit, whose covariance
// start_covariance over a left perturbation (translation, rotation) in the keyframe's frame is
// the prior's with prior_weight > 0); ok false when a level had fewer
// than 100 residuals, the system was singular or the result left the feature fit by more than
// max_translation_change / max_rotation_change.
DenseResult align_dense(const DenseFrame& key, const DenseFrame& current,
                        const Eigen::Isometry3d& start,
                        const Eigen::Matrix<double, 6, 6>& start_covariance,
                        const DenseAlignmentParams& params);

}  // namespace plexus::trackers
