// plane_removal.cpp — the fast deterministic RANSAC plane removal and PCL's, for comparison.
#include "plane_removal.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "plexus/error.hpp"

namespace plexus::segmenters {

struct PlaneRemovalWorkspace::Buffers {
  std::vector<float> sx, sy, sz;  // the subsample, structure of arrays for the scoring loop
  std::vector<int> kept;          // the remaining points after a plane's removal
};

PlaneRemovalWorkspace::PlaneRemovalWorkspace() : buffers_(std::make_unique<Buffers>()) {}
PlaneRemovalWorkspace::~PlaneRemovalWorkspace() = default;

namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kLogOneMinusConfidence = -4.605170185988091;  // log(1 - 0.99), PCL's default

// SplitMix64 (Steele, Lea, Flood 2014) with Lemire's multiply-shift range reduction: the same
// sequence on every platform and standard library, unlike std::uniform_int_distribution.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n), n < 2^32.
  std::size_t below(std::size_t n) {
    return static_cast<std::size_t>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

 private:
  std::uint64_t state_;
};

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit
  double d = 0.0;
};

bool finite_point(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void require_valid(const PlaneRemovalOptions& o) {
  std::ostringstream m;
  if (!(o.distance_threshold > 0.0) || !std::isfinite(o.distance_threshold))
    m << "distance_threshold must be positive and finite, got " << o.distance_threshold;
  else if (o.max_iterations < 1)
    m << "max_iterations must be at least 1, got " << o.max_iterations;
  else if (!(o.min_plane_fraction >= 0.0 && o.min_plane_fraction <= 1.0))
    m << "min_plane_fraction must lie in [0, 1], got " << o.min_plane_fraction;
  else if (o.max_planes < 0)
    m << "max_planes must not be negative, got " << o.max_planes;
  else if (o.axis && (!o.axis->allFinite() || !(o.axis->norm() > 0.0)))
    m << "axis must be a finite non-zero vector";
  else if (o.axis && !(o.eps_angle > 0.0 && o.eps_angle <= kHalfPi + 1e-5))
    m << "eps_angle must lie in (0, pi/2], got " << o.eps_angle;
  else if (o.score_samples < 3)
    m << "score_samples must be at least 3, got " << o.score_samples;
  else
    return;
  throw Error("remove_planes: " + m.str());
}

// Unit normal towards the sensor origin, or towards +z / +y / +x when the origin is on the plane.
std::array<double, 4> oriented(const Plane& plane, const Eigen::Vector3d& origin,
                               double threshold) {
  Eigen::Vector3d n = plane.normal.normalized();
  double d = plane.d / plane.normal.norm();
  const double origin_distance = n.dot(origin) + d;
  bool flip = false;
  if (std::abs(origin_distance) > threshold) {
    flip = origin_distance < 0.0;
  } else {
    const double key = n.z() != 0.0 ? n.z() : (n.y() != 0.0 ? n.y() : n.x());
    flip = key < 0.0;
  }
  if (flip) {
    n = -n;
    d = -d;
  }
  return {n.x(), n.y(), n.z(), d};
}

// Which normals the options accept: all, or those within eps_angle of ±axis.
struct AxisTest {
  explicit AxisTest(const PlaneRemovalOptions& o)
      : active(o.axis.has_value()),
        axis(active ? o.axis->normalized() : Eigen::Vector3d::UnitZ()),
        cos_eps(std::cos(std::min(o.eps_angle, kHalfPi))) {}
  bool accepts(const Eigen::Vector3d& unit_normal) const {
    return !active || std::abs(unit_normal.dot(axis)) >= cos_eps;
  }
  bool active;
  Eigen::Vector3d axis;
  double cos_eps;
};

// The least-squares plane through the points of `remaining` within the threshold of `model`
// (their centroid and the covariance's smallest eigenvector), or `model` itself when fewer than
// 3 such points exist.
Plane refit(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<int>& remaining,
            const Plane& model, float threshold) {
  const Eigen::Vector3f n = model.normal.cast<float>();
  const float d = static_cast<float>(model.d);
  // Accumulate relative to a point near the plane, against cancellation in the covariance;
  // the 3 sums and 6 distinct products as scalars, so that they add up in parallel.
  const Eigen::Vector3d reference = -model.d * model.normal;
  const double rx = reference.x(), ry = reference.y(), rz = reference.z();
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  std::size_t count = 0;
  for (const int i : remaining) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(i)];
    if (std::abs(n.x() * p.x + n.y() * p.y + n.z() * p.z + d) >= threshold) continue;
    const double x = p.x - rx, y = p.y - ry, z = p.z - rz;
    sx += x;
    sy += y;
    sz += z;
    sxx += x * x;
    sxy += x * y;
    sxz += x * z;
    syy += y * y;
    syz += y * z;
    szz += z * z;
    ++count;
  }
  if (count < 3) return model;
  const double inverse_count = 1.0 / static_cast<double>(count);
  const Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) * inverse_count;
  Eigen::Matrix3d covariance;
  covariance << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  covariance = covariance * inverse_count - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Plane fit;
  fit.normal = solver.eigenvectors().col(0).normalized();  // smallest eigenvalue first
  if (!fit.normal.allFinite()) return model;
  fit.d = -fit.normal.dot(mean + reference);
  return fit;
}

// Splits `remaining` into inliers of `plane` (counted) and the rest (written to `kept`).
std::size_t split(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<int>& remaining,
                  const Plane& plane, float threshold, std::vector<int>& kept) {
  const Eigen::Vector3f n = plane.normal.cast<float>();
  const float d = static_cast<float>(plane.d);
  kept.resize(remaining.size());
  std::size_t count = 0;
  for (const int i : remaining) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(i)];
    kept[count] = i;  // written always, kept when off the plane: no branch
    count += std::abs(n.x() * p.x + n.y() * p.y + n.z() * p.z + d) < threshold ? 0 : 1;
  }
  kept.resize(count);
  return remaining.size() - count;
}

// RANSAC on the subsample (seed 000, IV-B); false when no valid hypothesis was drawn.
bool best_hypothesis(const PlaneRemovalOptions& o, const AxisTest& axis_test,
                     PlaneRemovalWorkspace::Buffers& b, Random& random, Plane& best) {
  const std::size_t samples = b.sx.size();
  const float threshold = static_cast<float>(o.distance_threshold);
  const float* sx = b.sx.data();
  const float* sy = b.sy.data();
  const float* sz = b.sz.data();
  std::size_t best_count = 0;
  double needed = static_cast<double>(o.max_iterations);
  int iterations = 0;
  int skipped = 0;
  const int max_skipped = 10 * o.max_iterations;  // PCL's max_skip for degenerate samples
  while (iterations < o.max_iterations && iterations < needed && skipped < max_skipped) {
    const std::size_t i0 = random.below(samples);
    std::size_t i1 = random.below(samples - 1);
    if (i1 >= i0) ++i1;
    std::size_t i2 = random.below(samples - 2);
    if (i2 >= std::min(i0, i1)) ++i2;
    if (i2 >= std::max(i0, i1)) ++i2;
    const Eigen::Vector3d p0(sx[i0], sy[i0], sz[i0]);
    const Eigen::Vector3d normal =
        (Eigen::Vector3d(sx[i1], sy[i1], sz[i1]) - p0)
            .cross(Eigen::Vector3d(sx[i2], sy[i2], sz[i2]) - p0);
    const double length = normal.norm();
    if (!(length > 1e-12) || !axis_test.accepts(normal / length)) {
      ++skipped;
      continue;
    }
    Plane h;
    h.normal = normal / length;
    h.d = -h.normal.dot(p0);
    const float a = static_cast<float>(h.normal.x());
    const float bb = static_cast<float>(h.normal.y());
    const float c = static_cast<float>(h.normal.z());
    const float d = static_cast<float>(h.d);
    std::uint32_t count = 0;  // 32-bit, like the comparison masks: the loop vectorizes
    for (std::size_t k = 0; k < samples; ++k)
      count += static_cast<std::uint32_t>(std::abs(a * sx[k] + bb * sy[k] + c * sz[k] + d) <
                                          threshold);
    if (count > best_count) {
      best_count = count;
      best = h;
      // PCL's adaptive number of iterations for 99 % confidence.
      const double w = static_cast<double>(count) / static_cast<double>(samples);
      const double no_outliers =
          std::clamp(1.0 - w * w * w, std::numeric_limits<double>::epsilon(),
                     1.0 - std::numeric_limits<double>::epsilon());
      needed = kLogOneMinusConfidence / std::log(no_outliers);
    }
    ++iterations;
  }
  return best_count > 0;
}

bool plane_is_large_enough(std::size_t inliers, std::size_t candidates, double fraction) {
  return inliers >= 3 &&
         static_cast<double>(inliers) >= fraction * static_cast<double>(candidates);
}

}  // namespace

void finite_indices(const pcl::PointCloud<pcl::PointXYZ>& points, std::vector<int>& indices) {
  indices.resize(points.size());
  std::size_t count = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    indices[count] = static_cast<int>(i);  // written always, kept when finite: no branch
    count += finite_point(points[i]) ? 1 : 0;
  }
  indices.resize(count);
}

std::vector<int> finite_indices(const pcl::PointCloud<pcl::PointXYZ>& points) {
  std::vector<int> indices;
  finite_indices(points, indices);
  return indices;
}

PlaneRemovalResult remove_planes(const pcl::PointCloud<pcl::PointXYZ>& points,
                                 const PlaneRemovalOptions& options,
                                 PlaneRemovalWorkspace* workspace) {
  PlaneRemovalWorkspace local;
  PlaneRemovalResult result;
  remove_planes(points, options, workspace != nullptr ? *workspace : local, result);
  return result;
}

void remove_planes(const pcl::PointCloud<pcl::PointXYZ>& points,
                   const PlaneRemovalOptions& options, PlaneRemovalWorkspace& workspace,
                   PlaneRemovalResult& result) {
  require_valid(options);
  PlaneRemovalWorkspace::Buffers& b = workspace.buffers();
  const PlaneRemovalOptions& o = options;
  const AxisTest axis_test(o);
  const float threshold = static_cast<float>(o.distance_threshold);
  const Eigen::Vector3d origin = points.sensor_origin_.head<3>().cast<double>();

  result.planes.clear();
  result.plane_points.clear();
  finite_indices(points, result.remaining);
  // The fraction is of the whole cloud, not of what is left: once the floor is gone, a box's
  // top would otherwise hold a large share of the rest and be removed as a "plane".
  const std::size_t finite = result.remaining.size();
  for (int plane_number = 0; plane_number < o.max_planes; ++plane_number) {
    const std::size_t n = result.remaining.size();
    if (n < 3) break;
    Random random(o.seed ^ (0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(plane_number + 1)));
    const std::size_t samples = std::min(o.score_samples, n);
    b.sx.resize(samples);
    b.sy.resize(samples);
    b.sz.resize(samples);
    for (std::size_t k = 0; k < samples; ++k) {
      const int i = samples == n ? result.remaining[k] : result.remaining[random.below(n)];
      const pcl::PointXYZ& p = points[static_cast<std::size_t>(i)];
      b.sx[k] = p.x;
      b.sy[k] = p.y;
      b.sz[k] = p.z;
    }
    Plane hypothesis;
    if (!best_hypothesis(o, axis_test, b, random, hypothesis)) break;
    Plane plane = refit(points, result.remaining, hypothesis, threshold);
    if (!axis_test.accepts(plane.normal)) plane = hypothesis;
    const std::size_t inliers = split(points, result.remaining, plane, threshold, b.kept);
    if (!plane_is_large_enough(inliers, finite, o.min_plane_fraction)) break;
    result.remaining.swap(b.kept);
    result.planes.push_back(oriented(plane, origin, o.distance_threshold));
    result.plane_points.push_back(inliers);
  }
}

PlaneRemovalResult remove_planes_pcl(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                     const PlaneRemovalOptions& options) {
  require_valid(options);
  const Eigen::Vector3d origin = cloud->sensor_origin_.head<3>().cast<double>();
  pcl::SACSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setOptimizeCoefficients(true);
  segmentation.setModelType(options.axis ? pcl::SACMODEL_PERPENDICULAR_PLANE
                                         : pcl::SACMODEL_PLANE);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setDistanceThreshold(options.distance_threshold);
  segmentation.setMaxIterations(options.max_iterations);
  if (options.axis) {
    segmentation.setAxis(options.axis->normalized().cast<float>());
    segmentation.setEpsAngle(options.eps_angle);
  }
  segmentation.setInputCloud(cloud);

  PlaneRemovalResult result;
  result.remaining = finite_indices(*cloud);
  const std::size_t finite = result.remaining.size();
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  std::vector<int> kept;
  for (int plane_number = 0; plane_number < options.max_planes; ++plane_number) {
    const std::size_t n = result.remaining.size();
    if (n < 3) break;
    segmentation.setIndices(std::make_shared<pcl::Indices>(result.remaining.begin(),
                                                           result.remaining.end()));
    segmentation.segment(inliers, coefficients);
    if (coefficients.values.size() != 4 ||
        !plane_is_large_enough(inliers.indices.size(), finite, options.min_plane_fraction))
      break;
    std::sort(inliers.indices.begin(), inliers.indices.end());
    kept.clear();
    std::set_difference(result.remaining.begin(), result.remaining.end(), inliers.indices.begin(),
                        inliers.indices.end(), std::back_inserter(kept));
    result.plane_points.push_back(result.remaining.size() - kept.size());
    result.remaining.swap(kept);
    Plane plane;
    plane.normal = Eigen::Vector3d(coefficients.values[0], coefficients.values[1],
                                   coefficients.values[2]);
    plane.d = coefficients.values[3];
    result.planes.push_back(oriented(plane, origin, options.distance_threshold));
  }
  return result;
}

}  // namespace plexus::segmenters
