// crop_box.cpp — the point test and the index bookkeeping of the crop_box stage.
#include "crop_box.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "plexus/error.hpp"

namespace plexus::filters {

void require_valid(const CropBox& box) {
  static const char* const kAxis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(box.min[a]) && std::isfinite(box.max[a]) && box.min[a] < box.max[a])
      continue;
    std::ostringstream msg;
    msg << "crop_box: min must be below max on every axis, but on " << kAxis[a] << " min is "
        << box.min[a] << " m and max is " << box.max[a] << " m";
    throw Error(msg.str());
  }
}

CropBoxResult crop_box(const pcl::PointCloud<pcl::PointXYZ>& points, const CropBox& box,
                       const std::vector<std::uint32_t>* labels) {
  require_valid(box);
  const std::size_t n = points.size();
  if (labels != nullptr && labels->size() != n)
    throw Error("crop_box: the labels have " + std::to_string(labels->size()) +
                " values but the cloud has " + std::to_string(n) + " points");
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw Error("crop_box: the cloud has " + std::to_string(n) +
                " points, more than an IndexMap can address (2^31 - 1)");

  CropBoxResult r;
  r.points.header = points.header;
  r.points.sensor_origin_ = points.sensor_origin_;
  r.points.sensor_orientation_ = points.sensor_orientation_;
  r.kept.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const pcl::PointXYZ& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const bool inside = box.min.x() <= p.x && p.x <= box.max.x() && box.min.y() <= p.y &&
                        p.y <= box.max.y() && box.min.z() <= p.z && p.z <= box.max.z();
    if (inside == box.negative) continue;
    r.kept[i] = static_cast<std::int32_t>(r.points.size());
    r.points.push_back(p);
    if (labels != nullptr) r.labels.push_back((*labels)[i]);
  }
  r.points.width = static_cast<std::uint32_t>(r.points.size());
  r.points.height = 1;
  r.points.is_dense = true;
  return r;
}

}  // namespace plexus::filters
