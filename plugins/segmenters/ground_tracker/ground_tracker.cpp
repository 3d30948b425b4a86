// ground_tracker.cpp — see ground_tracker.hpp:
//   GroundTracker tracker(options); GroundStep s = tracker.step(cloud);
#include "ground_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace plexus::segmenters {
namespace {

// The finite points within `range` of the origin and, when `band` > 0, within `band` of the
// plane `plane` (n . p + d = 0), at most `max_points` of them, evenly spaced.
std::vector<int> nearby(const pcl::PointCloud<pcl::PointXYZ>& points, double range,
                        std::size_t max_points, const Eigen::Vector4f& plane = {0, 0, 1, 0},
                        float band = 0.0f, std::size_t* outside_band = nullptr) {
  std::vector<int> near;
  const float r2 = static_cast<float>(range * range);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (p.x * p.x + p.y * p.y + p.z * p.z > r2) continue;
    if (band > 0 && std::abs(plane.x() * p.x + plane.y() * p.y + plane.z() * p.z + plane.w()) > band) {
      if (outside_band) ++*outside_band;
      continue;
    }
    near.push_back(static_cast<int>(i));
  }
  if (near.size() <= max_points || max_points == 0) return near;
  std::vector<int> sampled;
  sampled.reserve(max_points);
  const double stride = double(near.size()) / double(max_points);
  for (std::size_t k = 0; k < max_points; ++k)
    sampled.push_back(near[static_cast<std::size_t>(k * stride)]);
  return sampled;
}

// `indices` without the (sorted-by-PCL, ascending) `removed`.
std::vector<int> without(const std::vector<int>& indices, std::vector<int> removed) {
  std::sort(removed.begin(), removed.end());
  std::vector<int> rest;
  rest.reserve(indices.size());
  for (int i : indices)
    if (!std::binary_search(removed.begin(), removed.end(), i)) rest.push_back(i);
  return rest;
}

double tilt_of(const Eigen::Vector3d& state) {
  return std::acos(std::min(1.0, state_normal(state).z()));
}

GroundPlane plane_of(const GroundKalman& kf, const Cloud& cloud) {
  GroundPlane g;
  g.tilt_x = kf.state().x();
  g.tilt_y = kf.state().y();
  g.height = kf.state().z();
  g.normal = state_normal(kf.state());
  g.d = g.height;
  g.covariance = kf.covariance();
  g.frame_id = cloud.frame_id;
  g.stamp = cloud.stamp;
  return g;
}

}  // namespace

PlaneFit fit_plane(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<int>& indices,
                   double distance_threshold, int max_iterations) {
  PlaneFit fit;
  if (indices.size() < 3) return fit;
  // Not owned: the cloud outlives the segmentation.
  const pcl::PointCloud<pcl::PointXYZ>::ConstPtr input(&points,
                                                       [](const pcl::PointCloud<pcl::PointXYZ>*) {});
  const auto selected = std::make_shared<pcl::Indices>(indices.begin(), indices.end());
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(distance_threshold);
  sac.setMaxIterations(max_iterations);
  sac.setInputCloud(input);
  sac.setIndices(selected);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  sac.segment(inliers, coefficients);
  if (inliers.indices.empty() || coefficients.values.size() != 4) return fit;
  const Eigen::Vector3d n(coefficients.values[0], coefficients.values[1],
                          coefficients.values[2]);
  const double norm = n.norm();
  if (!(norm > 0)) return fit;
  fit.found = true;
  fit.normal = n / norm;
  fit.d = coefficients.values[3] / norm;
  fit.inliers.assign(inliers.indices.begin(), inliers.indices.end());
  return fit;
}

GroundTracker::GroundTracker(const GroundTrackerOptions& options)
    : options_(options), kalman_(options.kalman) {}

GroundStep GroundTracker::step(const Cloud& cloud) {
  GroundStep s;
  const auto& o = options_;
  // Up to `candidates` planes, largest first; `take` says whether one is the ground.
  auto search = [&](double range, float band, auto take) {
    Eigen::Vector4f plane(0, 0, 1, 0);
    if (band > 0) {
      plane.head<3>() = state_normal(kalman_.state()).cast<float>();
      plane.w() = static_cast<float>(kalman_.state().z());
    }
    std::vector<int> indices =
        nearby(cloud.points, range, o.max_points, plane, band, &s.outside_band);
    for (int c = 0; c < o.candidates; ++c) {
      PlaneFit fit = fit_plane(cloud.points, indices, o.distance_threshold, o.max_iterations);
      if (!fit.found || fit.inliers.size() < o.min_inliers) return false;
      const Eigen::Vector3d z = plane_state(fit.normal, fit.d);
      if (tilt_of(z) > o.max_tilt) {
        ++s.too_tilted;
      } else if (take(z)) {
        s.plane.inliers = fit.inliers.size();
        return true;
      }
      indices = without(indices, std::move(fit.inliers));
    }
    return false;
  };
  auto reset = [&](const Eigen::Vector3d& z) {
    kalman_.reset(z);
    return true;
  };
  if (!kalman_.initialized()) {
    s.acquired = s.accepted = search(o.reacquire_range, 0.0f, reset);
  } else {
    kalman_.predict();
    s.accepted = search(o.range, static_cast<float>(o.track_band), [&](const Eigen::Vector3d& z) {
      if (kalman_.update(z)) return true;
      ++s.gated;
      return false;
    });
    if (!s.accepted && ++misses_ >= o.reacquire_after) {
      const double last_height = kalman_.state().z();
      s.reacquired = s.accepted = search(o.reacquire_range, 0.0f, [&](const Eigen::Vector3d& z) {
        if (o.reacquire_window > 0 && std::abs(z.z() - last_height) > o.reacquire_window) {
          ++s.gated;
          return false;
        }
        return reset(z);
      });
    }
  }
  if (s.accepted) misses_ = 0;
  s.has_ground = kalman_.initialized();
  if (s.has_ground) {
    const std::size_t inliers = s.plane.inliers;
    s.plane = plane_of(kalman_, cloud);
    s.plane.inliers = s.accepted ? inliers : 0;
    s.plane.accepted = s.accepted;
  }
  return s;
}

Eigen::Isometry3d rectification(const GroundPlane& plane) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(plane.normal, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0, 0, plane.d);
  return t;
}

}  // namespace plexus::segmenters
