// segments_pcd.hpp — a frame's segmentation as per-point labels over the original cloud, and
// the binary PCD file (fields x y z label) that holds them.
//
//   std::vector<std::uint32_t> labels;
//   plexus::sinks::segment_labels(*cloud, *clusters, voxel_of.get(), labels);
//   // labels[i]: 1 + the index of the cluster holding original point i, 0 for none (and NaN)
//   plexus::sinks::PcdWriter writer;                      // keep it: its buffer is reused
//   writer.write(dir / plexus::sinks::frame_file_name(7), cloud->points, labels);
//   // dir/frame_000007.pcd, complete (written under a temporary name, then renamed)
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/index_map.hpp"

namespace plexus::sinks {

// Labels for the points of `cloud` (the original cloud), into `labels` (resized to its size):
// point i gets k + 1 when cluster k holds it (the first such cluster when several do), 0 when
// none does or when the point is not finite.
// Without `voxel_of`, the clusters must index `cloud` itself: clusters.cloud is `cloud`, or a
// cloud of the same size. With it, the clusters index the cloud voxel_of maps into
// (voxel_of->target_size points, clusters.cloud's size when set) and an original point gets the
// label of the cluster that holds its voxel. Throws plexus::Error naming the mismatch (telling
// to connect voxel_of when the clusters index another cloud) and for indices out of range.
void segment_labels(const plexus::Cloud& cloud, const plexus::Clusters& clusters,
                    const plexus::IndexMap* voxel_of, std::vector<std::uint32_t>& labels);

// "frame_000042.pcd": six digits, so that name order is frame order up to frame 999 999.
std::string frame_file_name(std::int64_t frame);

// Writes binary PCD v0.7 files with fields x y z (F 4) and label (U 4), width and height of
// the points (organized clouds stay organized), VIEWPOINT from their sensor origin and
// orientation, as pcl::io::savePCDFileBinary would.
class PcdWriter {
 public:
  // The whole file goes into a buffer, is written to a hidden temporary name beside `file`
  // (".<name>.tmp") and renamed onto `file`, so the file is either complete or absent. Throws
  // plexus::Error naming the file when labels and points differ in size or writing fails.
  void write(const std::filesystem::path& file, const pcl::PointCloud<pcl::PointXYZ>& points,
             const std::vector<std::uint32_t>& labels);

 private:
  std::vector<char> buffer_;
};

}  // namespace plexus::sinks
