// superpixel_kmeans.hpp — over-segmentation of the ROI into k_s superpixels by continuous
// k-means (seed 001, 3.2, Alg. 1, eq. 8; Remark 4: the means of one frame seed the next).
//
//   plexus::segmenters::KMeansOptions options;            // k = 30, max_iterations = 10, ...
//   plexus::segmenters::ContinuousKMeans kmeans(options);
//   std::vector<std::int32_t> cluster_of;                 // per point: its mean, or -1
//   const auto outcome = kmeans.run(cloud.points, cluster_of);   // once per frame
//   const auto clusters = plexus::segmenters::clusters_of(cluster_of, options.k);
//
// One frame: when there are no means yet, k-means++ picks them among the points (deterministic
// for `seed`); then Lloyd iterations — assign every finite point to its nearest mean (squared
// distance in float, (dx·dx + dy·dy) + dz·dz, ties to the lower mean index), move each mean to
// the mean of its points (sums in double) — until no mean moved more than
// `tolerance` or `max_iterations` ran. A mean left without points is re-seeded at the point
// farthest from its own (old) mean (ties: the lower point index; each point re-seeds at most
// one mean; only points at a positive distance), so no mean is ever NaN. The clusters are the
// last assignment; the means the next frame starts from are the last update.
// Fewer finite points than k (or exactly k): each point is its own cluster and the means are
// left as they were; no finite point: no cluster.
//
// kmeans_reference() is the textbook loop; ContinuousKMeans::run() gives the same assignment,
// means and iteration count bit for bit, faster: the first assignment of a frame is a SIMD pass
// over the points (8 lanes with AVX2 where the CPU has it, else 4) that also keeps each
// point's second-nearest distance, and later ones skip a
// point whose bounds prove its mean unchanged (Hamerly, SIAM SDM 2010), with a 0.1 mm safety
// margin on every bound so that float rounding cannot make a skip wrong. Each iteration is one
// pass over the points: loosen the bounds by the last update, assign, add to the sums.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::segmenters {

struct KMeansOptions {
  int k = 30;                  // k_s (seed 001, Remark 3)
  int max_iterations = 10;     // Lloyd iterations per frame, at most
  float tolerance = 0.001f;    // m: converged when no mean moved more than this
  std::uint64_t seed = 1;      // k-means++ on the first frame
};

struct KMeansOutcome {
  int iterations = 0;     // Lloyd iterations run this frame
  bool converged = true;  // the last one moved no mean more than the tolerance
  int reseeded = 0;       // empty clusters re-seeded this frame
  bool seeded = false;    // the means were (re)initialised by k-means++ this frame
};

// k-means++ (Arthur & Vassilvitskii 2007) over the finite points of `cloud`: the first mean a
// uniformly drawn point, each next one a point drawn with probability ∝ its squared distance
// to the nearest mean so far. std::mt19937_64(seed) with its own uniform mapping, so the choice
// is the same on every platform. Needs more than k finite points.
std::vector<Eigen::Vector3f> kmeans_plus_plus(const pcl::PointCloud<pcl::PointXYZ>& cloud, int k,
                                              std::uint64_t seed);

// The textbook loop (Alg. 1). `means`: in, the previous frame's (empty on the first frame); out,
// this frame's. `cluster_of`: per point of `cloud`, its cluster or -1 (not finite).
KMeansOutcome kmeans_reference(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                               const KMeansOptions& options, std::vector<Eigen::Vector3f>& means,
                               std::vector<std::int32_t>& cluster_of);

class PointSums;  // superpixel_kmeans.cpp: the update step's sums

// The fast method; keeps the means (and its buffers) from frame to frame.
class ContinuousKMeans {
 public:
  explicit ContinuousKMeans(KMeansOptions options);

  KMeansOutcome run(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                    std::vector<std::int32_t>& cluster_of);

  const KMeansOptions& options() const { return options_; }
  const std::vector<Eigen::Vector3f>& means() const { return means_; }
  // After run(): points whose nearest mean was searched again after the first assignment.
  std::size_t rescanned() const { return rescanned_; }

 private:
  void full_assignment(PointSums& sums);
  void copy_means();
  KMeansOptions options_;
  std::vector<Eigen::Vector3f> means_;
  std::vector<std::uint32_t> index_;   // the finite points' indices in the cloud
  std::vector<float> x_, y_, z_;       // and their coordinates (SoA)
  std::vector<float> mx_, my_, mz_;    // the means' coordinates (SoA, padded to 8)
  std::vector<std::int32_t> assigned_;
  std::vector<float> upper_, lower_;   // Hamerly's bounds, metres
  std::size_t rescanned_ = 0;
};

// The clusters as index lists: list i holds the points of cluster i in increasing index order;
// empty clusters are left out, so no list is empty.
std::vector<std::vector<int>> clusters_of(const std::vector<std::int32_t>& cluster_of, int k);

}  // namespace plexus::segmenters
