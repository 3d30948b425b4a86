// ground_kalman.hpp — the Kalman filter on the ground plane (seed 002, III: "smooth subsequent
// estimates with a Kalman filter and gating to prevent height jumps near parallel planes such
// as the vehicle floor").
//
//   plexus::segmenters::GroundKalman kf(options);
//   kf.reset(plane_state(normal, d));          // acquisition: x = z, P = R
//   kf.predict();                              // every frame: P += Q (the walking sway)
//   if (!kf.update(plane_state(n2, d2))) ...   // false: gated, the state is unchanged
//
// State x = (tilt_x, tilt_y, h): the unit normal's tilts atan2(n_x, n_z), atan2(n_y, n_z) and
// the height h = d of the plane n . p + d = 0 (n up). A random walk, x_k = x_{k-1} + w,
// w ~ N(0, Q), Q = diag(sway_tilt_x^2, sway_tilt_y^2, sway_height^2) per frame; the RANSAC
// plane measures the state directly, z = x + v, v ~ N(0, R). With innovation y = z - x and
// S = P + R, a measurement is gated when y' S^-1 y exceeds `gate` (a chi-square bound on 3
// degrees of freedom); otherwise K = P S^-1, x += K y, P = (I - K) P.
#pragma once

#include <Eigen/Core>

namespace plexus::segmenters {

struct GroundKalmanOptions {
  Eigen::Vector3d process_sigma{0.0087, 0.0087, 0.005};      // rad, rad, m per frame
  Eigen::Vector3d measurement_sigma{0.0175, 0.0175, 0.02};   // rad, rad, m
  double gate = 11.34;  // chi-square, 3 dof, 99 %
  // The prediction's std stops growing here (P's diagonal capped at its square): with the
  // ground out of view for seconds (the robot standing at the vehicle, seed 002, V) an
  // unbounded P would widen the gate until the vehicle floor passes it. At the default the
  // height gate is at most sqrt(11.34 * (0.03^2 + 0.02^2)) = 12.1 cm, under seed 002's lowest
  // vehicle floor (0.15 m, III); the tilt gate 6.1 deg.
  Eigen::Vector3d max_prediction_sigma{0.02625, 0.02625, 0.03};  // rad, rad, m

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

// (tilt_x, tilt_y, h) of the plane n . p + d = 0; n is flipped to point up (n_z > 0) first.
// n need not be unit length.
Eigen::Vector3d plane_state(const Eigen::Vector3d& normal, double d);
// The unit normal of a state's tilts: (tan tilt_x, tan tilt_y, 1) normalized.
Eigen::Vector3d state_normal(const Eigen::Vector3d& state);

class GroundKalman {
 public:
  explicit GroundKalman(const GroundKalmanOptions& options = {});

  bool initialized() const { return initialized_; }
  void reset(const Eigen::Vector3d& measurement);  // x = z, P = R
  void predict();  // P += Q, the diagonal capped at max_prediction_sigma^2
  // y' S^-1 y of a measurement against the current (predicted) state.
  double mahalanobis2(const Eigen::Vector3d& measurement) const;
  // Updates and returns true, or leaves the state unchanged and returns false when gated.
  bool update(const Eigen::Vector3d& measurement);

  const Eigen::Vector3d& state() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return p_; }

 private:
  Eigen::Matrix3d q_, r_;
  Eigen::Vector3d max_variance_;
  double gate_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;

 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace plexus::segmenters
