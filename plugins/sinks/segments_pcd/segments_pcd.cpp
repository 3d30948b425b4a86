// segments_pcd.cpp — per-point segment labels and the binary PCD writer (segments_pcd.hpp).
#include "segments_pcd.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "plexus/error.hpp"

namespace plexus::sinks {

namespace {

void label_clusters(const plexus::Clusters& clusters, std::size_t cloud_size, const char* what,
                    std::vector<std::uint32_t>& labels) {
  labels.assign(cloud_size, 0);
  for (std::size_t k = 0; k < clusters.indices.size(); ++k) {
    const auto id = static_cast<std::uint32_t>(k + 1);
    for (int i : clusters.indices[k]) {
      if (i < 0 || static_cast<std::size_t>(i) >= cloud_size) {
        std::ostringstream m;
        m << "segments_pcd: cluster " << k << " holds index " << i << ", outside the " << what
          << " of " << cloud_size << " points";
        throw plexus::Error(m.str());
      }
      std::uint32_t& label = labels[static_cast<std::size_t>(i)];
      if (label == 0) label = id;
    }
  }
}

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

void segment_labels(const plexus::Cloud& cloud, const plexus::Clusters& clusters,
                    const plexus::IndexMap* voxel_of, std::vector<std::uint32_t>& labels) {
  const std::size_t n = cloud.size();
  if (voxel_of == nullptr) {
    if (clusters.cloud && clusters.cloud.get() != &cloud && clusters.cloud->size() != n) {
      std::ostringstream m;
      m << "segments_pcd: the clusters index a cloud of " << clusters.cloud->size()
        << " points, not the input cloud of " << n
        << " points; when they come from a downsampled cloud, connect voxel_of (e.g. "
           "voxel_of: voxel.voxel_of) so that their labels can be lifted to the original points";
      throw plexus::Error(m.str());
    }
    label_clusters(clusters, n, "input cloud", labels);
  } else {
    if (voxel_of->target.size() != n) {
      std::ostringstream m;
      m << "segments_pcd: voxel_of maps " << voxel_of->target.size()
        << " points, but the input cloud has " << n
        << "; connect the cloud the voxel grid downsampled";
      throw plexus::Error(m.str());
    }
    if (clusters.cloud && clusters.cloud->size() != voxel_of->target_size) {
      std::ostringstream m;
      m << "segments_pcd: the clusters index a cloud of " << clusters.cloud->size()
        << " points, but voxel_of maps into one of " << voxel_of->target_size
        << "; connect the voxel_of of the voxel grid whose output was segmented";
      throw plexus::Error(m.str());
    }
    std::vector<std::uint32_t> voxel_labels;
    label_clusters(clusters, voxel_of->target_size, "downsampled cloud", voxel_labels);
    labels.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t v = voxel_of->target[i];
      if (v < 0) continue;
      if (static_cast<std::size_t>(v) >= voxel_labels.size()) {
        std::ostringstream m;
        m << "segments_pcd: voxel_of maps point " << i << " to " << v << ", outside its "
          << voxel_of->target_size << " target points";
        throw plexus::Error(m.str());
      }
      labels[i] = voxel_labels[static_cast<std::size_t>(v)];
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] != 0 && !finite(cloud.points[i])) labels[i] = 0;
}



void lift_labels(const plexus::Cloud& cloud, const std::vector<std::uint32_t>& values,
                 const plexus::IndexMap* index_of, const std::string& who,
                 std::vector<std::uint32_t>& labels) {
  const std::size_t n = cloud.size();
  if (index_of == nullptr) {
    if (values.size() != n)
      throw plexus::Error(who + ": the labels hold " + std::to_string(values.size()) +
                          " values but the cloud has " + std::to_string(n) +
                          " points; when they label a subset (a region of interest, a "
                          "voxel grid), connect its index map");
    labels = values;
  } else {
    if (index_of->target.size() != n)
      throw plexus::Error(who + ": the index map maps " + std::to_string(index_of->target.size()) +
                          " points, but the cloud has " + std::to_string(n));
    if (index_of->target_size != values.size())
      throw plexus::Error(who + ": the index map maps into " +
                          std::to_string(index_of->target_size) + " points, but the labels hold " +
                          std::to_string(values.size()));
    labels.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t v = index_of->target[i];
      if (v < 0) continue;
      if (static_cast<std::size_t>(v) >= values.size())
        throw plexus::Error(who + ": the index map sends point " + std::to_string(i) + " to " +
                            std::to_string(v) + ", outside its " +
                            std::to_string(values.size()) + " target points");
      labels[i] = values[static_cast<std::size_t>(v)];
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] != 0 && !finite(cloud.points[i])) labels[i] = 0;
}

}  // namespace plexus::sinks
