// trajectory_error.cpp — interpolated planar truth, SE(2) alignment, RMSEs (trajectory_error.hpp).
#include "trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plexus/error.hpp"
#include "plexus/types/navigation.hpp"

namespace plexus::sinks {
namespace {


}  // namespace

void PlanarTrajectory::add(double stamp, double x, double y, double yaw) {
  if (!std::isfinite(stamp) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
    throw plexus::Error("a ground-truth sample holds NaN or infinite values");
  if (!stamps_.empty() && !(stamp > stamps_.back()))
    throw plexus::Error("ground-truth stamps must increase: " + std::to_string(stamp) +
                        " s after " + std::to_string(stamps_.back()) + " s");
  if (!stamps_.empty()) length_ += std::hypot(x - x_.back(), y - y_.back());
  stamps_.push_back(stamp);
  x_.push_back(x);
  y_.push_back(y);
  yaw_.push_back(yaw);
}

bool PlanarTrajectory::at(double stamp, double& x, double& y, double& yaw) const {
  if (stamps_.empty() || !(stamp >= stamps_.front() - 1e-9) || !(stamp <= stamps_.back() + 1e-9))
    return false;
  const auto it = std::lower_bound(stamps_.begin(), stamps_.end(), stamp);
  const std::size_t j = it == stamps_.end() ? stamps_.size() - 1 : std::size_t(it - stamps_.begin());
  if (j == 0 || stamps_[j] == stamp) {
    x = x_[j];
    y = y_[j];
    yaw = yaw_[j];
    return true;
  }
  const double u = (stamp - stamps_[j - 1]) / (stamps_[j] - stamps_[j - 1]);
  x = x_[j - 1] + u * (x_[j] - x_[j - 1]);
  y = y_[j - 1] + u * (y_[j] - y_[j - 1]);
  yaw = plexus::wrap_angle(yaw_[j - 1] + u * plexus::wrap_angle(yaw_[j] - yaw_[j - 1]));
  return true;
}

std::optional<PlanarError> PlanarTrajectory::error_of(double stamp, double x, double y,
                                                      double yaw) const {
  double tx, ty, tyaw;
  if (!at(stamp, tx, ty, tyaw)) return std::nullopt;
  return PlanarError{std::hypot(x - tx, y - ty), std::abs(plexus::wrap_angle(yaw - tyaw))};
}

void PlanarAlignment::apply(double& x, double& y, double& yaw) const {
  const double c = std::cos(rotation), s = std::sin(rotation);
  const double ax = c * x - s * y + tx;
  const double ay = s * x + c * y + ty;
  x = ax;
  y = ay;
  yaw = plexus::wrap_angle(yaw + rotation);
}

PlanarAlignment align_first(double x, double y, double yaw, double tx, double ty, double tyaw) {
  PlanarAlignment a;
  a.rotation = plexus::wrap_angle(tyaw - yaw);
  const double c = std::cos(a.rotation), s = std::sin(a.rotation);
  a.tx = tx - (c * x - s * y);
  a.ty = ty - (s * x + c * y);
  a.set = true;
  return a;
}

void PlanarErrors::add(const PlanarError& e) {
  ++n_;
  planar2_ += e.planar * e.planar;
  planar_ += e.planar;
  yaw2_ += e.yaw * e.yaw;
}

double PlanarErrors::planar_rmse() const { return n_ ? std::sqrt(planar2_ / n_) : 0.0; }
double PlanarErrors::planar_mean() const { return n_ ? planar_ / n_ : 0.0; }
double PlanarErrors::yaw_rmse() const { return n_ ? std::sqrt(yaw2_ / n_) : 0.0; }

}  // namespace plexus::sinks
