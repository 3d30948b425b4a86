// segmentation_score.cpp — one pass over the original points counting (cluster, segment)
// overlaps, then IoU matching, over- and under-segmentation on those counts.
#include "segmentation_score.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "plexus/error.hpp"

namespace plexus::sinks {

namespace {

double ratio_or(std::int64_t num, std::int64_t den, double if_zero) {
  return den == 0 ? if_zero : static_cast<double>(num) / static_cast<double>(den);
}

// Writes cluster c's indices into `owner`, refusing out-of-range and shared ones; `item` names
// what the indices count ("point", "voxel").
void assign_clusters(const Clusters& clusters, std::vector<std::int32_t>& owner,
                     const std::string& item) {
  const auto size = static_cast<std::int64_t>(owner.size());
  for (std::size_t c = 0; c < clusters.indices.size(); ++c) {
    for (const int index : clusters.indices[c]) {
      if (index < 0 || index >= size)
        throw Error("segmentation_eval: cluster " + std::to_string(c) + " holds index " +
                    std::to_string(index) + " but there are " + std::to_string(size) + " " +
                    item + "s");
      std::int32_t& slot = owner[static_cast<std::size_t>(index)];
      if (slot >= 0)
        throw Error("segmentation_eval: " + item + " " + std::to_string(index) +
                    " is in clusters " + std::to_string(slot) + " and " + std::to_string(c) +
                    "; clusters must be disjoint");
      slot = static_cast<std::int32_t>(c);
    }
  }
}

constexpr std::int32_t kInvalid = -2;
constexpr std::int32_t kBackground = -1;

bool listed(const std::vector<std::uint32_t>& list, std::uint32_t label) {
  return std::find(list.begin(), list.end(), label) != list.end();
}

}  // namespace

double DetectionCounts::precision() const { return ratio_or(tp, tp + fp, fn == 0 ? 1.0 : 0.0); }
double DetectionCounts::recall() const { return ratio_or(tp, tp + fn, fp == 0 ? 1.0 : 0.0); }
double DetectionCounts::f1() const { return ratio_or(2 * tp, 2 * tp + fp + fn, 1.0); }

DetectionCounts& DetectionCounts::operator+=(const DetectionCounts& other) {
  tp += other.tp;
  fp += other.fp;
  fn += other.fn;
  return *this;
}

std::vector<std::int32_t> cluster_of_points(const Clusters& clusters, const IndexMap* voxel_of,
                                            std::size_t point_count) {
  std::vector<std::int32_t> cluster_of(point_count, -1);
  if (voxel_of == nullptr) {
    if (clusters.cloud && clusters.cloud->size() != point_count)
      throw Error("segmentation_eval: the clusters index a cloud of " +
                  std::to_string(clusters.cloud->size()) + " points but the labels have " +
                  std::to_string(point_count) +
                  " values; when the segmenter ran on a voxel_grid output, connect that "
                  "voxel_grid's voxel_of to segmentation_eval's voxel_of");
    assign_clusters(clusters, cluster_of, "point");
    return cluster_of;
  }

  if (voxel_of->target.size() != point_count)
    throw Error("segmentation_eval: voxel_of maps " + std::to_string(voxel_of->target.size()) +
                " points but the labels have " + std::to_string(point_count) +
                " values; connect the labels of the cloud that went into voxel_grid");
  if (clusters.cloud && clusters.cloud->size() != voxel_of->target_size)
    throw Error("segmentation_eval: the clusters index a cloud of " +
                std::to_string(clusters.cloud->size()) + " points but voxel_of maps into " +
                std::to_string(voxel_of->target_size) +
                " voxels; connect the voxel_of of the voxel_grid whose cloud was segmented");
  std::vector<std::int32_t> cluster_of_voxel(voxel_of->target_size, -1);
  assign_clusters(clusters, cluster_of_voxel, "voxel");
  const auto voxels = static_cast<std::int64_t>(voxel_of->target_size);
  for (std::size_t i = 0; i < point_count; ++i) {
    const std::int32_t voxel = voxel_of->target[i];
    if (voxel < 0) continue;
    if (voxel >= voxels)
      throw Error("segmentation_eval: voxel_of maps point " + std::to_string(i) + " to voxel " +
                  std::to_string(voxel) + " of " + std::to_string(voxels));
    cluster_of[i] = cluster_of_voxel[static_cast<std::size_t>(voxel)];
  }
  return cluster_of;
}

FrameScore score_segmentation(const std::vector<std::int32_t>& cluster_of,
                              std::size_t cluster_count, const std::vector<std::uint32_t>& labels,
                              const SegmentationScoreOptions& options) {
  if (cluster_of.size() != labels.size())
    throw Error("segmentation_eval: " + std::to_string(cluster_of.size()) +
                " points have a cluster slot but the labels have " +
                std::to_string(labels.size()) + " values");
  const LabelRoles& roles = options.roles;

  // Label -> role: kInvalid, kBackground, or the segment's index. Labels come in long runs on
  // an organized cloud, so the last one is cached and the map is seldom touched.
  std::unordered_map<std::uint32_t, std::int32_t> role_of_label;
  std::vector<std::int64_t> segment_size;
  auto role_of = [&](std::uint32_t label) {
    const auto found = role_of_label.find(label);
    if (found != role_of_label.end()) return found->second;
    std::int32_t role = kBackground;
    if (listed(roles.invalid, label)) {
      role = kInvalid;
    } else if (!listed(roles.background, label) && label >= roles.segment_min_label) {
      role = static_cast<std::int32_t>(segment_size.size());
      segment_size.push_back(0);
    }
    role_of_label.emplace(label, role);
    return role;
  };

  // (cluster << 32 | segment) -> shared points, accumulated in runs of equal keys.
  std::unordered_map<std::uint64_t, std::int64_t> overlap;
  std::vector<std::int64_t> cluster_size(cluster_count, 0);
  const auto clusters = static_cast<std::int64_t>(cluster_count);
  std::uint32_t last_label = 0;
  std::int32_t last_role = role_of(0);
  std::uint64_t run_key = 0;
  std::int64_t run_length = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != last_label) {
      last_label = labels[i];
      last_role = role_of(last_label);
    }
    if (last_role == kInvalid) continue;
    if (last_role >= 0) ++segment_size[static_cast<std::size_t>(last_role)];
    const std::int32_t cluster = cluster_of[i];
    if (cluster < 0) continue;
    if (cluster >= clusters)
      throw Error("segmentation_eval: point " + std::to_string(i) + " is in cluster " +
                  std::to_string(cluster) + " of " + std::to_string(clusters));
    ++cluster_size[static_cast<std::size_t>(cluster)];
    if (last_role < 0) continue;
    const std::uint64_t key = (static_cast<std::uint64_t>(cluster) << 32) |
                              static_cast<std::uint32_t>(last_role);
    if (key == run_key && run_length > 0) {
      ++run_length;
    } else {
      if (run_length > 0) overlap[run_key] += run_length;
      run_key = key;
      run_length = 1;
    }
  }
  if (run_length > 0) overlap[run_key] += run_length;
  const std::size_t segments = segment_size.size();

  // role_of(0) above may have made a segment of label 0 that no point carries: size 0 never
  // counts, whatever the minimum.
  auto cluster_scored = [&](std::size_t c) {
    return cluster_size[c] > 0 &&
           cluster_size[c] >= static_cast<std::int64_t>(options.min_points);
  };
  auto segment_scored = [&](std::size_t s) {
    return segment_size[s] > 0 &&
           segment_size[s] >= static_cast<std::int64_t>(options.min_segment_points);
  };

  // IoU > 0.5 puts more than half of both the cluster and the segment in their intersection,
  // so each side has at most one match. IoU = n / (a + b - n) > 1/2  <=>  3n > a + b.
  std::vector<std::int32_t> match_of_segment(segments, -1);
  std::vector<std::int32_t> match_of_cluster(cluster_count, -1);
  std::vector<std::int32_t> pieces_of_segment(segments, 0);        // clusters mostly inside it
  std::vector<std::int64_t> piece_points_of_segment(segments, 0);
  std::vector<std::int32_t> halves_of_cluster(cluster_count, 0);   // segments it half covers
  for (const auto& [key, shared] : overlap) {
    const auto c = static_cast<std::size_t>(key >> 32);
    const auto s = static_cast<std::size_t>(key & 0xffffffffu);
    if (!cluster_scored(c) || !segment_scored(s)) {
      if (cluster_scored(c) && 3 * shared > cluster_size[c] + segment_size[s])
        match_of_cluster[c] = static_cast<std::int32_t>(s);  // found an ignored segment
      continue;
    }
    if (3 * shared > cluster_size[c] + segment_size[s]) {
      match_of_segment[s] = static_cast<std::int32_t>(c);
      match_of_cluster[c] = static_cast<std::int32_t>(s);
    }
    if (2 * shared > cluster_size[c]) {
      ++pieces_of_segment[s];
      piece_points_of_segment[s] += shared;
    }
    if (2 * shared >= segment_size[s]) ++halves_of_cluster[c];
  }

  FrameScore score;
  for (std::size_t s = 0; s < segments; ++s) {
    if (!segment_scored(s)) continue;
    ++score.scored_segments;
    if (match_of_segment[s] >= 0) {
      ++score.tp;
      continue;
    }
    ++score.fn;
    if (pieces_of_segment[s] >= 2 && 2 * piece_points_of_segment[s] >= segment_size[s])
      ++score.over;
  }
  for (std::size_t c = 0; c < cluster_count; ++c) {
    if (!cluster_scored(c)) continue;
    ++score.scored_clusters;
    if (match_of_cluster[c] < 0) ++score.fp;
    if (halves_of_cluster[c] >= 2) ++score.under;
  }
  return score;
}

}  // namespace plexus::sinks
