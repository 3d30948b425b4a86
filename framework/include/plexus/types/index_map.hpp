// plexus/types/index_map.hpp — maps the points of one cloud to those of another (port "IndexMap").
//
// voxel_grid publishes one: target[i] is the index, in the downsampled cloud, of the voxel
// that original point i fell into, or -1 for a point that was dropped (NaN). A stage that
// segmented the downsampled cloud lifts its result back to the original points through it:
//
//   for (std::size_t i = 0; i < map.target.size(); ++i)
//     if (map.target[i] >= 0) original_label[i] = voxel_label[map.target[i]];
#pragma once

#include <cstdint>
#include <vector>

#include "plexus/port_type.hpp"

namespace plexus {

struct IndexMap {
  std::vector<std::int32_t> target;  // one entry per source point
  std::size_t target_size = 0;       // number of points in the target cloud
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::IndexMap, "IndexMap")
