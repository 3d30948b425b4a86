// tum_line.hpp — one line of a TUM trajectory file: `stamp tx ty tz qx qy qz qw`.
//
//   file.append(plexus::sinks::tum_line(pose.stamp, pose.world_from_sensor, "trajectory_tum"));
//   // "12.500000000 1.000000 2.000000 0.000000 0.000000 0.000000 0.382683 0.923880\n"
//
// The stamp with 9 decimals (seconds), the rest with 6 (metres; a unit quaternion with qw >= 0,
// so that one rotation always prints the same way), as evo's `evo_ape tum` and the TUM RGB-D
// benchmark tools read it.
#pragma once

#include <string>

#include <Eigen/Geometry>

namespace plexus::sinks {

// The line, ending in '\n'. Throws plexus::Error, prefixed with `who`, when the stamp or the
// pose holds a NaN or infinity.
std::string tum_line(double stamp, const Eigen::Isometry3d& pose, const std::string& who);

}  // namespace plexus::sinks
