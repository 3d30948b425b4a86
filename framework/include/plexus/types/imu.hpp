// plexus/types/imu.hpp — the IMU samples of one tick (port type "ImuSamples").
//
//   const auto imu = ctx.input<plexus::ImuSamples>("imu");   // from imu_csv, or a simulator
//   for (const plexus::ImuSample& s : imu->samples)           // ascending stamps
//     yaw += s.angular_velocity.z() * dt;                      // rad/s about the IMU's z
//
// A tick is one camera frame; an IMU at 200 Hz delivers the batch of samples stamped in
// (previous tick, this tick] (docs/architecture.md §5), often several, sometimes none. Stamps
// are the truth: a stage integrates with the stamps' differences, never an assumed rate.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct ImuSample {
  Stamp stamp;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();   // rad/s, in the IMU frame
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // m/s², gravity included
};

struct ImuSamples {
  std::vector<ImuSample> samples;  // ascending stamps, all in (from, to]
  double from = 0.0;               // the previous tick's stamp (seconds)
  double to = 0.0;                 // this tick's stamp
  std::string frame_id = "imu";
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::ImuSamples, "ImuSamples")
