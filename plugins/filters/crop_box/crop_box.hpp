// crop_box.hpp — keeps (or removes) the points inside an axis-aligned box.
//
//   plexus::filters::CropBox box{{-1.0, -2.0, 0.02}, {3.0, 2.0, 1.5}, /*negative=*/false};
//   plexus::filters::require_valid(box);                 // min < max on every axis
//   const auto r = plexus::filters::crop_box(cloud.points, box, &labels.values);
//   // r.points: the finite points kept; r.kept[i]: index of input point i in r.points, or -1
//
// The box is in the frame of the cloud it is applied to, whatever that frame is; faces count
// as inside (min <= p <= max on every axis). Non-finite points are never kept.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::filters {

struct CropBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // metres, in the cloud's frame
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool negative = false;  // false: keep the points inside; true: remove them
};

struct CropBoxResult {
  pcl::PointCloud<pcl::PointXYZ> points;  // unorganized, dense, in input order
  std::vector<std::int32_t> kept;         // per input point: index into points, or -1
  std::vector<std::uint32_t> labels;      // per kept point; empty without labels
};

// Throws plexus::Error naming the axis when min is not below max (or either is not finite).
void require_valid(const CropBox& box);

// Throws plexus::Error when `labels` is given with a size other than the cloud's, or the box
// is invalid.
CropBoxResult crop_box(const pcl::PointCloud<pcl::PointXYZ>& points, const CropBox& box,
                       const std::vector<std::uint32_t>* labels = nullptr);

}  // namespace plexus::filters
