// skeleton_roi.hpp — the region of interest around a robot's skeleton (seed 001, 3.1, eqs. 6–7):
// the points p with d(p) = min_k ‖p − x_k‖ < r_ROI, x_k the interpolation points of every chain
// (eq. 5), and d(p) for each.
//
//   plexus::filters::SkeletonRoi roi(0.4f);                   // r_ROI, metres
//   const auto x = plexus::filters::skeleton_points(skeleton);  // x_k of all chains
//   plexus::filters::RoiPoints r;
//   roi.select(cloud.points, x, r);
//   // r.points: the ROI points in input order; r.distance[i]: d of r.points[i];
//   // r.nearest[i]: the index k of the x_k at that distance (the first on a tie);
//   // r.index_of[j]: the ROI index of input point j, or -1 (outside, or not finite)
//
// Arithmetic (both methods): the squared distance is (dx·dx + dy·dy) + dz·dz in float with
// dx = p.x − x_k.x, d(p) = sqrtf(min_k of it), and p is in the ROI when d(p) < r_ROI (strict, eq. 7).
// skeleton_roi_brute_force() evaluates that for every (p, x_k): the reference. SkeletonRoi::select()
// gets bit-identical sets and distances with a coarse grid (see SkeletonRoi).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/robot.hpp"

namespace plexus::filters {

struct RoiPoints {
  pcl::PointCloud<pcl::PointXYZ> points;  // the ROI points, input order, unorganized
  std::vector<float> distance;            // d(p) of each ROI point, metres (eq. 6)
  std::vector<std::uint32_t> nearest;     // the k of that x_k (the first on a tie), chain order
  std::vector<std::int32_t> index_of;     // per input point: its index in `points`, or -1
  std::size_t finite = 0;                 // finite input points (the ROI fraction's base)
};

// x_k of every chain of `skeleton`, chain by chain (the set eq. 6 minimises over). Throws
// plexus::Error when there is none or one is not finite.
std::vector<Eigen::Vector3f> skeleton_points(const plexus::Skeleton& skeleton);

// The reference: eq. 6 over every x_k for every finite point, then eq. 7.
void skeleton_roi_brute_force(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                              const std::vector<Eigen::Vector3f>& x, float r_roi, RoiPoints& out);

// The fast method. Per call it builds a uniform grid over the x_k's bounding box dilated by
// r_ROI + margin (margin = 1 mm + 10 ppm of the coordinates, far above float rounding), with
// cells of r_ROI / 2 (at most 64 per axis). Per cell it lists the x_k that can be the nearest
// of one of its points: those whose distance to the cell's box is at most r_ROI + margin and at
// most U + margin, U = the smallest over x_k of the farthest distance from x_k to the box (every
// point of the cell is within U of that x_k, so an x_k farther than U is never the nearest).
// A point outside the dilated box, or in a cell with an empty list, is outside the ROI;
// otherwise the nearest of its cell's list gives d(p): runs of consecutive points in one cell
// (an organized cloud's neighbouring pixels) are scanned 8 (AVX2, where the CPU has it) or 4
// at a time, each candidate broadcast to every lane. The squared distances are computed by
// the same expression as the reference's, so the set is the same and d(p) bitwise the same.
// The buffers are kept from call to call; one object serves one call at a time.
class SkeletonRoi {
 public:
  explicit SkeletonRoi(float r_roi);

  float r_roi() const { return r_roi_; }
  // The largest float squared distance s with sqrtf(s) < r_roi: eq. 7 as a comparison of s.
  float squared_threshold() const { return squared_threshold_; }

  // Fills `out` (its buffers are reused). `x` must be non-empty and finite (skeleton_points).
  void select(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<Eigen::Vector3f>& x,
              RoiPoints& out);

  // After select(): the grid's cells and the mean candidate count per non-empty cell.
  std::size_t cells() const { return cell_begin_.empty() ? 0 : cell_begin_.size() - 1; }
  double mean_candidates() const;

 private:
  void build_grid(const std::vector<Eigen::Vector3f>& x);

  float r_roi_;
  float squared_threshold_;
  // The grid: cell (i, j, l) is i + n[0] * (j + n[1] * l); its candidates are
  // c{x,y,z,k}_[cell_begin_[c] .. cell_begin_[c] + cell_count_[c]), ascending in k.
  Eigen::Vector3f box_lo_, box_hi_, inverse_cell_;
  int n_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_begin_;
  std::vector<std::uint32_t> cell_count_;
  std::vector<float> cx_, cy_, cz_;
  std::vector<std::uint32_t> ck_;  // each candidate's k
  // select()'s points to scan: their input index and cell, then their nearest x_k's squared
  // distance and k.
  std::vector<std::uint32_t> scan_point_, scan_cell_, scan_nearest_;
  std::vector<float> scan_best_;
  // Before pruning: the (cell, x_k) pairs within reach, with the squared nearest and farthest
  // distance from x_k to the cell's box; as found, then by cell (list_begin_: CSR offsets).
  struct Visit {
    std::uint32_t cell, k;
    double near2, far2;
  };
  std::vector<Visit> visits_, by_cell_;
  std::vector<std::uint32_t> list_begin_;
};

}  // namespace plexus::filters
