// skeleton_roi.cpp — eqs. 6–7 of seed 001: the reference and the grid method.
#include "skeleton_roi.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "plexus/error.hpp"

namespace plexus::filters {
namespace {

// Candidates are scanned kLanes at a time, as one vector of 4 floats.
constexpr std::size_t kLanes = 4;
// Grid cells per r_ROI along each axis.
constexpr double kCellsPerRadius = 3.0;
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxCellsPerAxis = 64;
// Padding candidates sit here: their squared distance to any point is +inf.
constexpr float kFar = 1e30f;

// The squared distance both methods use, in one place so that they round alike.
inline float squared_distance(float px, float py, float pz, float qx, float qy, float qz) {
  const float dx = px - qx;
  const float dy = py - qy;
  const float dz = pz - qz;
  return (dx * dx + dy * dy) + dz * dz;
}

// min(best, squared distance of p to each of the 4 candidates at q), lane by lane, and in
// `index` the k of the candidate that gave it (the earlier one on a tie: a strict <).
inline void lane_min(Float4& best, Int4& index, Float4 px, Float4 py, Float4 pz, const float* qx,
                     const float* qy, const float* qz, const std::uint32_t* qk) {
  Float4 x, y, z;
  Int4 k;
  std::memcpy(&x, qx, sizeof x);
  std::memcpy(&y, qy, sizeof y);
  std::memcpy(&z, qz, sizeof z);
  std::memcpy(&k, qk, sizeof k);
  const Float4 dx = px - x;
  const Float4 dy = py - y;
  const Float4 dz = pz - z;
  const Float4 s = (dx * dx + dy * dy) + dz * dz;
  const Int4 nearer = s < best;  // all ones or 0 per lane
  best = s < best ? s : best;
  index = (index & ~nearer) | (k & nearer);
}

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void start(const pcl::PointCloud<pcl::PointXYZ>& cloud, RoiPoints& out) {
  out.points.clear();
  out.distance.clear();
  out.nearest.clear();
  out.index_of.assign(cloud.size(), -1);
  out.finite = 0;
}

void keep(const pcl::PointXYZ& p, std::size_t input_index, float distance, std::uint32_t nearest,
          RoiPoints& out) {
  out.index_of[input_index] = static_cast<std::int32_t>(out.points.size());
  out.points.points.push_back(p);
  out.distance.push_back(distance);
  out.nearest.push_back(nearest);
}

void finish(RoiPoints& out) {
  out.points.width = static_cast<std::uint32_t>(out.points.size());
  out.points.height = 1;
  out.points.is_dense = true;
}

}  // namespace

std::vector<Eigen::Vector3f> skeleton_points(const plexus::Skeleton& skeleton) {
  std::vector<Eigen::Vector3f> x;
  x.reserve(skeleton.point_count());
  for (const auto& chain : skeleton.chains)
    for (std::size_t k = 0; k < chain.points.size(); ++k) {
      const Eigen::Vector3f& p = chain.points[k];
      if (!p.allFinite())
        throw plexus::Error("skeleton chain '" + chain.name + "': interpolation point " +
                            std::to_string(k) + " is not finite");
      x.push_back(p);
    }
  if (x.empty())
    throw plexus::Error("the skeleton has no interpolation points x_k (" +
                        std::to_string(skeleton.chains.size()) +
                        " chains): there is nothing to measure d(p) to (seed 001, eq. 6)");
  return x;
}

// seed 001, eqs. 6 and 7, literally.
void skeleton_roi_brute_force(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                              const std::vector<Eigen::Vector3f>& x, float r_roi, RoiPoints& out) {
  start(cloud, out);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    if (!finite(p)) continue;
    ++out.finite;
    float best = std::numeric_limits<float>::infinity();
    std::uint32_t nearest = 0;
    for (std::uint32_t k = 0; k < x.size(); ++k) {
      const float s = squared_distance(p.x, p.y, p.z, x[k].x(), x[k].y(), x[k].z());
      if (s < best) {
        best = s;
        nearest = k;
      }
    }
    const float d = std::sqrt(best);
    if (d < r_roi) keep(p, i, d, nearest, out);
  }
  finish(out);
}

SkeletonRoi::SkeletonRoi(float r_roi) : r_roi_(r_roi) {
  // sqrtf is correctly rounded, hence monotonic: {s : sqrtf(s) < r} is [0, t] for one float t.
  float t = r_roi * r_roi;
  while (t > 0.0f && std::sqrt(t) >= r_roi) t = std::nextafter(t, 0.0f);
  while (std::sqrt(std::nextafter(t, std::numeric_limits<float>::infinity())) < r_roi)
    t = std::nextafter(t, std::numeric_limits<float>::infinity());
  squared_threshold_ = t;
}

double SkeletonRoi::mean_candidates() const {
  std::size_t used = 0;
  std::size_t total = 0;
  for (std::uint32_t count : cell_count_)
    if (count > 0) {
      ++used;
      total += count;
    }
  return used ? static_cast<double>(total) / static_cast<double>(used) : 0.0;
}

void SkeletonRoi::build_grid(const std::vector<Eigen::Vector3f>& x) {
  Eigen::Vector3f lo = x.front();
  Eigen::Vector3f hi = x.front();
  for (const auto& q : x) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const float scale = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) + r_roi_;
  const double margin = 1e-3 + 1e-5 * scale;
  const double reach = static_cast<double>(r_roi_) + margin;
  const double reach2 = reach * reach;
  box_lo_ = lo.array() - static_cast<float>(reach);
  box_hi_ = hi.array() + static_cast<float>(reach);

  std::size_t cells = 1;
  double cell_size[3];
  for (int a = 0; a < 3; ++a) {
    const double extent = static_cast<double>(box_hi_[a]) - box_lo_[a];
    n_[a] = std::clamp(static_cast<int>(std::ceil(extent / (r_roi_ / kCellsPerRadius))), 1,
                       kMaxCellsPerAxis);
    cell_size[a] = extent / n_[a];
    inverse_cell_[a] = static_cast<float>(1.0 / cell_size[a]);
    cells *= static_cast<std::size_t>(n_[a]);
  }
  auto cell_range = [&](int a, double from, double to, int& first, int& last) {
    first = std::max(0, static_cast<int>(std::floor((from - box_lo_[a]) / cell_size[a])));
    last = std::min(n_[a] - 1, static_cast<int>(std::floor((to - box_lo_[a]) / cell_size[a])));
  };
  auto gap = [&](int a, int index, double q) {
    const double cell_lo = box_lo_[a] + index * cell_size[a];
    return std::max({cell_lo - q, q - (cell_lo + cell_size[a]), 0.0});
  };
  // Every cell whose box is within `reach` of x_k: per row (j, l) of cells, the x range that
  // is left once the row's y and z gaps are taken.
  auto for_each_cell_near = [&](const Eigen::Vector3f& q, auto&& visit) {
    int j0, j1, l0, l1;
    cell_range(1, q.y() - reach, q.y() + reach, j0, j1);
    cell_range(2, q.z() - reach, q.z() + reach, l0, l1);
    for (int l = l0; l <= l1; ++l) {
      const double gz = gap(2, l, q.z());
      for (int j = j0; j <= j1; ++j) {
        const double gy = gap(1, j, q.y());
        const double rest2 = reach2 - gy * gy - gz * gz;
        if (rest2 < 0.0) continue;
        const double rx = std::sqrt(rest2);
        int i0, i1;
        cell_range(0, q.x() - rx, q.x() + rx, i0, i1);
        const std::size_t row = static_cast<std::size_t>(n_[0]) *
                                (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * l);
        for (int i = i0; i <= i1; ++i) visit(row + i, i, j, l);
      }
    }
  };

  // Pass 1: count; pass 2: fill the lists (CSR) with each candidate's nearest and farthest
  // distance to the cell's box.
  cell_count_.assign(cells, 0);
  for (const auto& q : x) for_each_cell_near(q, [&](std::size_t c, int, int, int) { ++cell_count_[c]; });
  list_begin_.resize(cells + 1);
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    list_begin_[c] = total;
    total += cell_count_[c];
  }
  list_begin_[cells] = total;
  list_point_.resize(total);
  list_near_.resize(total);
  list_far_.resize(total);
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  for (std::uint32_t k = 0; k < x.size(); ++k) {
    const Eigen::Vector3f& q = x[k];
    for_each_cell_near(q, [&](std::size_t c, int i, int j, int l) {
      const int index[3] = {i, j, l};
      double near2 = 0.0, far2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double g = gap(a, index[a], q[a]);
        const double cell_lo = box_lo_[a] + index[a] * cell_size[a];
        const double f = std::max(std::abs(q[a] - cell_lo), std::abs(q[a] - (cell_lo + cell_size[a])));
        near2 += g * g;
        far2 += f * f;
      }
      const std::size_t slot = list_begin_[c] + cell_count_[c]++;
      list_point_[slot] = k;
      list_near_[slot] = std::sqrt(near2);
      list_far_[slot] = std::sqrt(far2);
    });
  }

  // Pass 3: keep per cell only the x_k that can be the nearest of one of its points. Every point
  // of the cell is within U = min_k far_k of some x_k, so an x_k with near_k > U + margin never
  // is; nor is one with near_k > reach. The kept lists are padded to kLanes with points at
  // infinity.
  cell_begin_.resize(cells + 1);
  cx_.clear();
  cy_.clear();
  cz_.clear();
  ck_.clear();
  for (std::size_t c = 0; c < cells; ++c) {
    cell_begin_[c] = static_cast<std::uint32_t>(cx_.size());
    const std::uint32_t b = list_begin_[c], e = list_begin_[c + 1];
    if (b == e) {
      cell_count_[c] = 0;
      continue;
    }
    double bound = reach;
    for (std::uint32_t s = b; s < e; ++s) bound = std::min(bound, list_far_[s] + margin);
    std::uint32_t kept = 0;
    for (std::uint32_t s = b; s < e; ++s)
      if (list_near_[s] <= bound) {
        const Eigen::Vector3f& q = x[list_point_[s]];
        cx_.push_back(q.x());
        cy_.push_back(q.y());
        cz_.push_back(q.z());
        ck_.push_back(list_point_[s]);  // ascending k within the cell: pass 2 filled them so
        ++kept;
      }
    cell_count_[c] = kept;
    while (cx_.size() % kLanes != 0) {
      cx_.push_back(kFar);
      cy_.push_back(kFar);
      cz_.push_back(kFar);
      ck_.push_back(0);
    }
  }
  cell_begin_[cells] = static_cast<std::uint32_t>(cx_.size());
}

void SkeletonRoi::select(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                         const std::vector<Eigen::Vector3f>& x, RoiPoints& out) {
  build_grid(x);
  start(cloud, out);
  const float t2 = squared_threshold_;
  const float lo_x = box_lo_.x(), lo_y = box_lo_.y(), lo_z = box_lo_.z();
  const float hi_x = box_hi_.x(), hi_y = box_hi_.y(), hi_z = box_hi_.z();
  const float inv_x = inverse_cell_.x(), inv_y = inverse_cell_.y(), inv_z = inverse_cell_.z();
  const int nx = n_[0], ny = n_[1], nz = n_[2];
  const float* cx = cx_.data();
  const float* cy = cy_.data();
  const float* cz = cz_.data();
  const std::uint32_t* ck = ck_.data();
  std::size_t finite_points = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    // Branch-free: x − x is 0 for a finite x, NaN otherwise; a NaN fails every comparison.
    finite_points += static_cast<std::size_t>((p.x - p.x == 0.0f) & (p.y - p.y == 0.0f) &
                                              (p.z - p.z == 0.0f));
    // Outside the dilated box (or not finite): farther than r_ROI from every x_k on one axis.
    const bool inside = (p.x >= lo_x) & (p.x <= hi_x) & (p.y >= lo_y) & (p.y <= hi_y) &
                        (p.z >= lo_z) & (p.z <= hi_z);
    if (!inside) continue;
    const int ci = std::min(nx - 1, static_cast<int>((p.x - lo_x) * inv_x));
    const int cj = std::min(ny - 1, static_cast<int>((p.y - lo_y) * inv_y));
    const int cl = std::min(nz - 1, static_cast<int>((p.z - lo_z) * inv_z));
    const std::size_t cell = static_cast<std::size_t>(ci) +
                             static_cast<std::size_t>(nx) *
                                 (static_cast<std::size_t>(cj) + static_cast<std::size_t>(ny) * cl);
    const std::uint32_t begin = cell_begin_[cell];
    const std::uint32_t end = cell_begin_[cell + 1];
    if (begin == end) continue;
    // One 4-float vector of lanes (GCC/Clang vector extensions: SSE on x86-64, NEON on ARM),
    // each lane the same scalar expression as squared_distance().
    const Float4 px = {p.x, p.x, p.x, p.x};
    const Float4 py = {p.y, p.y, p.y, p.y};
    const Float4 pz = {p.z, p.z, p.z, p.z};
    Float4 lanes = {kInf, kInf, kInf, kInf};
    Int4 index = {0, 0, 0, 0};
    for (std::uint32_t b = begin; b < end; b += kLanes)
      lane_min(lanes, index, px, py, pz, cx + b, cy + b, cz + b, ck + b);
    // The lanes' minimum; of equal ones the smallest k, as the reference's strict < over
    // ascending k keeps the first (within a lane the candidates ascend in k too).
    float best = lanes[0];
    std::uint32_t nearest = static_cast<std::uint32_t>(index[0]);
    for (std::size_t l = 1; l < kLanes; ++l) {
      const auto k = static_cast<std::uint32_t>(index[l]);
      if (lanes[l] < best || (lanes[l] == best && k < nearest)) {
        best = lanes[l];
        nearest = k;
      }
    }
    if (best <= t2) keep(p, i, std::sqrt(best), nearest, out);
  }
  out.finite = finite_points;
  finish(out);
}

}  // namespace plexus::filters
