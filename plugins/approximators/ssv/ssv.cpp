// ssv.cpp — identification, splitting and fitting of SSVs (seed 000, IV-C, IV-D, IV-E).
#include "ssv.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "plexus/error.hpp"

namespace plexus::approximators {

SplitAxis split_axis_from_name(const std::string& name) {
  if (name == "mid") return SplitAxis::inertia_mid;
  if (name == "min") return SplitAxis::inertia_min;
  if (name == "max") return SplitAxis::inertia_max;
  throw std::invalid_argument("unknown split axis '" + name + "' (mid, min or max)");
}

double ScatterMoments::mid_over_max() const {
  return eigenvalues(2) > 0.0 ? eigenvalues(1) / eigenvalues(2) : 1.0;
}

double ScatterMoments::min_over_max() const {
  return eigenvalues(2) > 0.0 ? eigenvalues(0) / eigenvalues(2) : 1.0;
}

double ScatterMoments::box_volume() const {
  const Eigen::Vector3d extent = box_max - box_min;
  return extent.x() * extent.y() * extent.z();
}

Eigen::Vector3d ScatterMoments::split_normal(SplitAxis axis) const {
  // Inertia and scatter share eigenvectors in reverse order of their eigenvalues (ssv.hpp).
  switch (axis) {
    case SplitAxis::inertia_mid: return axes.col(1);
    case SplitAxis::inertia_min: return axes.col(2);
    case SplitAxis::inertia_max: return axes.col(0);
  }
  return axes.col(1);
}

ScatterMoments scatter_moments(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                               const int* last) {
  const auto& points = cloud.points;
  // Sums are taken relative to the first point, so that a part far from the origin loses no
  // precision when the centroid's square is subtracted.
  const pcl::PointXYZ& origin = points[static_cast<std::size_t>(*first)];
  const double ox = origin.x, oy = origin.y, oz = origin.z;
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  float lo_x = origin.x, lo_y = origin.y, lo_z = origin.z;
  float hi_x = origin.x, hi_y = origin.y, hi_z = origin.z;
  for (const int* it = first; it != last; ++it) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(*it)];
    const double dx = p.x - ox, dy = p.y - oy, dz = p.z - oz;
    sx += dx; sy += dy; sz += dz;
    sxx += dx * dx; sxy += dx * dy; sxz += dx * dz;
    syy += dy * dy; syz += dy * dz; szz += dz * dz;
    lo_x = std::min(lo_x, p.x); lo_y = std::min(lo_y, p.y); lo_z = std::min(lo_z, p.z);
    hi_x = std::max(hi_x, p.x); hi_y = std::max(hi_y, p.y); hi_z = std::max(hi_z, p.z);
  }
  ScatterMoments m;
  m.count = static_cast<std::size_t>(last - first);
  const double n = static_cast<double>(m.count);
  const Eigen::Vector3d mean(sx / n, sy / n, sz / n);
  m.centroid = Eigen::Vector3d(ox, oy, oz) + mean;
  Eigen::Matrix3d c;
  c << sxx / n, sxy / n, sxz / n,
       sxy / n, syy / n, syz / n,
       sxz / n, syz / n, szz / n;
  m.covariance = c - mean * mean.transpose();
  m.box_min = Eigen::Vector3d(lo_x, lo_y, lo_z);
  m.box_max = Eigen::Vector3d(hi_x, hi_y, hi_z);
  if (!m.covariance.allFinite()) return m;  // the caller reports the non-finite point
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.covariance);
  m.eigenvalues = solver.eigenvalues().cwiseMax(0.0);  // rounding can leave −1e-20
  m.axes = solver.eigenvectors();
  return m;
}

PointSsv fit_point_ssv(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                       const int* last, const Eigen::Vector3d& centroid) {
  const auto& points = cloud.points;
  double max_squared = 0.0;
  for (const int* it = first; it != last; ++it) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(*it)];
    const double dx = p.x - centroid.x(), dy = p.y - centroid.y(), dz = p.z - centroid.z();
    max_squared = std::max(max_squared, dx * dx + dy * dy + dz * dz);
  }
  return {centroid, std::sqrt(max_squared)};  // seed 000, eqs. 4–5
}

LineSsv fit_line_ssv(const pcl::PointCloud<pcl::PointXYZ>& cloud, const int* first,
                     const int* last, const Eigen::Vector3d& centroid, const Eigen::Vector3d& w) {
  const auto& points = cloud.points;
  double lambda_1 = -std::numeric_limits<double>::infinity();
  double lambda_2 = std::numeric_limits<double>::infinity();
  double max_squared = 0.0;
  for (const int* it = first; it != last; ++it) {
    const pcl::PointXYZ& p = points[static_cast<std::size_t>(*it)];
    const Eigen::Vector3d r(p.x - centroid.x(), p.y - centroid.y(), p.z - centroid.z());
    const double along = r.dot(w);
    lambda_1 = std::max(lambda_1, along);
    lambda_2 = std::min(lambda_2, along);
    max_squared = std::max(max_squared, r.cross(w).squaredNorm());
  }
  // seed 000, eqs. 6–8
  return {centroid + lambda_1 * w, centroid + lambda_2 * w, std::sqrt(max_squared)};
}

SsvApproximator::SsvApproximator(SsvOptions options) : options_(options) {}

namespace {

// Throws naming the first index outside the cloud or the first non-finite point.
void require_valid_cluster(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                           const std::vector<int>& cluster) {
  if (cluster.empty()) throw Error("the cluster holds no points");
  const auto size = static_cast<long long>(cloud.size());
  for (const int i : cluster)
    if (i < 0 || i >= size)
      throw Error("point index " + std::to_string(i) + " is outside the cloud (" +
                  std::to_string(size) + " points)");
}

[[noreturn]] void throw_non_finite(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                   const std::vector<int>& cluster) {
  for (const int i : cluster) {
    const pcl::PointXYZ& p = cloud.points[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error("point " + std::to_string(i) + " is not finite");
  }
  throw Error("the cluster's moments overflow");
}

}  // namespace

void SsvApproximator::approximate(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                  const std::vector<int>& cluster, const Eigen::Vector3d& robot,
                                  Obstacle& object) {
  require_valid_cluster(cloud, cluster);
  object.point_ssvs.clear();
  object.line_ssvs.clear();
  indices_.assign(cluster.begin(), cluster.end());
  stack_.clear();
  stack_.push_back({0, indices_.size(), 0});
  bool root = true;

  while (!stack_.empty()) {
    const Part part = stack_.back();
    stack_.pop_back();
    int* const first = indices_.data() + part.begin;
    int* const last = indices_.data() + part.end;
    const ScatterMoments m = scatter_moments(cloud, first, last);
    if (root) {
      if (!m.covariance.allFinite()) throw_non_finite(cloud, cluster);
      object.centroid = m.centroid;
      root = false;
    }

    // Identification, seed 000, IV-C; thresholds on scatter ratios, see ssv.hpp.
    const bool too_few = m.count < options_.min_part_points;
    const bool point_like = m.mid_over_max() > options_.xi1_point &&     // cond. 1
                            m.min_over_max() > options_.xi2_point;
    const bool line_like = m.mid_over_max() < options_.xi2_line;         // cond. 2
    const bool far = (m.centroid.head<2>() - robot.head<2>()).norm() > options_.d_min;  // 3
    const bool small = m.box_volume() < options_.v_min;                  // cond. 4
    const bool last_step = part.depth >= options_.n_steps;               // cond. 5

    if (!(too_few || point_like || line_like || far || small || last_step)) {
      // Splitting, seed 000, IV-D: the plane through the centroid perpendicular to the chosen
      // principal axis; points on the plane go to the second part.
      const Eigen::Vector3d normal = m.split_normal(options_.split_axis);
      const Eigen::Vector3d c = m.centroid;
      int* const middle = std::partition(first, last, [&](int i) {
        const pcl::PointXYZ& p = cloud.points[static_cast<std::size_t>(i)];
        return (p.x - c.x()) * normal.x() + (p.y - c.y()) * normal.y() +
                   (p.z - c.z()) * normal.z() < 0.0;
      });
      // A plane through the centroid leaves points on both sides unless they are (numerically)
      // all on it; then the part is not split and is fitted below.
      if (middle != first && middle != last) {
        const auto split = part.begin + static_cast<std::size_t>(middle - first);
        stack_.push_back({split, part.end, part.depth + 1});
        stack_.push_back({part.begin, split, part.depth + 1});
        continue;
      }
    }

    // Fitting, seed 000, IV-E: a line-SSV under cond. 2, a point-SSV in every other case.
    if (line_like && !too_few)
      object.line_ssvs.push_back(fit_line_ssv(cloud, first, last, m.centroid, m.line_axis()));
    else
      object.point_ssvs.push_back(fit_point_ssv(cloud, first, last, m.centroid));
  }
}

}  // namespace plexus::approximators
