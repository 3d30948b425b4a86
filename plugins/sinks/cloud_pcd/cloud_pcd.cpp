// cloud_pcd.cpp — the binary x y z PCD writer (cloud_pcd.hpp).
#include "cloud_pcd.hpp"

#include <cstring>
#include <sstream>

#include "plexus/atomic_file.hpp"
#include "plexus/error.hpp"

namespace plexus::cloud_pcd {

std::string frame_file_name(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.pcd", static_cast<long long>(frame));
  return name;
}

void PcdWriter::write(const std::filesystem::path& file,
                      const pcl::PointCloud<pcl::PointXYZ>& points) {
  const Eigen::Vector4f& o = points.sensor_origin_;
  const Eigen::Quaternionf& q = points.sensor_orientation_;
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         << "WIDTH " << points.width << "\nHEIGHT " << points.height << "\nVIEWPOINT " << o[0]
         << ' ' << o[1] << ' ' << o[2] << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' '
         << q.z() << "\nPOINTS " << points.size() << "\nDATA binary\n";
  const std::string head = header.str();
  constexpr std::size_t kPointBytes = 12;
  buffer_.resize(head.size() + points.size() * kPointBytes);
  std::memcpy(buffer_.data(), head.data(), head.size());
  char* out = buffer_.data() + head.size();
  for (std::size_t i = 0; i < points.size(); ++i, out += kPointBytes) {
    const pcl::PointXYZ& p = points[i];
    std::memcpy(out, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
  }

  plexus::write_file_atomically(file, buffer_.data(), buffer_.size(), "cloud_pcd");
}

}  // namespace plexus::cloud_pcd
