// tum_line.cpp — formatting a TUM trajectory line (snprintf, fixed decimals).
#include "tum_line.hpp"

#include <cmath>
#include <cstdio>

#include "plexus/error.hpp"

namespace plexus::sinks {

std::string tum_line(double stamp, const Eigen::Isometry3d& pose, const std::string& who) {
  if (!std::isfinite(stamp)) throw Error(who + ": a stamp is " + std::to_string(stamp));
  if (!pose.matrix().allFinite())
    throw Error(who + ": the pose at stamp " + std::to_string(stamp) +
                " holds a NaN or infinity");
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = pose.translation();
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, "%.9f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", stamp,
                              t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  if (n < 0 || n >= static_cast<int>(sizeof buf))
    throw Error(who + ": the pose at stamp " + std::to_string(stamp) +
                " does not fit a line (a coordinate beyond 1e200 m?)");
  return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace plexus::sinks
