// plexus/camera_mount.hpp: a mounted camera body's optical frame.
#include "plexus/camera_mount.hpp"

#include <cmath>

namespace plexus {

Eigen::Isometry3d camera_mount(const std::array<double, 3>& position,
                               const std::array<double, 3>& roll_pitch_yaw_deg) {
  const double deg = M_PI / 180.0;
  const double roll = roll_pitch_yaw_deg[0] * deg, pitch = roll_pitch_yaw_deg[1] * deg,
               yaw = roll_pitch_yaw_deg[2] * deg;
  // Body axes in the parent's (z-y-x), pitch positive down: a rotation about +y by +pitch
  // tilts x (forward) towards -z.
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  // Optical axes in body axes: x right = -y, y down = -z, z forward = +x.
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = body * optical;
  t.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  return t;
}

}  // namespace plexus
