// voxel_grid.hpp — cubic-voxel downsampling: one centroid per occupied voxel (seed 000, IV-A,
// "a simple voxelization of the PC into a 3D grid with 1cm size").
//
//   plexus::filters::VoxelGridOptions options;
//   options.leaf = 0.01;
//   const auto r = plexus::filters::voxel_downsample(cloud.points, options, &labels.values);
//   // r.centroids: one point per voxel; r.voxel_of[i]: the voxel of input point i, or -1;
//   // r.labels[k]: the majority label of voxel k (only when labels were given)
//
// Voxel assignment is pcl::VoxelGrid's, bit for bit: a point goes to voxel
// floor(p * inverse_leaf) per axis, computed in float with inverse_leaf = 1.0f / float(leaf),
// so both agree on points that sit on a voxel boundary. Output order is ascending voxel key,
// key = i + nx * (j + ny * k) for the voxel indices (i, j, k) counted from the cloud's lowest
// occupied voxel and nx, ny the grid's extent in voxels: x varies fastest, then y, then z —
// the order pcl::VoxelGrid produces too. Unlike pcl::VoxelGrid, which returns the input
// unfiltered (with a warning) when its 32-bit index would overflow, the 64-bit key here
// covers grids of up to 2^63 cells, and a larger one is a plexus::Error, never a silent pass.
//
// Precision: the voxel index is computed in float like the points, so beyond 2^24 voxels from
// the origin along an axis (167 km at 1 cm) neighbouring voxels merge — as in PCL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::filters {

struct VoxelGridOptions {
  double leaf = 0.01;                    // voxel edge, metres (> 0)
  std::size_t min_points_per_voxel = 1;  // voxels with fewer finite points are dropped
};

struct VoxelGridResult {
  pcl::PointCloud<pcl::PointXYZ> centroids;  // unorganized, dense, ordered by voxel key
  std::vector<std::int32_t> voxel_of;        // per input point: index into centroids, or -1
  std::vector<std::uint32_t> labels;         // per centroid: majority label; empty without labels
};

// Scratch buffers voxel_downsample reuses from call to call. A stage keeps one, so that a
// frame does not fault in megabytes of fresh pages (on a VM that alone costs more than the
// voxelisation). One workspace serves one call at a time.
class VoxelGridWorkspace {
 public:
  VoxelGridWorkspace();
  ~VoxelGridWorkspace();
  VoxelGridWorkspace(const VoxelGridWorkspace&) = delete;
  VoxelGridWorkspace& operator=(const VoxelGridWorkspace&) = delete;

  struct Buffers;  // defined in voxel_grid.cpp
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// The largest number of grid cells (extent in voxels, x × y × z) a cloud may span.
inline constexpr std::uint64_t kMaxVoxelGridCells = std::uint64_t{1} << 63;

// Throws plexus::Error (prefixed "voxel_grid: ") when the leaf is not positive and finite,
// `labels` is given with a size other than the cloud's, the cloud has no finite points, or its
// grid would have more than kMaxVoxelGridCells cells (the message gives extent, leaf, limit).
// Non-finite points map to -1, as do the points of voxels under min_points_per_voxel.
// `workspace` may be null (buffers are then allocated for this call only).
VoxelGridResult voxel_downsample(const pcl::PointCloud<pcl::PointXYZ>& points,
                                 const VoxelGridOptions& options,
                                 const std::vector<std::uint32_t>* labels = nullptr,
                                 VoxelGridWorkspace* workspace = nullptr);

// The most frequent value of `values` (non-empty), the smallest one among equally frequent
// ones. Reorders `values`.
std::uint32_t majority_label(std::vector<std::uint32_t>& values);

}  // namespace plexus::filters
