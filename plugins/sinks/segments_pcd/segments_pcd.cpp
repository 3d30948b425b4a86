// segments_pcd.cpp — per-point segment labels and the binary PCD writer (segments_pcd.hpp).
#include "segments_pcd.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "plexus/atomic_file.hpp"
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

std::string frame_file_name(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.pcd", static_cast<long long>(frame));
  return name;
}

void PcdWriter::write(const std::filesystem::path& file,
                      const pcl::PointCloud<pcl::PointXYZ>& points,
                      const std::vector<std::uint32_t>& labels) {
  if (labels.size() != points.size()) {
    std::ostringstream m;
    m << "segments_pcd: " << labels.size() << " labels for " << points.size() << " points ("
      << file.string() << ")";
    throw plexus::Error(m.str());
  }
  const Eigen::Vector4f& o = points.sensor_origin_;
  const Eigen::Quaternionf& q = points.sensor_orientation_;
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
         << "WIDTH " << points.width << "\nHEIGHT " << points.height << "\nVIEWPOINT " << o[0]
         << ' ' << o[1] << ' ' << o[2] << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' '
         << q.z() << "\nPOINTS " << points.size() << "\nDATA binary\n";
  const std::string head = header.str();
  constexpr std::size_t kPointBytes = 16;
  buffer_.resize(head.size() + points.size() * kPointBytes);
  std::memcpy(buffer_.data(), head.data(), head.size());
  char* out = buffer_.data() + head.size();
  for (std::size_t i = 0; i < points.size(); ++i, out += kPointBytes) {
    const pcl::PointXYZ& p = points[i];
    std::memcpy(out, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &labels[i], 4);
  }

  plexus::write_file_atomically(file, buffer_.data(), buffer_.size(), "segments_pcd");
}

}  // namespace plexus::sinks
