// plexus/types/clusters.hpp — a segmentation: index lists into a cloud (port type "Clusters").
//
//   for (const auto& cluster : clusters.indices)
//     for (int i : cluster) use(clusters.cloud->points[i]);
//
// `cloud` is the cloud the indices refer to (shared, never copied). `planes` holds the
// coefficients (a, b, c, d of ax + by + cz + d = 0) of the supporting planes a segmenter
// removed, in the cloud's frame.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"
#include "plexus/types/cloud.hpp"

namespace plexus {

struct Clusters {
  // A segmentation of `cloud`, in the cloud's frame and at its stamp.
  static Clusters of(std::shared_ptr<const Cloud> cloud, std::vector<std::vector<int>> indices,
                     std::vector<std::array<double, 4>> planes = {}) {
    Clusters c;
    c.frame_id = cloud->frame_id;
    c.stamp = cloud->stamp;
    c.cloud = std::move(cloud);
    c.indices = std::move(indices);
    c.planes = std::move(planes);
    return c;
  }

  std::shared_ptr<const Cloud> cloud;
  std::vector<std::vector<int>> indices;
  std::vector<std::array<double, 4>> planes;
  std::string frame_id;
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Clusters, "Clusters")
