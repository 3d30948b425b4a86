// ground_kalman.cpp — see ground_kalman.hpp:
//   GroundKalman kf(options); kf.reset(z0); kf.predict(); bool accepted = kf.update(z1);
#include "ground_kalman.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace plexus::segmenters {

Eigen::Vector3d plane_state(const Eigen::Vector3d& normal, double d) {
  const double norm = normal.norm();
  Eigen::Vector3d n = normal / norm;
  double h = d / norm;
  if (n.z() < 0) {
    n = -n;
    h = -h;
  }
  return {std::atan2(n.x(), n.z()), std::atan2(n.y(), n.z()), h};
}

Eigen::Vector3d state_normal(const Eigen::Vector3d& state) {
  return Eigen::Vector3d(std::tan(state.x()), std::tan(state.y()), 1.0).normalized();
}

GroundKalman::GroundKalman(const GroundKalmanOptions& options)
    : q_(options.process_sigma.cwiseAbs2().asDiagonal()),
      r_(options.measurement_sigma.cwiseAbs2().asDiagonal()),
      max_variance_(options.max_prediction_sigma.cwiseAbs2()),
      gate_(options.gate) {}

void GroundKalman::reset(const Eigen::Vector3d& measurement) {
  x_ = measurement;
  p_ = r_;
  initialized_ = true;
}

void GroundKalman::predict() {
  p_ += q_;
  // P stays diagonal (Q, R diagonal, H = I), so capping the diagonal caps P.
  for (int i = 0; i < 3; ++i) p_(i, i) = std::min(p_(i, i), max_variance_(i));
}

double GroundKalman::mahalanobis2(const Eigen::Vector3d& measurement) const {
  const Eigen::Vector3d y = measurement - x_;
  const Eigen::Matrix3d s = p_ + r_;
  return y.dot(s.ldlt().solve(y));
}

bool GroundKalman::update(const Eigen::Vector3d& measurement) {
  if (mahalanobis2(measurement) > gate_) return false;
  const Eigen::Matrix3d s = p_ + r_;
  const Eigen::Matrix3d k = p_ * s.inverse();
  x_ += k * (measurement - x_);
  p_ = (Eigen::Matrix3d::Identity() - k) * p_;
  return true;
}

}  // namespace plexus::segmenters
