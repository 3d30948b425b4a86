// normal_region.cpp — normals, support growth and convex object components (see the header).
#include "normal_region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <pcl/kdtree/kdtree_flann.h>

#include "plexus/depth_jump.hpp"

namespace plexus::segmenters {
namespace {

using Vec3 = Eigen::Vector3f;
constexpr int kCurvatureBuckets = 64;
constexpr float kMinNormalNorm = 1e-12f;

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Sum over the inclusive pixel box [u0, u1] × [v0, v1] of an integral image with a zero first
// row and column, (w + 1) × (h + 1).
template <class T>
T box_sum(const std::vector<T>& integral, int stride, int u0, int v0, int u1, int v1) {
  return integral[(v1 + 1) * stride + u1 + 1] - integral[v0 * stride + u1 + 1] -
         integral[(v1 + 1) * stride + u0] + integral[v0 * stride + u0];
}

template <class T, class Value>
void integrate(std::vector<T>& integral, int w, int h, T zero, Value value) {
  const int stride = w + 1;
  integral.assign(static_cast<std::size_t>(stride) * (h + 1), zero);
  for (int v = 0; v < h; ++v) {
    T row = zero;
    for (int u = 0; u < w; ++u) {
      row += value(v * w + u);
      integral[(v + 1) * stride + u + 1] = integral[v * stride + u + 1] + row;
    }
  }
}

// Organized: a neighbour pair is linked when both are finite and closer than
// plexus/depth_jump.hpp allows (pixel spacing and depth noise grow with range). links[i]: bit 0 the right
// neighbour, bit 1 the one below.
void organized_normals(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Vec3& origin,
                       const NormalRegionOptions& o, NormalRegionWorkspace& ws,
                       std::vector<std::uint8_t>& links) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const std::size_t n = cloud.size();
  const float jump2 = plexus::squared(o.depth_jump);
  links.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      const pcl::PointXYZ& p = cloud[i];
      if (!finite(p)) continue;
      const Vec3 pi = p.getVector3fMap();
      const float limit = plexus::depth_jump_limit2(jump2, (pi - origin).squaredNorm());
      if (u + 1 < w && finite(cloud[i + 1]) &&
          (cloud[i + 1].getVector3fMap() - pi).squaredNorm() < limit)
        links[i] |= 1;
      if (v + 1 < h && finite(cloud[i + w]) &&
          (cloud[i + w].getVector3fMap() - pi).squaredNorm() < limit)
        links[i] |= 2;
    }
  }
  // Averaged 3-D gradients (PCL's AVERAGE_3D_GRADIENT idea): the sums of the linked horizontal
  // and vertical differences over the window span the tangent plane.
  const Vec3 zero = Vec3::Zero();
  integrate(ws.integral_a, w, h, zero, [&](int i) -> Vec3 {
    return (links[i] & 1) ? Vec3(cloud[i + 1].getVector3fMap() - cloud[i].getVector3fMap())
                          : zero;
  });
  integrate(ws.integral_b, w, h, zero, [&](int i) -> Vec3 {
    return (links[i] & 2) ? Vec3(cloud[i + w].getVector3fMap() - cloud[i].getVector3fMap())
                          : zero;
  });
  const int r = o.window, stride = w + 1;
  ws.normals.assign(n, zero);
  ws.valid.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    const int v0 = std::max(0, v - r), v1 = std::min(h - 1, v + r);
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!finite(cloud[i])) continue;
      const int u0 = std::max(0, u - r), u1 = std::min(w - 1, u + r);
      const Vec3 a = box_sum(ws.integral_a, stride, u0, v0, u1, v1);
      const Vec3 b = box_sum(ws.integral_b, stride, u0, v0, u1, v1);
      Vec3 normal = a.cross(b);
      const float norm = normal.norm();
      if (!(norm > kMinNormalNorm)) continue;
      normal /= norm;
      if (normal.dot(origin - cloud[i].getVector3fMap()) < 0.f) normal = -normal;
      ws.normals[i] = normal;
      ws.valid[i] = 1;
    }
  }
  // Curvature: 1 − the length of the mean normal over the window (0 on a plane).
  // In double: these sums grow with the image (~10^5), and a float box sum of them would err
  // by ~10^-2, the order of the curvature threshold.
  integrate(ws.integral_n, w, h, Eigen::Vector3d::Zero().eval(),
            [&](int i) -> Eigen::Vector3d { return ws.normals[i].cast<double>(); });
  integrate(ws.integral_count, w, h, 0.0, [&](int i) -> double { return ws.valid[i]; });
  ws.curvature.assign(n, 1.f);
  for (int v = 0; v < h; ++v) {
    const int v0 = std::max(0, v - r), v1 = std::min(h - 1, v + r);
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!ws.valid[i]) continue;
      const int u0 = std::max(0, u - r), u1 = std::min(w - 1, u + r);
      const double count = box_sum(ws.integral_count, stride, u0, v0, u1, v1);
      const double mean = box_sum(ws.integral_n, stride, u0, v0, u1, v1).norm() / count;
      ws.curvature[i] = static_cast<float>(std::max(0.0, 1.0 - mean));
    }
  }
}

// Unorganized: radius neighbours from a kd-tree; normals from the neighbourhood's covariance.
void unorganized_normals(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Vec3& origin,
                         const NormalRegionOptions& o, NormalRegionWorkspace& ws) {
  const std::size_t n = cloud.size();
  auto finite_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<int> finite_index;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(cloud[i])) continue;
    finite_cloud->push_back(cloud[i]);
    finite_index.push_back(static_cast<int>(i));
  }
  ws.neighbours.assign(n, {});
  ws.normals.assign(n, Vec3::Zero());
  ws.valid.assign(n, 0);
  ws.curvature.assign(n, 1.f);
  if (finite_cloud->empty()) return;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(finite_cloud);
  std::vector<int> found;
  std::vector<float> distances;
  for (std::size_t k = 0; k < finite_cloud->size(); ++k) {
    const int i = finite_index[k];
    tree.radiusSearch((*finite_cloud)[k], o.radius, found, distances);
    Vec3 mean = Vec3::Zero();
    for (int f : found) mean += (*finite_cloud)[f].getVector3fMap();
    mean /= static_cast<float>(found.size());
    Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
    for (int f : found) {
      const Vec3 d = (*finite_cloud)[f].getVector3fMap() - mean;
      covariance += d * d.transpose();
    }
    std::vector<int>& list = ws.neighbours[i];
    for (int f : found)
      if (finite_index[f] != i) list.push_back(finite_index[f]);
    if (found.size() < 3) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver(covariance);
    Vec3 normal = solver.eigenvectors().col(0);
    if (!normal.allFinite()) continue;
    if (normal.dot(origin - cloud[i].getVector3fMap()) < 0.f) normal = -normal;
    ws.normals[i] = normal;
    ws.valid[i] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!ws.valid[i]) continue;
    Vec3 sum = ws.normals[i];
    float count = 1.f;
    for (int j : ws.neighbours[i])
      if (ws.valid[j]) {
        sum += ws.normals[j];
        count += 1.f;
      }
    ws.curvature[i] = std::max(0.f, 1.f - sum.norm() / count);
  }
}

std::array<double, 4> fit_plane(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                const std::vector<int>& region, int id, const Vec3& origin) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < region.size(); ++i)
    if (region[i] == id) {
      mean += cloud[i].getVector3fMap().cast<double>();
      ++count;
    }
  mean /= static_cast<double>(count);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < region.size(); ++i)
    if (region[i] == id) {
      const Eigen::Vector3d d = cloud[i].getVector3fMap().cast<double>() - mean;
      covariance += d * d.transpose();
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  if (normal.dot(origin.cast<double>() - mean) < 0.0) normal = -normal;
  return {normal.x(), normal.y(), normal.z(), -normal.dot(mean)};
}

}  // namespace

void segment_normal_regions(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const NormalRegionOptions& o, NormalRegionWorkspace& ws,
                            NormalRegionResult& result) {
  result.objects.clear();
  result.planes.clear();
  result.support_points = 0;
  result.finite_points = 0;
  const std::size_t n = cloud.size();
  const Vec3 origin = cloud.sensor_origin_.head<3>();
  const bool organized = cloud.height > 1;
  const int w = static_cast<int>(cloud.width);
  std::vector<std::uint8_t>& links = ws.links;
  if (organized)
    organized_normals(cloud, origin, o, ws, links);
  else
    unorganized_normals(cloud, origin, o, ws);
  for (std::size_t i = 0; i < n; ++i) result.finite_points += finite(cloud[i]) ? 1 : 0;
  if (result.finite_points == 0) return;

  // Visits the linked neighbours of point i.
  const auto for_each_neighbour = [&](int i, auto&& visit) {
    if (organized) {
      if (links[i] & 1) visit(i + 1);
      if (links[i] & 2) visit(i + w);
      if (i % w > 0 && (links[i - 1] & 1)) visit(i - 1);
      if (i >= w && (links[i - w] & 2)) visit(i - w);
    } else {
      for (int j : ws.neighbours[i]) visit(j);
    }
  };

  // Pass 1: supports. Seeds by rising curvature (a counting sort into buckets).
  const float curvature_limit = static_cast<float>(o.curvature);
  const float cos_smooth = static_cast<float>(std::cos(o.smoothness));
  std::vector<int> bucket_start(kCurvatureBuckets + 1, 0);
  const auto bucket = [&](float c) {
    return std::min(kCurvatureBuckets - 1,
                    static_cast<int>(c / curvature_limit * kCurvatureBuckets));
  };
  for (std::size_t i = 0; i < n; ++i)
    if (ws.valid[i] && ws.curvature[i] < curvature_limit) ++bucket_start[bucket(ws.curvature[i]) + 1];
  for (int b = 0; b < kCurvatureBuckets; ++b) bucket_start[b + 1] += bucket_start[b];
  ws.order.resize(bucket_start[kCurvatureBuckets]);
  for (std::size_t i = 0; i < n; ++i)
    if (ws.valid[i] && ws.curvature[i] < curvature_limit)
      ws.order[bucket_start[bucket(ws.curvature[i])]++] = static_cast<int>(i);

  ws.region.assign(n, -1);
  const std::size_t support_size =
      static_cast<std::size_t>(std::ceil(o.support_fraction * static_cast<double>(result.finite_points)));
  std::vector<int> support_ids;
  int regions = 0;
  for (int seed : ws.order) {
    if (ws.region[seed] != -1) continue;
    const int id = regions++;
    ws.region[seed] = id;
    std::size_t size = 1;
    ws.queue.assign(1, seed);
    for (std::size_t head = 0; head < ws.queue.size(); ++head) {
      const int p = ws.queue[head];
      const Vec3 np = ws.normals[p];
      for_each_neighbour(p, [&](int q) {
        if (ws.region[q] != -1 || !ws.valid[q] || np.dot(ws.normals[q]) < cos_smooth) return;
        ws.region[q] = id;
        ++size;
        if (ws.curvature[q] < curvature_limit) ws.queue.push_back(q);
      });
    }
    if (size >= support_size) support_ids.push_back(id);
  }
  for (int id : support_ids) result.planes.push_back(fit_plane(cloud, ws.region, id, origin));

  std::vector<std::uint8_t>& support = ws.support;
  support.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(cloud[i])) continue;
    bool is_support = std::find(support_ids.begin(), support_ids.end(), ws.region[i]) !=
                      support_ids.end();
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    for (const auto& plane : result.planes)
      if (std::abs(plane[0] * p.x() + plane[1] * p.y() + plane[2] * p.z() + plane[3]) <
          o.plane_distance)
        is_support = true;
    support[i] = is_support;
    result.support_points += is_support;
  }

  // Pass 2: objects, connected across smooth and convex joints, cut at concave creases.
  const float concavity = static_cast<float>(o.concavity);
  ws.region.assign(n, -1);
  std::vector<std::size_t> sizes;
  for (std::size_t s = 0; s < n; ++s) {
    if (!ws.valid[s] || support[s] || ws.region[s] != -1) continue;
    const int id = static_cast<int>(sizes.size());
    ws.region[s] = id;
    std::size_t size = 1;
    ws.queue.assign(1, static_cast<int>(s));
    for (std::size_t head = 0; head < ws.queue.size(); ++head) {
      const int p = ws.queue[head];
      const Vec3 np = ws.normals[p];
      const Vec3 xp = cloud[p].getVector3fMap();
      for_each_neighbour(p, [&](int q) {
        if (ws.region[q] != -1 || !ws.valid[q] || support[q]) return;
        const Vec3 d = xp - cloud[q].getVector3fMap();
        const float length = d.norm();
        if (length > 0.f && (np - ws.normals[q]).dot(d) < -concavity * length) return;
        ws.region[q] = id;
        ++size;
        ws.queue.push_back(q);
      });
    }
    sizes.push_back(size);
  }
  std::vector<int> kept(sizes.size(), -1);
  for (std::size_t id = 0; id < sizes.size(); ++id)
    if (sizes[id] >= o.min_points) {
      kept[id] = static_cast<int>(result.objects.size());
      result.objects.emplace_back();
      result.objects.back().reserve(sizes[id]);
    }
  for (std::size_t i = 0; i < n; ++i)
    if (ws.region[i] >= 0 && kept[ws.region[i]] >= 0)
      result.objects[kept[ws.region[i]]].push_back(static_cast<int>(i));
  std::stable_sort(result.objects.begin(), result.objects.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) {
                     return a.size() > b.size();
                   });
}

}  // namespace plexus::segmenters
