// pose_ekf.hpp — a planar EKF over (x, y, yaw, v, ω) fusing odometry, a gyro and a late,
// sometimes wrong visual pose (seed 003, 4.2.2, eqs. 4.1–4.7), without the framework.
//
//   plexus::trackers::PoseEkf ekf(plexus::trackers::PoseEkfParams{});
//   ekf.add(PoseEkfMeasurement::velocity(t, v, w, var_v, var_w));   // odometry, in order
//   ekf.add(PoseEkfMeasurement::yaw_rate(t, gyro_z, var_w));         // IMU
//   PoseEkfOutcome o = ekf.add(PoseEkfMeasurement::pose(t_cam, x, y, yaw, R));  // may be late
//   PoseEkfEstimate now = ekf.estimate_at(tick_stamp);               // predicted, not stored
//
// Predict (eqs. 4.1, 4.3, 4.4): the constant-velocity unicycle x += v cos(yaw) dt,
// y += v sin(yaw) dt, yaw += ω dt, v and ω constant, Q = diag(q) dt. Every measurement is an
// update (eqs. 4.2, 4.5–4.7) of the states it sees: odometry's (v, ω), the gyro's ω, the
// visual (x, y, yaw) with the yaw innovation wrapped to (−π, π]. A visual update whose squared
// Mahalanobis distance exceeds `gate` is rejected; after `recovery_after` rejections in a row
// P is multiplied by `recovery_inflation`. A measurement older than the filter's time rewinds
// to the state saved at its stamp and the later measurements are replayed (robot_localization's
// smooth_lagged_data); one older than `history` seconds is dropped.
#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plexus/types/navigation.hpp"

namespace plexus::trackers {

using plexus::wrap_angle;  // (−π, π]

using PoseEkfState = Eigen::Matrix<double, 5, 1>;       // x, y, yaw, v, ω
using PoseEkfCovariance = Eigen::Matrix<double, 5, 5>;

struct PoseEkfParams {
  // Process noise spectral densities (Q = diag(...) dt, eq. 4.4).
  double q_xy = 1e-3;   // m²/s: position random walk beyond the unicycle (a humanoid's sway)
  double q_yaw = 1e-4;  // rad²/s
  double q_v = 0.25;    // m²/s³: forward acceleration (0.5 m/s² in 1 s)
  double q_w = 0.25;    // rad²/s³: angular acceleration
  // Initial state: the world frame is the robot's start (plexus/types/pose.hpp).
  double initial_sigma_xy = 0.1;    // m
  double initial_sigma_yaw = 0.1;   // rad
  double initial_sigma_v = 0.5;     // m/s
  double initial_sigma_w = 0.5;     // rad/s
  double gate = 11.34;              // χ², 3 dof: 99 %
  double history = 1.0;             // s
  int recovery_after = 5;           // consecutive gated visual updates
  double recovery_inflation = 100;  // P factor (σ × 10)
};

// Throws plexus::ParamError naming the parameter when a value is negative, not finite or out
// of its range (gate > 0, recovery_after >= 1, recovery_inflation >= 1).
void check_pose_ekf_params(const PoseEkfParams& params);

struct PoseEkfMeasurement {
  enum class Kind { velocity, yaw_rate, pose };
  Kind kind = Kind::pose;
  double stamp = 0.0;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  // velocity: (v, ω, 0); yaw_rate: (ω, 0, 0)
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();  // the leading 2×2 or 1×1 block for those

  static PoseEkfMeasurement velocity(double stamp, double v, double w, double var_v,
                                     double var_w);
  static PoseEkfMeasurement yaw_rate(double stamp, double w, double var_w);
  static PoseEkfMeasurement pose(double stamp, double x, double y, double yaw,
                                 const Eigen::Matrix3d& R);
};

struct PoseEkfOutcome {
  enum class Status { accepted, gated, dropped };
  Status status = Status::accepted;
  bool delayed = false;     // older than the filter's time: rewound and replayed
  bool recovered = false;   // this rejection completed a run and inflated P
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();  // pose: z − h(x), yaw wrapped
  double mahalanobis2 = 0.0;                             // pose: yᵀ S⁻¹ y
};

struct PoseEkfEstimate {
  double stamp = 0.0;
  PoseEkfState x = PoseEkfState::Zero();
  PoseEkfCovariance P = PoseEkfCovariance::Zero();
};

// The prediction of eqs. 4.3 and 4.4 over dt >= 0: F is the Jacobian of f at `x` (yaw and v
// at the start of the step), Q = diag(q_xy, q_xy, q_yaw, q_v, q_w) dt.
void pose_ekf_predict(const PoseEkfParams& params, double dt, PoseEkfState& x,
                      PoseEkfCovariance& P);

// The base's forward speed and yaw rate over dt > 0 from two poses of an odometry frame,
// through the relative motion odom_from_previous⁻¹ odom_from_current (the odometry frame's
// drift cancels): the chord of the arc turned by Δyaw, v = ±|chord| (Δyaw/2)/sin(Δyaw/2)/dt
// (the sign of the chord's forward component), ω = Δyaw/dt.
Eigen::Vector2d velocity_from_poses(const Eigen::Isometry3d& odom_from_previous,
                                    const Eigen::Isometry3d& odom_from_current, double dt);

struct PoseEkfCounts {
  std::int64_t accepted = 0;    // visual updates applied
  std::int64_t gated = 0;       // visual updates rejected by the gate
  std::int64_t delayed = 0;     // measurements of any kind fused by rewinding
  std::int64_t dropped = 0;     // measurements older than the history
  std::int64_t recoveries = 0;  // covariance inflations
};

class PoseEkf {
 public:
  explicit PoseEkf(PoseEkfParams params);  // check_pose_ekf_params()

  // Fuses one measurement at its stamp. The filter starts at the first measurement's stamp.
  // Counts are taken when a measurement arrives; a replay re-decides later measurements'
  // gating without counting them again.
  // Throws plexus::Error when its stamp, z or R holds a NaN or infinity.
  PoseEkfOutcome add(const PoseEkfMeasurement& m);
  // Restarts from `e` (its stamp is the filter's time), forgetting the history; counts stay.
  void reset(const PoseEkfEstimate& e);

  bool started() const { return started_; }
  double time() const { return current_.estimate.stamp; }  // the latest fused measurement's stamp
  const PoseEkfState& state() const { return current_.estimate.x; }
  const PoseEkfCovariance& covariance() const { return current_.estimate.P; }
  // The state predicted to `stamp` (not stored); at or before time(): the current state;
  // before the first measurement: the initial state, stamped `stamp`.
  PoseEkfEstimate estimate_at(double stamp) const;
  const PoseEkfCounts& counts() const { return counts_; }
  const PoseEkfParams& params() const { return params_; }

 private:
  struct Snapshot {
    PoseEkfEstimate estimate;
    int rejections_in_a_row = 0;
  };
  struct Stored {
    PoseEkfMeasurement measurement;
    Snapshot after;  // the filter after fusing it
  };

  PoseEkfOutcome fuse(const PoseEkfMeasurement& m, Snapshot& s) const;
  void prune();

  PoseEkfParams params_;
  bool started_ = false;
  Snapshot initial_;           // before the oldest stored measurement
  Snapshot current_;
  std::deque<Stored> history_;  // ascending stamps
  PoseEkfCounts counts_;
};

}  // namespace plexus::trackers
