// euclidean_clustering.hpp — Euclidean cluster extraction (seed 000, IV-B: "remaining PCs are
// clustered using PCL's Euclidean Cluster Extraction"), exact and fast, plus PCL's for comparison.
//
//   plexus::segmenters::ClusterOptions options;   // tolerance 3 cm, 100..25000 points
//   plexus::segmenters::ClusteringWorkspace workspace;
//   auto clusters = plexus::segmenters::euclidean_clusters(cloud.points, remaining, options,
//                                                          &workspace);
//   for (const auto& cluster : clusters) use(cluster);  // ascending indices into cloud.points
//
// Both functions cluster the points `indices` names (finite ones; non-finite are skipped) into
// the connected components of the graph joining two points when their squared distance, computed
// in float as FLANN's L2_Simple does, is below float(tolerance_f²) with tolerance_f =
// float(tolerance): exactly the neighbour criterion of pcl::EuclideanClusterExtraction with a
// pcl::search::KdTree (extractEuclideanClusters takes the tolerance as float, KdTreeFLANN squares
// it into a float radius, FLANN's radius search keeps dist < radius). Components with fewer than
// min_points or more than max_points points are dropped, as PCL drops them.
//
// Output order (both functions, so they compare equal): each cluster's indices ascending;
// clusters by size, largest first, equal sizes by their smallest index. (PCL itself sorts by size
// only, leaving equal sizes in no defined order.)
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::segmenters {

struct ClusterOptions {
  double tolerance = 0.03;        // m, > 0: points closer than this join one cluster
  std::size_t min_points = 100;   // smaller clusters are dropped
  std::size_t max_points = 25000; // larger clusters are dropped
};

// Scratch buffers euclidean_clusters reuses from call to call (a stage keeps one, so a frame does
// not fault in fresh pages). One workspace serves one call at a time.
class ClusteringWorkspace {
 public:
  ClusteringWorkspace();
  ~ClusteringWorkspace();
  ClusteringWorkspace(const ClusteringWorkspace&) = delete;
  ClusteringWorkspace& operator=(const ClusteringWorkspace&) = delete;

  struct Buffers;  // defined in euclidean_clustering.cpp
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// The fast exact method. Points go into a grid of cubic cells of edge just over the tolerance,
// so that neighbours lie in the 27 cells around a point's own; the cells come from a radix sort
// of their keys, and each cell's later neighbours from one forward-only pointer per neighbouring
// column, so no hash table and no tree. Union-find over points, first within each cell; between
// two cells whose points are each in one component, one root comparison (and at most the first
// pair within the tolerance) settles them. Throws plexus::Error when the tolerance is not
// positive and finite, an index lies outside the cloud, or the points span more than
// 2^21 - 3 cells along an axis (20 km at 1 cm).
// `workspace` may be null (buffers are then allocated for this call only).
std::vector<std::vector<int>> euclidean_clusters(const pcl::PointCloud<pcl::PointXYZ>& points,
                                                 const std::vector<int>& indices,
                                                 const ClusterOptions& options,
                                                 ClusteringWorkspace* workspace = nullptr);

// pcl::EuclideanClusterExtraction with a pcl::search::KdTree over (cloud, finite `indices`),
// results in the order above: the reference the fast method is tested against, and the stage's
// `method: pcl`.
std::vector<std::vector<int>> euclidean_clusters_pcl(
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<int>& indices,
    const ClusterOptions& options);

// Puts clusters in the order described above (sorts each, then the list).
void sort_clusters(std::vector<std::vector<int>>& clusters);

}  // namespace plexus::segmenters
