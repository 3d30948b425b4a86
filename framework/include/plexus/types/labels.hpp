// plexus/types/labels.hpp — per-point labels aligned with a Cloud (port type "Labels").
//
// values[i] labels point i of the cloud it came with: ground truth from a source, or segment
// ids from a segmenter. 0 conventionally means "none" (floor, invalid); its meaning is the
// producer's and is documented on its port.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct Labels {
  std::vector<std::uint32_t> values;
  std::string frame_id;
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Labels, "Labels")
