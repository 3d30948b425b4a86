// skeleton_roi.cpp — eqs. 6–7 of seed 001: the reference and the grid method.
#include "skeleton_roi.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "plexus/cpu.hpp"
#include "plexus/error.hpp"

namespace plexus::filters {
namespace {

// Grid cells per r_ROI along each axis.
constexpr double kCellsPerRadius = 2.0;
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxCellsPerAxis = 64;

// The squared distance both methods use, in one place so that they round alike.
inline float squared_distance(float px, float py, float pz, float qx, float qy, float qz) {
  const float dx = px - qx;
  const float dy = py - qy;
  const float dz = pz - qz;
  return (dx * dx + dy * dy) + dz * dz;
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

  // Pass 1: every (cell, x_k) with the cell's box within `reach` of x_k, with the squared
  // nearest and farthest distance from x_k to the box, x_k by x_k. Per axis the gaps and far
  // ends of the cells in reach are computed once; a cell's are their sums.
  visits_.clear();
  for (std::uint32_t k = 0; k < x.size(); ++k) {
    const Eigen::Vector3f& q = x[k];
    int first[3], last[3];
    double near2[3][kMaxCellsPerAxis], far2[3][kMaxCellsPerAxis];
    for (int a = 0; a < 3; ++a) {
      cell_range(a, q[a] - reach, q[a] + reach, first[a], last[a]);
      for (int index = first[a]; index <= last[a]; ++index) {
        const double cell_lo = box_lo_[a] + index * cell_size[a];
        const double cell_hi = cell_lo + cell_size[a];
        const double g = std::max(std::max(cell_lo - q[a], q[a] - cell_hi), 0.0);
        const double f = std::max(std::abs(q[a] - cell_lo), std::abs(q[a] - cell_hi));
        near2[a][index - first[a]] = g * g;
        far2[a][index - first[a]] = f * f;
      }
    }
    for (int l = first[2]; l <= last[2]; ++l) {
      const double nz2 = near2[2][l - first[2]], fz2 = far2[2][l - first[2]];
      for (int j = first[1]; j <= last[1]; ++j) {
        const double nyz2 = nz2 + near2[1][j - first[1]];
        if (nyz2 > reach2) continue;
        const double fyz2 = fz2 + far2[1][j - first[1]];
        const std::size_t row = static_cast<std::size_t>(n_[0]) *
                                (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * l);
        for (int i = first[0]; i <= last[0]; ++i) {
          const double n2 = nyz2 + near2[0][i - first[0]];
          if (n2 > reach2) continue;
          visits_.push_back({static_cast<std::uint32_t>(row + i), k, n2,
                             fyz2 + far2[0][i - first[0]]});
        }
      }
    }
  }
  // Pass 2: the visits by cell (a counting sort, so each cell's stay in ascending k).
  cell_count_.assign(cells, 0);
  for (const auto& v : visits_) ++cell_count_[v.cell];
  list_begin_.resize(cells + 1);
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    list_begin_[c] = total;
    total += cell_count_[c];
  }
  list_begin_[cells] = total;
  by_cell_.resize(total);
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  for (const auto& v : visits_) by_cell_[list_begin_[v.cell] + cell_count_[v.cell]++] = v;

  // Pass 3: keep per cell only the x_k that can be the nearest of one of its points. Every point
  // of the cell is within U = min_k far_k of some x_k, so an x_k with near_k > U + margin never
  // is; nor is one with near_k > reach.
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
    double far_min2 = by_cell_[b].far2;
    for (std::uint32_t s = b + 1; s < e; ++s) far_min2 = std::min(far_min2, by_cell_[s].far2);
    const double bound = std::min(reach, std::sqrt(far_min2) + margin);
    // near <= bound, squared, with room for the rounding of the squares (1 mm of margin is
    // already far above it).
    const double bound2 = bound * bound * (1.0 + 1e-12);
    std::uint32_t kept = 0;
    for (std::uint32_t s = b; s < e; ++s)
      if (by_cell_[s].near2 <= bound2) {
        const std::uint32_t k = by_cell_[s].k;
        cx_.push_back(x[k].x());
        cy_.push_back(x[k].y());
        cz_.push_back(x[k].z());
        ck_.push_back(k);
        ++kept;
      }
    cell_count_[c] = kept;
  }
  cell_begin_[cells] = static_cast<std::uint32_t>(cx_.size());
}

namespace {

// Pass 2 of SkeletonRoi::select(): the points to scan (`scan`, in input order, each with its
// cell) in runs of one cell, `Lanes` points at a time against the cell's candidates, each
// broadcast to every lane; for each, the smallest squared distance and its k. A lane computes
// exactly squared_distance() and keeps the first smallest (candidates ascend in k, and a
// strict < keeps the earlier): the reference's choice. A group of fewer points than lanes
// repeats its last point in the spare lanes and ignores them. Plain floats only: the AVX2
// instance touches no PCL or Eigen type.
struct ScanInput {
  const float* xyz;                 // the cloud's points, 4 floats each (x, y, z, padding)
  const std::uint32_t* scan_point;  // the points to scan, input indices in input order
  const std::uint32_t* scan_cell;   // and their cells
  std::size_t scans;
  const std::uint32_t* cell_begin;  // the grid's candidate lists (SkeletonRoi's members)
  const std::uint32_t* cell_count;
  const float* cx;
  const float* cy;
  const float* cz;
  const std::uint32_t* ck;
  float* best;                      // out, per scanned point: its smallest squared distance
  std::uint32_t* nearest;           // and that x_k's k
};

template <class FloatV, class IntV, int Lanes>
__attribute__((always_inline)) inline void scan_runs(const ScanInput& in) {
  const std::uint32_t* scan_point = in.scan_point;
  const std::uint32_t* scan_cell = in.scan_cell;
  const std::size_t scans = in.scans;
  const float *cx = in.cx, *cy = in.cy, *cz = in.cz;
  const std::uint32_t* ck = in.ck;
  std::size_t s = 0;
  while (s < scans) {
    const std::uint32_t cell = scan_cell[s];
    float lx[Lanes], ly[Lanes], lz[Lanes];
    std::size_t group = 0;
    while (group < Lanes && s + group < scans && scan_cell[s + group] == cell) {
      const float* p = in.xyz + 4 * std::size_t{scan_point[s + group]};
      lx[group] = p[0];
      ly[group] = p[1];
      lz[group] = p[2];
      ++group;
    }
    for (std::size_t l = group; l < Lanes; ++l) {
      lx[l] = lx[group - 1];
      ly[l] = ly[group - 1];
      lz[l] = lz[group - 1];
    }
    FloatV px, py, pz;
    std::memcpy(&px, lx, sizeof px);
    std::memcpy(&py, ly, sizeof py);
    std::memcpy(&pz, lz, sizeof pz);
    FloatV best = px - px + kInf;
    IntV index = IntV{} * 0;
    const std::uint32_t begin = in.cell_begin[cell];
    const std::uint32_t end = begin + in.cell_count[cell];
    for (std::uint32_t c = begin; c < end; ++c) {
      const FloatV dx = px - cx[c];
      const FloatV dy = py - cy[c];
      const FloatV dz = pz - cz[c];
      const FloatV d = (dx * dx + dy * dy) + dz * dz;
      const IntV nearer = d < best;
      best = nearer ? d : best;
      index = nearer ? IntV{} * 0 + static_cast<std::int32_t>(ck[c]) : index;
    }
    for (std::size_t l = 0; l < group; ++l) {
      in.best[s + l] = best[l];
      in.nearest[s + l] = static_cast<std::uint32_t>(index[l]);
    }
    s += group;
  }
}

void scan_runs_sse(const ScanInput& in) { scan_runs<Float4, Int4, 4>(in); }

#if defined(__x86_64__) || defined(__i386__)
using Float8 = float __attribute__((vector_size(32)));
using Int8 = std::int32_t __attribute__((vector_size(32)));
// AVX2 without FMA (a fused multiply-add would round differently from the reference), chosen
// at run time by plexus::use_avx2().
__attribute__((target("avx2"))) void scan_runs_avx2(const ScanInput& in) {
  scan_runs<Float8, Int8, 8>(in);
}
#endif

}  // namespace

void SkeletonRoi::select(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                         const std::vector<Eigen::Vector3f>& x, RoiPoints& out) {
  build_grid(x);
  out.points.clear();
  out.distance.clear();
  out.nearest.clear();
  out.index_of.resize(cloud.size());
  const float lo_x = box_lo_.x(), lo_y = box_lo_.y(), lo_z = box_lo_.z();
  const float hi_x = box_hi_.x(), hi_y = box_hi_.y(), hi_z = box_hi_.z();
  const float inv_x = inverse_cell_.x(), inv_y = inverse_cell_.y(), inv_z = inverse_cell_.z();
  const int nx = n_[0], ny = n_[1], nz = n_[2];
  const std::uint32_t* count = cell_count_.data();
  // Pass 1, without branches: every index_of -1 (pass 2 sets the kept ones), and the points to
  // scan, those that are finite, inside the dilated box (else farther than r_ROI from every
  // x_k on one axis) and in a cell with candidates.
  scan_point_.resize(cloud.size());
  scan_cell_.resize(cloud.size());
  std::size_t scans = 0;
  std::size_t finite_points = 0;
  std::int32_t* index_of = out.index_of.data();
#if defined(__SSE2__)
  // One point as one vector (x, y, z, padding), lanes 0-2 used: the same float operations as
  // the scalar code below, and a truncation that is defined for any input (NaN, huge).
  const __m128 lo4 = _mm_setr_ps(lo_x, lo_y, lo_z, 0.0f);
  const __m128 hi4 = _mm_setr_ps(hi_x, hi_y, hi_z, 0.0f);
  const __m128 inv4 = _mm_setr_ps(inv_x, inv_y, inv_z, 0.0f);
  const __m128i top4 = _mm_setr_epi32(nx - 1, ny - 1, nz - 1, 0);
  const __m128 zero = _mm_setzero_ps();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    index_of[i] = -1;
    const __m128 v = _mm_loadu_ps(cloud[i].data);
    const int finite = _mm_movemask_ps(_mm_cmpeq_ps(_mm_sub_ps(v, v), zero)) & 7;
    const int inside = _mm_movemask_ps(_mm_and_ps(_mm_cmpge_ps(v, lo4), _mm_cmple_ps(v, hi4))) & 7;
    __m128i c = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(v, lo4), inv4));
    const __m128i over = _mm_cmpgt_epi32(c, top4);
    c = _mm_or_si128(_mm_andnot_si128(over, c), _mm_and_si128(over, top4));
    const int ci = _mm_cvtsi128_si32(c);
    const int cj = _mm_cvtsi128_si32(_mm_shuffle_epi32(c, 1));
    const int cl = _mm_cvtsi128_si32(_mm_shuffle_epi32(c, 2));
    // Outside the box the index is garbage: 0 stands in, and the point is not kept.
    const std::uint32_t cell =
        inside == 7 ? static_cast<std::uint32_t>(ci + nx * (cj + ny * cl)) : 0u;
    finite_points += static_cast<std::size_t>(finite == 7);
    scan_point_[scans] = static_cast<std::uint32_t>(i);
    scan_cell_[scans] = cell;
    scans += static_cast<std::size_t>((inside == 7) & (count[cell] > 0));
  }
#else
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    index_of[i] = -1;
    // x − x is 0 for a finite x, NaN otherwise; a NaN fails every comparison.
    finite_points += static_cast<std::size_t>((p.x - p.x == 0.0f) & (p.y - p.y == 0.0f) &
                                              (p.z - p.z == 0.0f));
    const bool inside = (p.x >= lo_x) & (p.x <= hi_x) & (p.y >= lo_y) & (p.y <= hi_y) &
                        (p.z >= lo_z) & (p.z <= hi_z);
    // Outside, the offsets are 0: the conversions below stay defined.
    const float ox = inside ? (p.x - lo_x) * inv_x : 0.0f;
    const float oy = inside ? (p.y - lo_y) * inv_y : 0.0f;
    const float oz = inside ? (p.z - lo_z) * inv_z : 0.0f;
    const int ci = std::min(nx - 1, static_cast<int>(ox));
    const int cj = std::min(ny - 1, static_cast<int>(oy));
    const int cl = std::min(nz - 1, static_cast<int>(oz));
    const auto cell = static_cast<std::uint32_t>(ci + nx * (cj + ny * cl));
    scan_point_[scans] = static_cast<std::uint32_t>(i);
    scan_cell_[scans] = cell;
    scans += static_cast<std::size_t>(inside & (count[cell] > 0));
  }
#endif
  // Pass 2: the candidates of each run of points in one cell.
  static_assert(sizeof(pcl::PointXYZ) == 4 * sizeof(float), "PointXYZ is x, y, z, padding");
  scan_best_.resize(scans);
  scan_nearest_.resize(scans);
  const ScanInput in{cloud.points.empty() ? nullptr : cloud.points.data()->data,
                     scan_point_.data(), scan_cell_.data(), scans, cell_begin_.data(), count,
                     cx_.data(), cy_.data(), cz_.data(), ck_.data(), scan_best_.data(),
                     scan_nearest_.data()};
#if defined(__x86_64__) || defined(__i386__)
  if (plexus::use_avx2())
    scan_runs_avx2(in);
  else
#endif
    scan_runs_sse(in);
  // Eq. 7: the scanned points within r_ROI, in input order.
  for (std::size_t s = 0; s < scans; ++s)
    if (scan_best_[s] <= squared_threshold_)
      keep(cloud[scan_point_[s]], scan_point_[s], std::sqrt(scan_best_[s]), scan_nearest_[s],
           out);
  out.finite = finite_points;
  finish(out);
}

}  // namespace plexus::filters
