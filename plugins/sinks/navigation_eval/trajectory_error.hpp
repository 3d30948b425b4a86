// trajectory_error.hpp — planar errors of estimated poses against a ground-truth trajectory
// (seed 003, §5.3: mean planar error and yaw error of the localisation).
//
//   plexus::sinks::PlanarTrajectory truth;
//   truth.add(t, x, y, yaw);                          // ascending stamps
//   plexus::sinks::PlanarErrors ekf;
//   if (auto e = truth.error_of(t, x, y, yaw)) ekf.add(*e);   // nullopt outside the truth's span
//   double rmse = ekf.planar_rmse();                 // metres; ekf.yaw_rmse(): radians
//
// The truth is interpolated linearly between its samples (yaw along the shorter arc), so an
// estimate stamped between two truth samples is scored against where the robot was then.
// A stream in another frame (odometry in `odom`) is scored after aligning its first sample to
// the truth at that stamp (align_first): the usual way to show an odometry's drift.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace plexus::sinks {

struct PlanarError {
  double planar = 0.0;  // metres
  double yaw = 0.0;     // radians, in [0, pi]
};

class PlanarTrajectory {
 public:
  // Throws plexus::Error when `stamp` does not increase or a value is not finite.
  void add(double stamp, double x, double y, double yaw);
  bool empty() const { return stamps_.empty(); }
  // The truth at `stamp` (interpolated); nullopt outside [first, last] stamp.
  std::optional<PlanarError> error_of(double stamp, double x, double y, double yaw) const;
  // x, y, yaw of the truth at `stamp`; false outside its span.
  bool at(double stamp, double& x, double& y, double& yaw) const;
  double length() const { return length_; }  // metres along the samples

 private:
  std::vector<double> stamps_, x_, y_, yaw_;
  double length_ = 0.0;
};

// A planar rigid motion (SE(2)) that maps one stream's frame onto the truth's.
struct PlanarAlignment {
  double tx = 0.0, ty = 0.0, rotation = 0.0;
  bool set = false;
  void apply(double& x, double& y, double& yaw) const;
};
// The alignment that puts (x, y, yaw) of a stream's first sample onto the truth's (tx, ty, tyaw).
PlanarAlignment align_first(double x, double y, double yaw, double tx, double ty, double tyaw);

class PlanarErrors {
 public:
  void add(const PlanarError& e);
  std::size_t count() const { return n_; }
  double planar_rmse() const;
  double planar_mean() const;
  double yaw_rmse() const;  // radians

 private:
  std::size_t n_ = 0;
  double planar2_ = 0.0, planar_ = 0.0, yaw2_ = 0.0;
};

}  // namespace plexus::sinks
