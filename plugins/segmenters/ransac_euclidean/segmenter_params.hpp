// segmenter_params.hpp — the parameters ransac_euclidean and global_plane share, declared and
// read in one place so that both stage types have the same names, ranges and checks.
//
//   plexus::ContractBuilder b("global_plane", plexus::StageKind::segmenter);
//   const PlaneRemovalOptions planes;
//   declare_ransac_params(b, planes);           // distance_threshold, max_iterations
//   declare_axis_params(b);                     // axis, eps_angle
//   declare_sampling_params(b, planes, "");     // seed, score_samples
//   declare_cluster_params(b, ClusterOptions{}); // tolerance, min_points, max_points
//   ...
//   read_plane_params(params, planes_);         // in configure(): all but min_plane_fraction
//   read_cluster_params(params, clusters_);     //   and max_planes, which stay the stage's own
#pragma once

#include <string>

#include "euclidean_clustering.hpp"
#include "plane_removal.hpp"
#include "plexus/contract.hpp"
#include "plexus/params.hpp"

namespace plexus::segmenters {

// distance_threshold (m) and max_iterations, with the defaults of `defaults`.
void declare_ransac_params(plexus::ContractBuilder& builder, const PlaneRemovalOptions& defaults);
// axis (3 numbers, unset by default) and eps_angle (rad, 0.15 when axis comes alone).
void declare_axis_params(plexus::ContractBuilder& builder);
// seed and score_samples of the fast RANSAC; `doc_prefix` starts their doc text (e.g.
// "method fast: " where the stage has another method that ignores them).
void declare_sampling_params(plexus::ContractBuilder& builder, const PlaneRemovalOptions& defaults,
                             const std::string& doc_prefix);
// tolerance (m), min_points and max_points.
void declare_cluster_params(plexus::ContractBuilder& builder, const ClusterOptions& defaults);

// Reads distance_threshold, max_iterations, seed, score_samples, axis and eps_angle into
// `options` (the other fields are left as they are). Throws plexus::ParamError for a zero or
// non-finite axis and for eps_angle without axis.
void read_plane_params(const plexus::Params& params, PlaneRemovalOptions& options);
// Reads tolerance, min_points and max_points; throws plexus::ParamError when max_points is
// below min_points.
void read_cluster_params(const plexus::Params& params, ClusterOptions& options);

}  // namespace plexus::segmenters
