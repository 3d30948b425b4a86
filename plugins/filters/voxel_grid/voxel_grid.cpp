// voxel_grid.cpp — voxel downsampling with 64-bit voxel keys and an LSD radix sort.
//
// Three passes over the cloud: bounds of the finite points; one (key, point) entry per finite
// point; then a stable radix sort of the entries and one sweep over the runs of equal keys
// that accumulates each voxel's centroid in double. The sort runs over only as many digits as
// the grid's key range needs (a 1 cm grid over a VGA depth cloud needs 24 bits: two passes),
// and when the key fits 32 bits — the common case, 2^32 cells is a 1 cm grid over a 16 m cube —
// key and point index share one 64-bit word, halving the memory the sort moves.
#include "voxel_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "plexus/error.hpp"

namespace plexus::filters {

namespace {

// Key and point index in one word, key in the high half: sorting words sorts by key.
struct PackedEntry {
  std::uint64_t word;
  static PackedEntry make(std::uint64_t key, std::uint32_t index) {
    return {key << 32 | index};
  }
  std::uint64_t key() const { return word >> 32; }
  std::uint32_t index() const { return static_cast<std::uint32_t>(word); }
  static constexpr int kKeyShift = 32;  // where the key's bits start in sort_word()
  std::uint64_t sort_word() const { return word; }
};

// For grids of more than 2^32 cells.
struct WideEntry {
  std::uint64_t key_;
  std::uint32_t index_;
  static WideEntry make(std::uint64_t key, std::uint32_t index) { return {key, index}; }
  std::uint64_t key() const { return key_; }
  std::uint32_t index() const { return index_; }
  static constexpr int kKeyShift = 0;
  std::uint64_t sort_word() const { return key_; }
};

// Where the grid starts (lowest occupied voxel per axis) and how keys are laid out.
struct Grid {
  float inverse_leaf = 0.0f;
  std::array<std::int64_t, 3> first{};
  std::uint64_t nx = 0, nxy = 0, cells = 0;
};

// floor() for |v| < 2^62, exactly: trunc(v) of a float is an integer float, so the compare
// with it is exact too.
std::int64_t floor_to_int(float v) {
  const auto t = static_cast<std::int64_t>(v);
  return t - static_cast<std::int64_t>(v < static_cast<float>(t));
}

// pcl::VoxelGrid's assignment: the float product p * (1.0f / leaf), floored, per axis.
std::uint64_t voxel_key(const pcl::PointXYZ& p, const Grid& g) {
  const auto ix = static_cast<std::uint64_t>(floor_to_int(p.x * g.inverse_leaf) - g.first[0]);
  const auto iy = static_cast<std::uint64_t>(floor_to_int(p.y * g.inverse_leaf) - g.first[1]);
  const auto iz = static_cast<std::uint64_t>(floor_to_int(p.z * g.inverse_leaf) - g.first[2]);
  return ix + g.nx * iy + g.nxy * iz;
}

bool finite_xyz(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) & std::isfinite(p.y) & std::isfinite(p.z);
}

int bit_width(std::uint64_t v) {
  int bits = 0;
  for (; v != 0; v >>= 1) ++bits;
  return bits;
}

// A stable LSD radix sort over the `key_bits` low bits of the keys, in equal digits of at most
// 12 bits (a 16 KiB histogram per digit stays in L1). The histograms of all digits are
// counted while the keys are made, so the sort itself reads the entries once per digit.
class RadixSort {
 public:
  explicit RadixSort(int key_bits) {
    constexpr int kMaxDigitBits = 12;
    passes_ = (key_bits + kMaxDigitBits - 1) / kMaxDigitBits;
    digit_bits_ = passes_ == 0 ? 0 : (key_bits + passes_ - 1) / passes_;
    buckets_ = std::size_t{1} << digit_bits_;
    mask_ = buckets_ - 1;
    histograms_.assign(passes_ * buckets_, 0);
  }

  void count(std::uint64_t key) {
    for (int p = 0; p < passes_; ++p)
      ++histograms_[p * buckets_ + ((key >> (p * digit_bits_)) & mask_)];
  }

  template <class Entry>
  void sort(std::vector<Entry>& items, std::vector<Entry>& scratch) {
    if (items.size() < 2) return;
    scratch.resize(items.size());
    for (int p = 0; p < passes_; ++p) {
      std::uint32_t* histogram = histograms_.data() + p * buckets_;
      const int shift = Entry::kKeyShift + p * digit_bits_;
      // A digit that every key shares would only copy the entries.
      if (histogram[(items.front().sort_word() >> shift) & mask_] == items.size()) continue;
      std::uint32_t offset = 0;
      for (std::size_t b = 0; b < buckets_; ++b) {
        const std::uint32_t n = histogram[b];
        histogram[b] = offset;
        offset += n;
      }
      for (const Entry& item : items)
        scratch[histogram[(item.sort_word() >> shift) & mask_]++] = item;
      items.swap(scratch);
    }
  }

 private:
  int passes_ = 0, digit_bits_ = 0;
  std::size_t buckets_ = 1;
  std::uint64_t mask_ = 0;
  std::vector<std::uint32_t> histograms_;
};

std::string too_many_cells(const std::array<float, 3>& lo, const std::array<float, 3>& hi,
                           const std::array<double, 3>& cells, double leaf) {
  std::ostringstream msg;
  msg.precision(6);
  msg << "voxel_grid: a leaf of " << leaf << " m over the cloud's extent of "
      << double(hi[0]) - lo[0] << " x " << double(hi[1]) - lo[1] << " x "
      << double(hi[2]) - lo[2] << " m (x " << lo[0] << ".." << hi[0] << ", y " << lo[1] << ".."
      << hi[1] << ", z " << lo[2] << ".." << hi[2] << ") needs " << cells[0] << " x "
      << cells[1] << " x " << cells[2] << " = " << cells[0] * cells[1] * cells[2]
      << " voxels, more than the limit of 2^63 (" << double(kMaxVoxelGridCells)
      << ") a 64-bit voxel key can address; use a larger leaf or crop the cloud first";
  return msg.str();
}

}  // namespace

struct VoxelGridWorkspace::Buffers {
  std::vector<PackedEntry> packed, packed_scratch;
  std::vector<WideEntry> wide, wide_scratch;
  std::vector<std::uint32_t> voxel_labels;
};

VoxelGridWorkspace::VoxelGridWorkspace() : buffers_(std::make_unique<Buffers>()) {}
VoxelGridWorkspace::~VoxelGridWorkspace() = default;

namespace {

template <class Entry>
void voxelize(const pcl::PointCloud<pcl::PointXYZ>& points, const Grid& grid,
              std::size_t finite, const VoxelGridOptions& options,
              const std::vector<std::uint32_t>* labels, std::vector<Entry>& entries,
              std::vector<Entry>& scratch, std::vector<std::uint32_t>& voxel_labels,
              VoxelGridResult& result) {
  entries.resize(finite);
  RadixSort radix(bit_width(grid.cells - 1));
  std::size_t next = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite_xyz(points[i])) continue;
    const std::uint64_t key = voxel_key(points[i], grid);
    radix.count(key);
    entries[next++] = Entry::make(key, static_cast<std::uint32_t>(i));
  }
  radix.sort(entries, scratch);

  const std::size_t min_points = std::max<std::size_t>(1, options.min_points_per_voxel);
  for (std::size_t begin = 0; begin < entries.size();) {
    const std::uint64_t key = entries[begin].key();
    std::size_t end = begin + 1;
    while (end < entries.size() && entries[end].key() == key) ++end;
    const std::size_t count = end - begin;
    if (count >= min_points) {
      const auto voxel = static_cast<std::int32_t>(result.centroids.size());
      double sx = 0.0, sy = 0.0, sz = 0.0;
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t index = entries[k].index();
        const pcl::PointXYZ& p = points[index];
        sx += p.x;
        sy += p.y;
        sz += p.z;
        result.voxel_of[index] = voxel;
      }
      const double scale = 1.0 / static_cast<double>(count);
      result.centroids.push_back(pcl::PointXYZ(static_cast<float>(sx * scale),
                                               static_cast<float>(sy * scale),
                                               static_cast<float>(sz * scale)));
      if (labels != nullptr) {
        voxel_labels.clear();
        for (std::size_t k = begin; k < end; ++k)
          voxel_labels.push_back((*labels)[entries[k].index()]);
        result.labels.push_back(majority_label(voxel_labels));
      }
    }
    begin = end;
  }
}

}  // namespace

std::uint32_t majority_label(std::vector<std::uint32_t>& values) {
  std::sort(values.begin(), values.end());
  std::uint32_t best = values.front();
  std::size_t best_count = 0;
  for (std::size_t begin = 0; begin < values.size();) {
    std::size_t end = begin + 1;
    while (end < values.size() && values[end] == values[begin]) ++end;
    if (end - begin > best_count) {  // strictly more: ties keep the smaller, earlier label
      best = values[begin];
      best_count = end - begin;
    }
    begin = end;
  }
  return best;
}

VoxelGridResult voxel_downsample(const pcl::PointCloud<pcl::PointXYZ>& points,
                                 const VoxelGridOptions& options,
                                 const std::vector<std::uint32_t>* labels,
                                 VoxelGridWorkspace* workspace) {
  const std::size_t n = points.size();
  if (!(options.leaf > 0.0) || !std::isfinite(options.leaf))
    throw Error("voxel_grid: the leaf must be a positive length, got " +
                std::to_string(options.leaf) + " m");
  if (labels != nullptr && labels->size() != n)
    throw Error("voxel_grid: the labels have " + std::to_string(labels->size()) +
                " values but the cloud has " + std::to_string(n) + " points");
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw Error("voxel_grid: the cloud has " + std::to_string(n) +
                " points, more than an IndexMap can address (2^31 - 1)");

  // Bounds of the finite points, as pcl::getMinMax3D computes them.
  std::array<float, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<float>::infinity());
  hi.fill(-std::numeric_limits<float>::infinity());
  std::size_t finite = 0;
  for (const pcl::PointXYZ& p : points) {
    if (!finite_xyz(p)) continue;
    ++finite;
    lo[0] = std::min(lo[0], p.x);
    lo[1] = std::min(lo[1], p.y);
    lo[2] = std::min(lo[2], p.z);
    hi[0] = std::max(hi[0], p.x);
    hi[1] = std::max(hi[1], p.y);
    hi[2] = std::max(hi[2], p.z);
  }
  if (finite == 0)
    throw Error("voxel_grid: the input cloud (" + std::to_string(n) +
                " points) has no finite points");

  // floor(x * inverse_leaf) is monotonic in x, so the bounds' voxels are the lowest and
  // highest occupied ones.
  Grid grid;
  grid.inverse_leaf = 1.0f / static_cast<float>(options.leaf);
  std::array<double, 3> cells{};
  bool fits = true;
  for (int a = 0; a < 3; ++a) {
    const float v_lo = std::floor(lo[a] * grid.inverse_leaf);
    const float v_hi = std::floor(hi[a] * grid.inverse_leaf);
    cells[a] = double(v_hi) - double(v_lo) + 1.0;
    // Voxel indices beyond ±2^62 (or an inf product) cannot be keyed, whatever the extent.
    constexpr double kIndexLimit = 4611686018427387904.0;  // 2^62
    if (!(std::fabs(v_lo) < kIndexLimit && std::fabs(v_hi) < kIndexLimit)) fits = false;
    grid.first[a] = fits ? static_cast<std::int64_t>(v_lo) : 0;
  }
  if (fits) {
    grid.nx = static_cast<std::uint64_t>(cells[0]);
    const auto ny = static_cast<std::uint64_t>(cells[1]);
    const auto nz = static_cast<std::uint64_t>(cells[2]);
    fits = !__builtin_mul_overflow(grid.nx, ny, &grid.nxy) &&
           !__builtin_mul_overflow(grid.nxy, nz, &grid.cells) && grid.cells <= kMaxVoxelGridCells;
  }
  if (!fits) throw Error(too_many_cells(lo, hi, cells, options.leaf));

  VoxelGridResult result;
  result.voxel_of.assign(n, -1);
  result.centroids.header = points.header;
  result.centroids.sensor_origin_ = points.sensor_origin_;
  result.centroids.sensor_orientation_ = points.sensor_orientation_;

  VoxelGridWorkspace local;
  VoxelGridWorkspace::Buffers& b = (workspace != nullptr ? *workspace : local).buffers();
  if (grid.cells <= (std::uint64_t{1} << 32))
    voxelize(points, grid, finite, options, labels, b.packed, b.packed_scratch, b.voxel_labels,
             result);
  else
    voxelize(points, grid, finite, options, labels, b.wide, b.wide_scratch, b.voxel_labels,
             result);

  result.centroids.width = static_cast<std::uint32_t>(result.centroids.size());
  result.centroids.height = 1;
  result.centroids.is_dense = true;
  return result;
}

}  // namespace plexus::filters
