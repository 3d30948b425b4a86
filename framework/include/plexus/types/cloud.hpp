// plexus/types/cloud.hpp — a point cloud with its frame and stamp (port type "Cloud").
//
//   plexus::Cloud c;
//   c.frame_id = "camera";                 // the optical frame until to_world moves it
//   c.points.resize(640 * 480); c.points.width = 640; c.points.height = 480;
//
// Organized (width × height, NaN where the sensor saw nothing) when it came from a depth
// image; unorganized (height 1) after voxelization or cropping. Units are metres.
#pragma once

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/frames.hpp"
#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct Cloud {
  pcl::PointCloud<pcl::PointXYZ> points;
  std::string frame_id;
  Stamp stamp;

  bool organized() const { return points.height > 1; }
  std::size_t size() const { return points.size(); }
};

// Throws plexus::Error naming both frames when `cloud` is not in `expected` — for stages
// that need, say, world-frame points: require_frame(*cloud, kWorldFrame, "voxel_grid").
void require_frame(const Cloud& cloud, const std::string& expected, const std::string& who);

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Cloud, "Cloud")
