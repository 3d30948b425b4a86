// cloud_pcd.hpp — a point cloud as a binary PCD file (fields x y z), written atomically.
//
//   plexus::cloud_pcd::PcdWriter writer;                  // keep it: its buffer is reused
//   writer.write(dir / plexus::cloud_pcd::frame_file_name(7), cloud->points);
//   // dir/frame_000007.pcd, complete (written under a temporary name, then renamed);
//   // width × height and NaN points kept, readable by pcl::io::loadPCDFile
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::cloud_pcd {

// "frame_000007.pcd" for frame 7: zero-padded, so name order is frame order.
std::string frame_file_name(std::int64_t frame);

class PcdWriter {
 public:
  // Writes `points` (all of them, in order, with their width, height and viewpoint) to
  // `file`: first to a hidden temporary file beside it, then renamed, so `file` is either
  // complete or absent. Throws plexus::Error naming the file when writing fails.
  void write(const std::filesystem::path& file, const pcl::PointCloud<pcl::PointXYZ>& points);

 private:
  std::vector<char> buffer_;
};

}  // namespace plexus::cloud_pcd
