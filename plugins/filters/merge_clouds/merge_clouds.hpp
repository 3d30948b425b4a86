// merge_clouds.hpp — N camera clouds, each in its camera's optical frame, into one cloud in a
// common target frame (seed 002, II: Hubo 2+'s two Asus Xtions 45° apart in pitch on a head
// pitched 30° down), with one IndexMap per input back to its points.
//
//   std::vector<plexus::filters::MergeSource> sources = {
//       {cloud_0.get(), plexus::camera_mount({0, 0, 0.03}, {0, 7.5, 0})},
//       {cloud_1.get(), plexus::camera_mount({0, 0, -0.03}, {0, 52.5, 0})}};
//   plexus::filters::MergedClouds m = plexus::filters::merge_clouds(sources, "head");
//   // m.cloud.frame_id == "head"; m.maps[k].target[i] = index in m.cloud of point i of cloud k
//
// Points with a non-finite coordinate are dropped (target -1). The merged cloud is unorganized
// and holds cloud 0's finite points, then cloud 1's, ..., each in its input order.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"

namespace plexus::filters {

struct MergeSource {
  const Cloud* cloud = nullptr;  // null: an optional input left empty on this tick
  Eigen::Isometry3d target_from_camera = Eigen::Isometry3d::Identity();

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

struct MergedClouds {
  Cloud cloud;                  // in the target frame, unorganized
  std::vector<IndexMap> maps;   // one per source; empty target for a null cloud
};

// Transforms every finite point of every source into `frame` and concatenates them. The stamp
// is the first non-null source's.
MergedClouds merge_clouds(const std::vector<MergeSource>& sources, const std::string& frame);

}  // namespace plexus::filters
