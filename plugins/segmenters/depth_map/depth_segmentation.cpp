// depth_segmentation.cpp — RANSAC supporting-plane removal and one-pass union-find labelling of
// an organized cloud's pixel grid (seed 000, IV-B, depth-map-based segmentation).
#include "depth_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "plexus/depth_jump.hpp"
#include "plexus/error.hpp"

namespace plexus::segmenters {
namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

bool is_finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void check(const PointCloud& cloud, const DepthSegmentationOptions& o) {
  if (cloud.height <= 1) {
    std::ostringstream m;
    m << "depth_map needs an organized cloud (a depth image, height > 1), got " << cloud.width
      << " x " << cloud.height << ": connect it to the source's cloud, before any voxelization "
                                  "or cropping that unorganizes it";
    throw plexus::Error(m.str());
  }
  if (static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size())
    throw plexus::Error("depth_map: cloud width x height does not match its point count");
  if (!(o.depth_jump > 0.0)) throw plexus::Error("depth_map: depth_jump must be positive");
  if (!(o.plane_threshold > 0.0))
    throw plexus::Error("depth_map: plane_threshold must be positive");
  if (o.ransac_iterations < 1 || o.ransac_samples < 3)
    throw plexus::Error("depth_map: ransac_iterations >= 1 and ransac_samples >= 3 needed");
  if (!(o.max_angle >= 0.0)) throw plexus::Error("depth_map: max_angle must be >= 0");
  if (o.normal_step < 1) throw plexus::Error("depth_map: normal_step must be >= 1");
  if (o.max_points < o.min_points)
    throw plexus::Error("depth_map: max_points is below min_points");
}

// Least-squares plane through `points[indices]`: the eigenvector of the smallest eigenvalue of
// their covariance. Returns false when fewer than 3 points.
bool fit_plane(const PointCloud& cloud, const std::vector<int>& indices, Eigen::Vector4d& plane) {
  if (indices.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += cloud[i].getVector3fMap().cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d d = cloud[i].getVector3fMap().cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  plane << normal, -normal.dot(mean);
  return plane.allFinite();
}

double distance(const Eigen::Vector4d& plane, const pcl::PointXYZ& p) {
  return std::abs(plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3]);
}

// The best plane of `samples` (most inliers within the threshold among RANSAC hypotheses from
// random triples), refit by least squares to its sample inliers. False when none was found.
bool ransac_plane(const PointCloud& cloud, const std::vector<int>& samples,
                  const DepthSegmentationOptions& o, std::mt19937_64& rng,
                  Eigen::Vector4d& plane) {
  if (samples.size() < 3) return false;
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  std::size_t best_inliers = 0;
  Eigen::Vector4d best;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Eigen::Vector3d a = cloud[samples[pick(rng)]].getVector3fMap().cast<double>();
    const Eigen::Vector3d b = cloud[samples[pick(rng)]].getVector3fMap().cast<double>();
    const Eigen::Vector3d c = cloud[samples[pick(rng)]].getVector3fMap().cast<double>();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (!(norm > 1e-12)) continue;
    n /= norm;
    const Eigen::Vector4d h(n.x(), n.y(), n.z(), -n.dot(a));
    std::size_t inliers = 0;
    for (int i : samples) inliers += distance(h, cloud[i]) <= o.plane_threshold;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = h;
    }
  }
  if (best_inliers < 3) return false;
  std::vector<int> inliers;
  for (int i : samples)
    if (distance(best, cloud[i]) <= o.plane_threshold) inliers.push_back(i);
  return fit_plane(cloud, inliers, plane);
}

// Per pixel still to label (NaN and plane pixels are skipped: only creases between objects
// matter), the unit normal towards the sensor from the grid's differences over ±step pixels
// (one-sided where the image ends, so that creases are cut up to the border); NaN where a
// difference meets a NaN pixel or spans a depth jump (longer than 2 · step times the
// neighbour limit of plexus/depth_jump.hpp), so that no normal straddles an occluding edge and
// cuts a strip off the object behind it.
void compute_normals(const PointCloud& cloud, int step, const Eigen::Vector3f& origin,
                     float jump2, DepthSegmentationWorkspace& w) {
  const int width = static_cast<int>(cloud.width);
  const int height = static_cast<int>(cloud.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  w.normals.assign(cloud.size(), Eigen::Vector3f(nan, nan, nan));
  for (int r = 0; r < height; ++r) {
    const int up = std::max(r - step, 0), down = std::min(r + step, height - 1);
    if (up == down) continue;
    for (int c = 0; c < width; ++c) {
      const int left = std::max(c - step, 0), right = std::min(c + step, width - 1);
      const int i = r * width + c;
      if (left == right || w.parent[i] < 0) continue;
      const Eigen::Vector3f dx =
          cloud[r * width + right].getVector3fMap() - cloud[r * width + left].getVector3fMap();
      const Eigen::Vector3f dy =
          cloud[down * width + c].getVector3fMap() - cloud[up * width + c].getVector3fMap();
      const float span2 =
          static_cast<float>(4 * step * step) *
          plexus::depth_jump_limit2(jump2, (cloud[i].getVector3fMap() - origin).squaredNorm());
      if (!(dx.squaredNorm() <= span2) || !(dy.squaredNorm() <= span2)) continue;
      Eigen::Vector3f n = dx.cross(dy);
      const float norm = n.norm();
      if (!(norm > 0.f) || !std::isfinite(norm)) continue;
      n /= norm;
      if (n.dot(origin - cloud[i].getVector3fMap()) < 0.f) n = -n;
      w.normals[i] = n;
    }
  }
}

// True when the surface folds concavely by more than acos(cos_max) between pixels a and b
// (their normals valid): the normals face each other.
bool concave_crease(const PointCloud& cloud, const DepthSegmentationWorkspace& w, int a, int b,
                    float cos_max) {
  const Eigen::Vector3f& na = w.normals[a];
  const Eigen::Vector3f& nb = w.normals[b];
  if (!std::isfinite(na.x()) || !std::isfinite(nb.x())) return false;
  if (na.dot(nb) >= cos_max) return false;
  return (nb - na).dot(cloud[b].getVector3fMap() - cloud[a].getVector3fMap()) < 0.f;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) parent[b] = a; else parent[a] = b;  // the root is the component's first pixel
}

}  // namespace

void segment_depth_map(const PointCloud& cloud, const DepthSegmentationOptions& o,
                       DepthSegmentationWorkspace& w, DepthSegmentation& out) {
  check(cloud, o);
  out.clusters.clear();
  out.planes.clear();
  out.plane_points.clear();
  const int n = static_cast<int>(cloud.size());
  const int width = static_cast<int>(cloud.width);
  const Eigen::Vector3f origin = cloud.sensor_origin_.head<3>();

  // parent[i] == i marks a pixel still to label; -1 one that never joins (NaN, plane inlier).
  w.parent.assign(n, -1);
  w.candidates.clear();
  for (int i = 0; i < n; ++i)
    if (is_finite(cloud[i])) {
      w.parent[i] = i;
      w.candidates.push_back(i);
    }
  const std::size_t finite = w.candidates.size();

  // Supporting planes: RANSAC on a random subsample, then every remaining inlier removed, so
  // objects standing on the table no longer touch it in the image.
  std::mt19937_64 rng(o.seed);
  for (int k = 0; k < o.max_planes && w.candidates.size() >= 3; ++k) {
    w.samples.clear();
    if (w.candidates.size() <= o.ransac_samples) {
      w.samples = w.candidates;
    } else {
      std::uniform_int_distribution<std::size_t> pick(0, w.candidates.size() - 1);
      for (std::size_t s = 0; s < o.ransac_samples; ++s)
        w.samples.push_back(w.candidates[pick(rng)]);
    }
    Eigen::Vector4d plane;
    if (!ransac_plane(cloud, w.samples, o, rng, plane)) break;
    std::size_t inliers = 0;
    for (int i : w.candidates) inliers += distance(plane, cloud[i]) <= o.plane_threshold;
    if (static_cast<double>(inliers) < o.min_plane_fraction * static_cast<double>(finite) ||
        inliers == 0)
      break;
    std::size_t kept = 0;
    for (int i : w.candidates) {
      if (distance(plane, cloud[i]) <= o.plane_threshold)
        w.parent[i] = -1;
      else
        w.candidates[kept++] = i;
    }
    w.candidates.resize(kept);
    if (plane.head<3>().dot(origin.cast<double>()) + plane[3] < 0.0) plane = -plane;
    out.planes.push_back({plane[0], plane[1], plane[2], plane[3]});
    out.plane_points.push_back(inliers);
  }

  // One pass over the grid: each labelled pixel joins its left and upper neighbours unless the
  // surface jumps between them by more than plexus/depth_jump.hpp allows.
  // With max_angle, the edge between i and its neighbour j is also cut where the normals
  // normal_step pixels beyond each of them fold concavely.
  const bool creases = o.max_angle > 0.0;
  const int h = o.normal_step;
  const int height = static_cast<int>(cloud.height);
  const float cos_max = static_cast<float>(std::cos(o.max_angle));
  const float jump2 = plexus::squared(o.depth_jump);
  if (creases) compute_normals(cloud, h, origin, jump2, w);
  for (int i : w.candidates) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    const float limit2 = plexus::depth_jump_limit2(jump2, (p - origin).squaredNorm());
    const int column = i % width;
    const int row = i / width;
    if (column > 0 && w.parent[i - 1] >= 0 &&
        (cloud[i - 1].getVector3fMap() - p).squaredNorm() <= limit2 &&
        !(creases && column - 1 - h >= 0 && column + h < width &&
          concave_crease(cloud, w, i - 1 - h, i + h, cos_max)))
      unite(w.parent, i, i - 1);
    if (row > 0 && w.parent[i - width] >= 0 &&
        (cloud[i - width].getVector3fMap() - p).squaredNorm() <= limit2 &&
        !(creases && row - 1 - h >= 0 && row + h < height &&
          concave_crease(cloud, w, i - (1 + h) * width, i + h * width, cos_max)))
      unite(w.parent, i, i - width);
  }

  // Component sizes, then clusters of min_points..max_points, largest first (ties: the one
  // whose first pixel comes first), each filled in pixel order, hence ascending.
  w.component_size.assign(n, 0);
  for (int i : w.candidates) {
    w.parent[i] = find_root(w.parent, i);  // flattened: every parent is now a root
    ++w.component_size[w.parent[i]];
  }
  std::vector<int> roots;
  for (int i : w.candidates) {
    const auto size = static_cast<std::size_t>(w.component_size[i]);
    if (w.parent[i] == i && size >= o.min_points && size <= o.max_points) roots.push_back(i);
  }
  std::stable_sort(roots.begin(), roots.end(),
                   [&](int a, int b) { return w.component_size[a] > w.component_size[b]; });
  w.component_cluster.assign(n, -1);
  out.clusters.resize(roots.size());
  for (std::size_t c = 0; c < roots.size(); ++c) {
    w.component_cluster[roots[c]] = static_cast<int>(c);
    out.clusters[c].reserve(static_cast<std::size_t>(w.component_size[roots[c]]));
  }
  for (int i : w.candidates) {
    const int c = w.component_cluster[w.parent[i]];
    if (c >= 0) out.clusters[c].push_back(i);
  }
}

DepthSegmentation segment_depth_map(const PointCloud& cloud, const DepthSegmentationOptions& o) {
  DepthSegmentationWorkspace workspace;
  DepthSegmentation out;
  segment_depth_map(cloud, o, workspace, out);
  return out;
}

}  // namespace plexus::segmenters
