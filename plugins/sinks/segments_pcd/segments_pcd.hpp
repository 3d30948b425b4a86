// segments_pcd.hpp — a frame's segmentation as per-point labels over the original cloud, and
// the binary PCD file (fields x y z label) that holds them.
//
//   std::vector<std::uint32_t> labels;
//   plexus::sinks::segment_labels(*cloud, *clusters, voxel_of.get(), labels);
//   // labels[i]: 1 + the index of the cluster holding original point i, 0 for none (and NaN)
//   writer.write(dir / plexus::frame_file_name(7, "pcd"), cloud->points, &labels, who);
//   // with a plexus::BinaryPcdWriter (plexus/frame_files.hpp)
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

// Per-point labels of another cloud lifted to the points of `cloud` (the original), into
// `labels`: without `index_of`, `values` labels `cloud` itself (same size); with it, original
// point i gets values[index_of->target[i]], 0 where the map says -1 (a point the other cloud
// does not hold: outside a region of interest, dropped by a voxel grid) and for non-finite
// points. Throws plexus::Error naming `who` and the sizes that disagree.
void lift_labels(const plexus::Cloud& cloud, const std::vector<std::uint32_t>& values,
                 const plexus::IndexMap* index_of, const std::string& who,
                 std::vector<std::uint32_t>& labels);

}  // namespace plexus::sinks
