// segmentation_score.hpp — scores a segmentation against ground-truth labels on the original
// points: found segments (IoU > 0.5), false positives, misses, over- and under-segmentation.
//
//   plexus::sinks::SegmentationScoreOptions options;
//   options.roles.invalid = {0};
//   options.roles.background = {1, 2, 3, 4, 5, 6, 7, 8, 9};
//   options.roles.segment_min_label = 20;             // mOSD: every label >= 20 is a segment
//   const auto cluster_of = plexus::sinks::cluster_of_points(clusters, &voxel_of, labels.size());
//   const plexus::sinks::FrameScore s =
//       plexus::sinks::score_segmentation(cluster_of, clusters.indices.size(), labels, options);
//   // s.tp, s.fp, s.fn, s.f1(), s.over, s.under
//
// The exact definitions are in README.md beside this file.
#pragma once

#include <cstdint>
#include <vector>

#include "plexus/types/clusters.hpp"
#include "plexus/types/index_map.hpp"

namespace plexus::sinks {

// Which ground-truth labels are what. A label listed in both `invalid` and `background` is
// invalid. Every other label >= segment_min_label is a segment; labels below it that are not
// listed count as background.
struct LabelRoles {
  std::vector<std::uint32_t> invalid;     // points that count for nobody
  std::vector<std::uint32_t> background;  // support/background: in cluster sizes, not segments
  std::uint32_t segment_min_label = 1;
};

struct SegmentationScoreOptions {
  LabelRoles roles;
  std::size_t min_points = 100;         // clusters with fewer valid points are ignored
  std::size_t min_segment_points = 100;  // segments with fewer points are ignored
};

// True, false and missed detections of one frame (or summed over frames).
struct DetectionCounts {
  std::int64_t tp = 0;  // segments found by a cluster with IoU > 0.5
  std::int64_t fp = 0;  // scored clusters that found no segment
  std::int64_t fn = 0;  // scored segments no cluster found

  // 0/0 cases: precision is 1 when there were no scored clusters and nothing to find (FN = 0),
  // else 0; recall likewise with FP; F1 = 2TP / (2TP + FP + FN) is 1 when all three are 0.
  double precision() const;
  double recall() const;
  double f1() const;
  DetectionCounts& operator+=(const DetectionCounts& other);
};

struct FrameScore : DetectionCounts {
  std::int64_t over = 0;   // missed segments split among two or more clusters
  std::int64_t under = 0;  // clusters covering at least half of two or more segments
  std::int64_t scored_clusters = 0;
  std::int64_t scored_segments = 0;
};

// The cluster of every original point, or -1: `point_count` entries. Without voxel_of the
// clusters index the original points directly; with it they index voxel_of's target cloud and
// point i takes the cluster of voxel voxel_of->target[i]. Throws plexus::Error when an index is
// out of range, a point or voxel is in two clusters, or the sizes disagree (with a hint to
// connect voxel_of when the clusters' cloud is not the labels' cloud).
std::vector<std::int32_t> cluster_of_points(const Clusters& clusters, const IndexMap* voxel_of,
                                            std::size_t point_count);

// Scores one frame in one pass over the points. cluster_of[i] is point i's cluster in
// [0, cluster_count) or -1; labels[i] its ground truth. Throws plexus::Error when the two sizes
// differ or a cluster id is out of range.
FrameScore score_segmentation(const std::vector<std::int32_t>& cluster_of,
                              std::size_t cluster_count, const std::vector<std::uint32_t>& labels,
                              const SegmentationScoreOptions& options);

}  // namespace plexus::sinks
