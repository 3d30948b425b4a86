// pose_ekf.cpp — the planar EKF of pose_ekf.hpp (seed 003, 4.2.2, eqs. 4.1–4.7) with
// Mahalanobis gating, recovery by covariance inflation and delayed measurements fused at their
// stamp by rewinding and replaying.
//
//   PoseEkf ekf(PoseEkfParams{});  ekf.add(PoseEkfMeasurement::yaw_rate(0.01, 0.1, 4e-4));
#include "pose_ekf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "plexus/error.hpp"

namespace plexus::trackers {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_at_least(double value, double low, const char* name) {
  if (!std::isfinite(value) || value < low)
    throw plexus::ParamError(name, "must be a finite value of at least " + std::to_string(low));
}

// Seed 003, eqs. 4.5–4.7, for a measurement of the M states `rows`, innovation y = z − H x.
template <int M>
void kalman_update(const std::array<int, M>& rows, const Eigen::Matrix<double, M, 1>& y,
                   const Eigen::Matrix<double, M, M>& S, PoseEkfState& x, PoseEkfCovariance& P) {
  // H selects rows: P Hᵀ is P's columns `rows`.
  Eigen::Matrix<double, 5, M> PHt;
  for (int j = 0; j < M; ++j) PHt.col(j) = P.col(rows[j]);
  // seed 003, eq. 4.5: K = P Hᵀ S⁻¹
  const Eigen::Matrix<double, 5, M> K = S.llt().solve(PHt.transpose()).transpose();
  x += K * y;  // seed 003, eq. 4.6
  x(2) = wrap_angle(x(2));
  Eigen::Matrix<double, M, 5> HP;
  for (int j = 0; j < M; ++j) HP.row(j) = P.row(rows[j]);
  P -= K * HP;                             // seed 003, eq. 4.7: (I − K H) P
  P = (0.5 * (P + P.transpose())).eval();  // rounding keeps it symmetric
}

template <int M>
Eigen::Matrix<double, M, M> innovation_covariance(const std::array<int, M>& rows,
                                                  const PoseEkfCovariance& P,
                                                  const Eigen::Matrix<double, M, M>& R) {
  Eigen::Matrix<double, M, M> S = R;  // H P Hᵀ + R: the bracket of seed 003, eq. 4.5
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) S(i, j) += P(rows[i], rows[j]);
  return S;
}

}  // namespace

void check_pose_ekf_params(const PoseEkfParams& p) {
  require_at_least(p.q_xy, 0, "q_xy");
  require_at_least(p.q_yaw, 0, "q_yaw");
  require_at_least(p.q_v, 0, "q_v");
  require_at_least(p.q_w, 0, "q_w");
  require_at_least(p.initial_sigma_xy, 0, "initial_sigma_xy");
  require_at_least(p.initial_sigma_yaw, 0, "initial_sigma_yaw");
  require_at_least(p.initial_sigma_v, 0, "initial_sigma_v");
  require_at_least(p.initial_sigma_w, 0, "initial_sigma_w");
  if (!std::isfinite(p.gate) || p.gate <= 0) throw plexus::ParamError("gate", "must be positive");
  require_at_least(p.history, 0, "history");
  if (p.recovery_after < 1) throw plexus::ParamError("recovery_after", "must be at least 1");
  require_at_least(p.recovery_inflation, 1, "recovery_inflation");
}

PoseEkfMeasurement PoseEkfMeasurement::velocity(double stamp, double v, double w, double var_v,
                                                double var_w) {
  PoseEkfMeasurement m;
  m.kind = Kind::velocity;
  m.stamp = stamp;
  m.z << v, w, 0;
  m.R(0, 0) = var_v;
  m.R(1, 1) = var_w;
  return m;
}

PoseEkfMeasurement PoseEkfMeasurement::yaw_rate(double stamp, double w, double var_w) {
  PoseEkfMeasurement m;
  m.kind = Kind::yaw_rate;
  m.stamp = stamp;
  m.z << w, 0, 0;
  m.R(0, 0) = var_w;
  return m;
}

PoseEkfMeasurement PoseEkfMeasurement::pose(double stamp, double x, double y, double yaw,
                                            const Eigen::Matrix3d& R) {
  PoseEkfMeasurement m;
  m.kind = Kind::pose;
  m.stamp = stamp;
  m.z << x, y, yaw;
  m.R = R;
  return m;
}

void pose_ekf_predict(const PoseEkfParams& params, double dt, PoseEkfState& x,
                      PoseEkfCovariance& P) {
  if (dt <= 0) return;
  const double c = std::cos(x(2)), s = std::sin(x(2)), v = x(3);
  PoseEkfCovariance F = PoseEkfCovariance::Identity();  // ∂f/∂x: F_k of seed 003, eq. 4.4
  F(0, 2) = -v * s * dt;
  F(0, 3) = c * dt;
  F(1, 2) = v * c * dt;
  F(1, 3) = s * dt;
  F(2, 4) = dt;
  x(0) += v * c * dt;  // seed 003, eq. 4.3: x_k|k−1 = f(x_k−1|k−1)
  x(1) += v * s * dt;
  x(2) = wrap_angle(x(2) + x(4) * dt);
  P = (F * P * F.transpose()).eval();  // seed 003, eq. 4.4
  P(0, 0) += params.q_xy * dt;
  P(1, 1) += params.q_xy * dt;
  P(2, 2) += params.q_yaw * dt;
  P(3, 3) += params.q_v * dt;
  P(4, 4) += params.q_w * dt;
}

Eigen::Vector2d velocity_from_poses(const Eigen::Isometry3d& odom_from_previous,
                                    const Eigen::Isometry3d& odom_from_current, double dt) {
  const Eigen::Isometry3d delta = odom_from_previous.inverse() * odom_from_current;
  const Eigen::Matrix3d& r = delta.linear();
  const double dyaw = std::atan2(r(1, 0), r(0, 0));
  const Eigen::Vector3d& t = delta.translation();
  const double chord = std::hypot(t.x(), t.y());
  const double half = 0.5 * dyaw;
  const double arc_over_chord = std::abs(half) < 1e-6 ? 1.0 : half / std::sin(half);
  const double v = (t.x() < 0 ? -chord : chord) * arc_over_chord / dt;
  return {v, dyaw / dt};
}

PoseEkf::PoseEkf(PoseEkfParams params) : params_(params) {
  check_pose_ekf_params(params_);
  PoseEkfCovariance& P = initial_.estimate.P;
  P.diagonal() << params_.initial_sigma_xy * params_.initial_sigma_xy,
      params_.initial_sigma_xy * params_.initial_sigma_xy,
      params_.initial_sigma_yaw * params_.initial_sigma_yaw,
      params_.initial_sigma_v * params_.initial_sigma_v,
      params_.initial_sigma_w * params_.initial_sigma_w;
  current_ = initial_;
}

PoseEkfOutcome PoseEkf::fuse(const PoseEkfMeasurement& m, Snapshot& s) const {
  PoseEkfOutcome out;
  PoseEkfEstimate& e = s.estimate;
  pose_ekf_predict(params_, m.stamp - e.stamp, e.x, e.P);
  e.stamp = std::max(e.stamp, m.stamp);
  switch (m.kind) {
    case PoseEkfMeasurement::Kind::velocity: {
      const std::array<int, 2> rows{3, 4};
      const Eigen::Vector2d y(m.z(0) - e.x(3), m.z(1) - e.x(4));
      kalman_update<2>(rows, y, innovation_covariance<2>(rows, e.P, m.R.topLeftCorner<2, 2>()),
                       e.x, e.P);
      break;
    }
    case PoseEkfMeasurement::Kind::yaw_rate: {
      const std::array<int, 1> rows{4};
      const Eigen::Matrix<double, 1, 1> y(m.z(0) - e.x(4));
      kalman_update<1>(rows, y, innovation_covariance<1>(rows, e.P, m.R.topLeftCorner<1, 1>()),
                       e.x, e.P);
      break;
    }
    case PoseEkfMeasurement::Kind::pose: {
      const std::array<int, 3> rows{0, 1, 2};
      // seed 003, eq. 4.6's z − h(x), h picking (x, y, yaw); the yaw difference wrapped.
      const Eigen::Vector3d y(m.z(0) - e.x(0), m.z(1) - e.x(1), wrap_angle(m.z(2) - e.x(2)));
      const Eigen::Matrix3d S = innovation_covariance<3>(rows, e.P, m.R);
      out.innovation = y;
      out.mahalanobis2 = y.dot(S.llt().solve(y));
      if (out.mahalanobis2 > params_.gate) {
        out.status = PoseEkfOutcome::Status::gated;
        if (++s.rejections_in_a_row >= params_.recovery_after) {
          e.P *= params_.recovery_inflation;
          s.rejections_in_a_row = 0;
          out.recovered = true;
        }
        break;
      }
      s.rejections_in_a_row = 0;
      kalman_update<3>(rows, y, S, e.x, e.P);
      break;
    }
  }
  return out;
}

void PoseEkf::reset(const PoseEkfEstimate& e) {
  started_ = true;
  initial_ = Snapshot{e, 0};
  current_ = initial_;
  history_.clear();
}

PoseEkfOutcome PoseEkf::add(const PoseEkfMeasurement& m) {
  if (!std::isfinite(m.stamp) || !m.z.allFinite() || !m.R.allFinite())
    throw plexus::Error("pose_ekf: a measurement stamped " + std::to_string(m.stamp) +
                        " s holds a NaN or infinity");
  if (!started_) {
    started_ = true;
    initial_.estimate.stamp = m.stamp;
    current_ = initial_;
  }
  PoseEkfOutcome out;
  if (m.stamp < current_.estimate.stamp - params_.history || m.stamp < initial_.estimate.stamp) {
    out.status = PoseEkfOutcome::Status::dropped;
    ++counts_.dropped;
    return out;
  }
  if (m.stamp >= current_.estimate.stamp) {
    out = fuse(m, current_);
    history_.push_back({m, current_});
  } else {
    // Rewind to the filter after the last measurement at or before m's stamp, fuse m there and
    // replay the later ones (robot_localization's smooth_lagged_data).
    ++counts_.delayed;
    const auto later = std::upper_bound(
        history_.begin(), history_.end(), m.stamp,
        [](double t, const Stored& s) { return t < s.measurement.stamp; });
    Snapshot s = later == history_.begin() ? initial_ : std::prev(later)->after;
    out = fuse(m, s);
    out.delayed = true;
    auto it = history_.insert(later, Stored{m, s});
    for (++it; it != history_.end(); ++it) {
      fuse(it->measurement, s);
      it->after = s;
    }
    current_ = s;
  }
  if (m.kind == PoseEkfMeasurement::Kind::pose) {
    if (out.status == PoseEkfOutcome::Status::accepted) ++counts_.accepted;
    else ++counts_.gated;
  }
  if (out.recovered) ++counts_.recoveries;
  prune();
  return out;
}

void PoseEkf::prune() {
  const double oldest = current_.estimate.stamp - params_.history;
  while (!history_.empty() && history_.front().measurement.stamp < oldest) {
    initial_ = history_.front().after;
    history_.pop_front();
  }
}

PoseEkfEstimate PoseEkf::estimate_at(double stamp) const {
  PoseEkfEstimate e = current_.estimate;
  if (!started_) {
    e.stamp = stamp;
  } else if (stamp > e.stamp) {
    pose_ekf_predict(params_, stamp - e.stamp, e.x, e.P);
    e.stamp = stamp;
  }
  return e;
}

}  // namespace plexus::trackers
