// plexus/types/scalars.hpp — one number per point of a cloud (port type "PointScalars").
//
//   plexus::PointScalars d;                  // skeleton_roi: d(p) of seed 001, eq. 6
//   d.quantity = "distance to the skeleton"; d.unit = "m";
//   d.values.resize(roi_cloud.size());
//
// values[i] belongs to point i of the cloud it came with, as Labels do; NaN where the
// producer has none. What the number is travels with it, for sinks and for messages.
#pragma once

#include <string>
#include <vector>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct PointScalars {
  std::vector<float> values;
  std::string quantity;  // what the values are, e.g. "distance to the skeleton"
  std::string unit;      // "m", "" for a pure number
  std::string frame_id;
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::PointScalars, "PointScalars")
