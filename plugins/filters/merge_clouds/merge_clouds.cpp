// merge_clouds.cpp — see merge_clouds.hpp:
//   auto merged = plexus::filters::merge_clouds({{&a, head_from_a}, {&b, head_from_b}}, "head");
#include "merge_clouds.hpp"

#include <cmath>
#include <cstdint>

namespace plexus::filters {

MergedClouds merge_clouds(const std::vector<MergeSource>& sources, const std::string& frame) {
  MergedClouds out;
  out.cloud.frame_id = frame;
  std::size_t total = 0;
  bool stamped = false;
  for (const auto& s : sources) {
    if (!s.cloud) continue;
    total += s.cloud->points.size();
    if (!stamped) {
      out.cloud.stamp = s.cloud->stamp;
      stamped = true;
    }
  }
  out.cloud.points.reserve(total);
  out.maps.resize(sources.size());
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const MergeSource& s = sources[k];
    if (!s.cloud) continue;
    const Eigen::Matrix3f r = s.target_from_camera.linear().cast<float>();
    const Eigen::Vector3f t = s.target_from_camera.translation().cast<float>();
    auto& target = out.maps[k].target;
    target.assign(s.cloud->points.size(), -1);
    for (std::size_t i = 0; i < s.cloud->points.size(); ++i) {
      const auto& p = s.cloud->points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Eigen::Vector3f q = r * Eigen::Vector3f(p.x, p.y, p.z) + t;
      target[i] = static_cast<std::int32_t>(out.cloud.points.size());
      out.cloud.points.push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
    }
  }
  out.cloud.points.width = static_cast<std::uint32_t>(out.cloud.points.size());
  out.cloud.points.height = 1;
  out.cloud.points.is_dense = true;
  for (auto& m : out.maps) m.target_size = out.cloud.points.size();
  return out;
}

}  // namespace plexus::filters
