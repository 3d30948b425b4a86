// euclidean_clustering.cpp — the fast exact Euclidean clustering and PCL's, for comparison.
#include "euclidean_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "plexus/error.hpp"

namespace plexus::segmenters {

struct ClusteringWorkspace::Buffers {
  struct Entry {
    std::uint64_t key;  // cell key
    std::uint32_t pos;  // position in the compacted (finite) list
  };
  std::vector<int> point_of_pos;       // compacted list: original index of each finite point
  std::vector<Entry> entries, scratch; // radix-sorted by key
  std::vector<float> xyz;              // points in cell order ("slots"), 3 floats each
  std::vector<std::uint64_t> cell_key;
  std::vector<std::int32_t> cell_start;  // first slot of each cell; one extra at the end
  std::vector<std::uint8_t> whole;       // per cell: all its points in one component
  std::vector<std::int32_t> parent;      // union-find over slots
  std::vector<std::int32_t> slot_of_pos;
  std::vector<std::int32_t> component_of_root;
  std::vector<std::size_t> component_size;
  std::vector<std::int32_t> kept_slot;  // per component: its place among the kept clusters, or -1
};

ClusteringWorkspace::ClusteringWorkspace() : buffers_(std::make_unique<Buffers>()) {}
ClusteringWorkspace::~ClusteringWorkspace() = default;

namespace {

using Entry = ClusteringWorkspace::Buffers::Entry;

constexpr int kMaxAxisBits = 21;  // 3 × 21 = 63 key bits

int bit_width(std::uint64_t v) {
  int bits = 0;
  while (v != 0) {
    ++bits;
    v >>= 1;
  }
  return bits;
}

// LSD radix sort of `entries` by the low `key_bits` bits of their key, 11 bits a pass.
void radix_sort(std::vector<Entry>& entries, std::vector<Entry>& scratch, int key_bits) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  scratch.resize(entries.size());
  std::vector<std::size_t> count(kBuckets);
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    std::fill(count.begin(), count.end(), 0);
    for (const Entry& e : entries) ++count[(e.key >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& c : count) {
      const std::size_t n = c;
      c = sum;
      sum += n;
    }
    for (const Entry& e : entries) scratch[count[(e.key >> shift) & (kBuckets - 1)]++] = e;
    entries.swap(scratch);
  }
}

std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];  // path halving
    a = parent[a];
  }
  return a;
}

// Squared distance as FLANN's L2_Simple<float> computes it: ((0 + dx²) + dy²) + dz² in float.
inline float flann_squared_distance(const float* a, const float* b) {
  float result = 0.0f;
  float diff = a[0] - b[0];
  result += diff * diff;
  diff = a[1] - b[1];
  result += diff * diff;
  diff = a[2] - b[2];
  result += diff * diff;
  return result;
}

}  // namespace

void sort_clusters(std::vector<std::vector<int>>& clusters) {
  for (auto& c : clusters)
    if (!std::is_sorted(c.begin(), c.end())) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) {
              if (a.size() != b.size()) return a.size() > b.size();
              return !a.empty() && a.front() < b.front();
            });
}

std::vector<std::vector<int>> euclidean_clusters(const pcl::PointCloud<pcl::PointXYZ>& points,
                                                 const std::vector<int>& indices,
                                                 const ClusterOptions& options,
                                                 ClusteringWorkspace* workspace) {
  if (!(static_cast<float>(options.tolerance) > 0.0f) || !std::isfinite(options.tolerance)) {
    std::ostringstream m;
    m << "euclidean_clusters: tolerance must be positive and finite, got " << options.tolerance;
    throw Error(m.str());
  }
  ClusteringWorkspace local;
  ClusteringWorkspace::Buffers& b = (workspace != nullptr ? *workspace : local).buffers();

  // PCL's radius: extractEuclideanClusters takes a float tolerance, KdTreeFLANN squares it in
  // double and hands FLANN float(radius²).
  const double tolerance_f = static_cast<double>(static_cast<float>(options.tolerance));
  const float radius_squared = static_cast<float>(tolerance_f * tolerance_f);
  // Cell edge: just over the tolerance, so that points of cells two or more steps apart along an
  // axis are farther apart than the tolerance even after float rounding of their distance
  // (relative error < 1e-6): neighbours lie in the 27 cells around a point's own.
  const double edge = tolerance_f * (1.0 + 1e-5);
  const double inverse_edge = 1.0 / edge;

  // The finite points, and their bounding box.
  b.point_of_pos.clear();
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  const int cloud_size = static_cast<int>(points.size());
  for (const int i : indices) {
    if (i < 0 || i >= cloud_size) {
      std::ostringstream m;
      m << "euclidean_clusters: index " << i << " outside the cloud of " << cloud_size
        << " points";
      throw Error(m.str());
    }
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    b.point_of_pos.push_back(i);
    const double c[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  const std::size_t n = b.point_of_pos.size();
  if (n == 0) return {};

  // Cell coordinates are offset by 1 so that every neighbour coordinate is >= 0, and each axis
  // gets room for 1 more cell above the highest, so that key arithmetic never carries.
  int bits[3];
  for (int a = 0; a < 3; ++a) {
    const double extent_cells = std::floor((hi[a] - lo[a]) * inverse_edge);
    bits[a] = extent_cells < std::ldexp(1.0, kMaxAxisBits) - 3.0
                  ? bit_width(static_cast<std::uint64_t>(extent_cells) + 2)
                  : kMaxAxisBits + 1;
    if (bits[a] > kMaxAxisBits) {
      std::ostringstream m;
      m << "euclidean_clusters: the points span " << (hi[a] - lo[a]) << " m along "
        << "xyz"[a] << ", more than 2^" << kMaxAxisBits << " - 3 cells of the tolerance, "
        << options.tolerance << " m";
      throw Error(m.str());
    }
  }
  const int shift_y = bits[2];
  const int shift_x = bits[1] + bits[2];
  const int key_bits = bits[0] + bits[1] + bits[2];
  auto key_of = [&](std::uint64_t x, std::uint64_t y, std::uint64_t z) {
    return (x << shift_x) | (y << shift_y) | z;
  };

  b.entries.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(b.point_of_pos[k])];
    const auto cell = [&](float v, int a) {
      return static_cast<std::uint64_t>(std::floor((v - lo[a]) * inverse_edge)) + 1;
    };
    b.entries[k] = {key_of(cell(p.x, 0), cell(p.y, 1), cell(p.z, 2)),
                    static_cast<std::uint32_t>(k)};
  }
  radix_sort(b.entries, b.scratch, key_bits);

  // Cells: runs of equal keys. Points are numbered in cell order from here on ("slots"), and
  // copied in that order for the pair tests.
  b.xyz.resize(3 * n);
  b.cell_key.clear();
  b.cell_start.clear();
  b.slot_of_pos.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Entry& e = b.entries[k];
    if (k == 0 || e.key != b.cell_key.back()) {
      b.cell_key.push_back(e.key);
      b.cell_start.push_back(static_cast<std::int32_t>(k));
    }
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(b.point_of_pos[e.pos])];
    b.xyz[3 * k] = p.x;
    b.xyz[3 * k + 1] = p.y;
    b.xyz[3 * k + 2] = p.z;
    b.slot_of_pos[e.pos] = static_cast<std::int32_t>(k);
  }
  const std::int32_t cells = static_cast<std::int32_t>(b.cell_key.size());
  b.cell_start.push_back(static_cast<std::int32_t>(n));

  // Union-find over points. The smaller slot becomes the root: any choice would do, this one
  // is deterministic.
  b.parent.resize(n);
  for (std::size_t k = 0; k < n; ++k) b.parent[k] = static_cast<std::int32_t>(k);
  std::vector<std::int32_t>& parent = b.parent;
  auto unite = [&parent](std::int32_t ra, std::int32_t rb) {
    if (ra < rb) std::swap(ra, rb);
    parent[ra] = rb;
    return rb;
  };
  const float* xyz = b.xyz.data();
  const std::int32_t* start = b.cell_start.data();
  const std::uint64_t* keys = b.cell_key.data();

  // Within each cell. A cell whose points end up in one component is "whole": between two whole
  // cells one root comparison, and one neighbour pair at most, settles everything. Point i is
  // tested against the cell's earlier points only until it has joined them and they form one
  // component, so a dense cell (an unvoxelized close surface) costs O(points), not O(points²).
  b.whole.assign(static_cast<std::size_t>(cells), 1);
  for (std::int32_t c = 0; c < cells; ++c) {
    const std::int32_t s0 = start[c], s1 = start[c + 1];
    std::int32_t components = 1;  // among the points of the cell tested so far
    for (std::int32_t i = s0 + 1; i < s1; ++i) {
      bool joined = false;
      for (std::int32_t j = s0; j < i; ++j) {
        if (!(flann_squared_distance(xyz + 3 * i, xyz + 3 * j) < radius_squared)) continue;
        const std::int32_t ri = find_root(parent, i), rj = find_root(parent, j);
        if (ri == rj) continue;
        unite(ri, rj);
        if (joined) --components;  // i bridged two earlier components
        joined = true;
        if (components == 1) break;
      }
      if (!joined) ++components;
    }
    b.whole[c] = components == 1 ? 1 : 0;
  }

  // Between each cell and the 13 of its 26 neighbours that come later in key order: the next
  // cell of its own column (dz = 1) and dz = -1..1 of 4 columns (dx, dy), each found with a
  // pointer that only moves forward, because translating all cells by one offset keeps their
  // key order.
  struct Column {
    int dx, dy;
    std::int32_t next;
  };
  Column columns[4] = {{0, 1, 0}, {1, -1, 0}, {1, 0, 0}, {1, 1, 0}};
  const std::uint64_t mask_y = (std::uint64_t{1} << bits[1]) - 1;
  const std::uint64_t mask_z = (std::uint64_t{1} << bits[2]) - 1;
  for (std::int32_t c = 0; c < cells; ++c) {
    const std::uint64_t key = keys[c];
    const std::uint64_t cx = key >> shift_x;
    const std::uint64_t cy = (key >> shift_y) & mask_y;
    const std::uint64_t cz = key & mask_z;
    const std::int32_t a0 = start[c], a1 = start[c + 1];
    const bool c_whole = b.whole[c] != 0;
    auto visit = [&](std::int32_t other) {
      const std::int32_t b0 = start[other], b1 = start[other + 1];
      if (c_whole && b.whole[other]) {
        const std::int32_t ra = find_root(parent, a0), rb = find_root(parent, b0);
        if (ra == rb) return;
        for (std::int32_t i = a0; i < a1; ++i) {
          bool touch = false;  // a row without branches: cells hold a few points
          for (std::int32_t j = b0; j < b1; ++j)
            touch |= flann_squared_distance(xyz + 3 * i, xyz + 3 * j) < radius_squared;
          if (touch) {
            unite(ra, rb);
            return;
          }
        }
        return;
      }
      for (std::int32_t i = a0; i < a1; ++i) {
        for (std::int32_t j = b0; j < b1; ++j) {
          if (!(flann_squared_distance(xyz + 3 * i, xyz + 3 * j) < radius_squared)) continue;
          const std::int32_t ri = find_root(parent, i), rj = find_root(parent, j);
          if (ri != rj) unite(ri, rj);
        }
      }
    };
    if (c + 1 < cells && keys[c + 1] == key + 1) visit(c + 1);
    for (Column& col : columns) {
      const std::uint64_t x = cx + static_cast<std::uint64_t>(col.dx);
      const std::uint64_t y = cy + static_cast<std::uint64_t>(static_cast<std::int64_t>(col.dy));
      const std::uint64_t first = key_of(x, y, cz - 1);
      const std::uint64_t last = first + 2;
      while (col.next < cells && keys[col.next] < first) ++col.next;
      for (std::int32_t o = col.next; o < cells && keys[o] <= last; ++o) visit(o);
    }
  }

  // Components: count, filter by size, gather in input order (ascending when `indices` is).
  b.component_of_root.assign(n, -1);
  b.component_size.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t r = find_root(parent, static_cast<std::int32_t>(k));
    parent[k] = r;  // fully compressed, for the gathering below
    if (b.component_of_root[r] < 0) {
      b.component_of_root[r] = static_cast<std::int32_t>(b.component_size.size());
      b.component_size.push_back(0);
    }
    ++b.component_size[b.component_of_root[r]];
  }
  std::vector<std::int32_t>& kept_slot = b.kept_slot;
  kept_slot.assign(b.component_size.size(), -1);
  std::vector<std::vector<int>> clusters;
  for (std::size_t k = 0; k < b.component_size.size(); ++k) {
    const std::size_t size = b.component_size[k];
    if (size < options.min_points || size > options.max_points) continue;
    kept_slot[k] = static_cast<std::int32_t>(clusters.size());
    clusters.emplace_back();
    clusters.back().reserve(size);
  }
  if (clusters.empty()) return clusters;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t root = parent[b.slot_of_pos[k]];
    const std::int32_t slot = kept_slot[b.component_of_root[root]];
    if (slot >= 0) clusters[slot].push_back(b.point_of_pos[k]);
  }
  sort_clusters(clusters);
  return clusters;
}

std::vector<std::vector<int>> euclidean_clusters_pcl(
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<int>& indices,
    const ClusterOptions& options) {
  auto finite = std::make_shared<pcl::Indices>();
  finite->reserve(indices.size());
  for (const int i : indices) {
    const pcl::PointXYZ& p = (*cloud)[static_cast<std::size_t>(i)];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(i);
  }
  if (finite->empty()) return {};
  constexpr std::size_t kMaxUnsigned = std::numeric_limits<unsigned int>::max();
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(options.tolerance);
  extraction.setMinClusterSize(
      static_cast<pcl::uindex_t>(std::min(options.min_points, kMaxUnsigned)));
  extraction.setMaxClusterSize(
      static_cast<pcl::uindex_t>(std::min(options.max_points, kMaxUnsigned)));
  // Unsorted neighbours, as PCL itself builds its tree when given none.
  extraction.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(false));
  extraction.setInputCloud(cloud);
  extraction.setIndices(finite);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<int>> clusters;
  clusters.reserve(found.size());
  for (auto& f : found) clusters.emplace_back(f.indices.begin(), f.indices.end());
  sort_clusters(clusters);
  return clusters;
}

}  // namespace plexus::segmenters
