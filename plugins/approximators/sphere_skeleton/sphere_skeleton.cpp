// sphere_skeleton.cpp — Alg. 3 of seed 001: nearest-centre assignment in blocks of points
// (a float loop the compiler vectorises), the largest distance per X_k, eq. 10.
#include "sphere_skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plexus/error.hpp"

namespace plexus::approximators {

namespace {

constexpr std::size_t kBlock = 16;  // points tested against each centre at once

// For kBlock points (coordinates apart), the index of the nearest of `centres` centres and its
// squared distance; the first centre wins a tie. Written so that the compiler vectorises the
// inner loop (a min and a bit select, no branch); kept out of line, since inlined into its
// caller GCC 12 no longer vectorises it.
__attribute__((noinline)) void nearest_centres(const float* __restrict__ px, const float* __restrict__ py,
                     const float* __restrict__ pz, const float* __restrict__ cx,
                     const float* __restrict__ cy, const float* __restrict__ cz,
                     std::size_t centres, float* __restrict__ best,
                     std::int32_t* __restrict__ nearest) {
  for (std::size_t j = 0; j < kBlock; ++j) {
    best[j] = std::numeric_limits<float>::infinity();
    nearest[j] = 0;
  }
  for (std::size_t c = 0; c < centres; ++c) {
    const float x = cx[c], y = cy[c], z = cz[c];
    const std::int32_t index = static_cast<std::int32_t>(c);
    for (std::size_t j = 0; j < kBlock; ++j) {
      const float dx = px[j] - x, dy = py[j] - y, dz = pz[j] - z;
      const float d = dx * dx + dy * dy + dz * dz;
      const std::int32_t nearer = -static_cast<std::int32_t>(d < best[j]);  // all ones or 0
      best[j] = std::min(best[j], d);
      nearest[j] = (nearest[j] & ~nearer) | (index & nearer);
    }
  }
}

}  // namespace

void SphereSkeleton::check_or_start(const Skeleton& skeleton) {
  if (skeleton.point_count() == 0)
    throw Error("input 'skeleton' has no interpolation point x_k: no sphere to learn");
  for (const SkeletonChain& chain : skeleton.chains)
    if (chain.point_link.size() != chain.points.size())
      throw Error("skeleton chain '" + chain.name + "' has " + std::to_string(chain.points.size()) +
                  " points x_k but " + std::to_string(chain.point_link.size()) +
                  " point_link entries");
  if (!started_) {
    for (const SkeletonChain& chain : skeleton.chains) {
      if (radii_.count(chain.name) != 0)
        throw Error("input 'skeleton' has two chains called '" + chain.name + "'");
      radii_[chain.name].assign(chain.points.size(), 0.0f);  // seed 001, Alg. 3: r* = 0 first
    }
    started_ = true;
    return;
  }
  std::size_t known = 0;
  for (const SkeletonChain& chain : skeleton.chains) {
    const auto it = radii_.find(chain.name);
    if (it == radii_.end())
      throw Error("input 'skeleton' has a chain '" + chain.name +
                  "' it did not have on the first frame: the sphere model is kept per chain and "
                  "x_k, and the skeleton must not change during a run");
    if (it->second.size() != chain.points.size())
      throw Error("skeleton chain '" + chain.name + "' has " +
                  std::to_string(chain.points.size()) + " interpolation points but had " +
                  std::to_string(it->second.size()) +
                  " on the first frame: the sphere model is kept per x_k, and the skeleton "
                  "must not change during a run");
    ++known;
  }
  if (known != radii_.size())
    throw Error("input 'skeleton' lost a chain it had on the first frame: the sphere model is "
                "kept per chain, and the skeleton must not change during a run");
}

void SphereSkeleton::assign_robot_points() {
  const std::size_t n = robot_points_;
  float best[kBlock];
  std::int32_t nearest[kBlock];
  // seed 001, Alg. 3: put p_i into the X_j with the smallest ||p_i - x_j||.
  for (std::size_t start = 0; start < n; start += kBlock) {
    nearest_centres(px_.data() + start, py_.data() + start, pz_.data() + start,  // padded
                    cx_.data(), cy_.data(), cz_.data(), cx_.size(), best, nearest);
    const std::size_t in_block = std::min(kBlock, n - start);
    for (std::size_t j = 0; j < in_block; ++j) {
      const auto k = static_cast<std::size_t>(nearest[j]);
      farthest_squared_[k] = std::max(farthest_squared_[k], best[j]);
      ++support_[k];
    }
  }
}

void SphereSkeleton::update(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const std::vector<std::uint32_t>& categories,
                            const Skeleton& skeleton, SphereModel& model,
                            const std::vector<std::uint32_t>* nearest) {
  if (categories.size() != cloud.size())
    throw Error("input 'categories' has " + std::to_string(categories.size()) +
                " labels but input 'cloud' has " + std::to_string(cloud.size()) +
                " points: they must be aligned (the self-identification of this ROI cloud)");
  if (nearest && nearest->size() != cloud.size())
    throw Error("input 'nearest' has " + std::to_string(nearest->size()) +
                " entries but input 'cloud' has " + std::to_string(cloud.size()) +
                " points: they must be aligned (skeleton_roi's nearest of this ROI cloud)");
  check_or_start(skeleton);

  cx_.clear();
  cy_.clear();
  cz_.clear();
  for (const SkeletonChain& chain : skeleton.chains) {
    for (const Eigen::Vector3f& x : chain.points) {
      cx_.push_back(x.x());
      cy_.push_back(x.y());
      cz_.push_back(x.z());
    }
  }
  if (nearest) {
    assign_known_nearest(cloud, categories, *nearest);
  } else {
    gather_robot_points(cloud, categories);
    assign_robot_points();
  }
  finish_update(skeleton, model);
}

void SphereSkeleton::assign_known_nearest(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                          const std::vector<std::uint32_t>& categories,
                                          const std::vector<std::uint32_t>& nearest) {
  farthest_squared_.assign(cx_.size(), 0.0f);
  support_.assign(cx_.size(), 0);
  robot_points_ = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    if (categories[i] != robot_category::robot) continue;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const std::uint32_t k = nearest[i];
    if (k >= cx_.size())
      throw Error("input 'nearest' gives point " + std::to_string(i) + " the x_k " +
                  std::to_string(k) + ", but the skeleton has " + std::to_string(cx_.size()) +
                  ": connect the nearest of the skeleton_roi that used this skeleton");
    // The same expression as nearest_centres(): ((dx dx + dy dy) + dz dz) in float.
    const float dx = p.x - cx_[k], dy = p.y - cy_[k], dz = p.z - cz_[k];
    farthest_squared_[k] = std::max(farthest_squared_[k], dx * dx + dy * dy + dz * dz);
    ++support_[k];
    ++robot_points_;
  }
}

void SphereSkeleton::gather_robot_points(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                         const std::vector<std::uint32_t>& categories) {
  px_.clear();
  py_.clear();
  pz_.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    if (categories[i] != robot_category::robot) continue;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    px_.push_back(p.x);
    py_.push_back(p.y);
    pz_.push_back(p.z);
  }
  robot_points_ = px_.size();
  const std::size_t padded = (robot_points_ + kBlock - 1) / kBlock * kBlock;
  px_.resize(padded, 0.0f);
  py_.resize(padded, 0.0f);
  pz_.resize(padded, 0.0f);
  farthest_squared_.assign(cx_.size(), 0.0f);
  support_.assign(cx_.size(), 0);
}

void SphereSkeleton::finish_update(const Skeleton& skeleton, SphereModel& model) {
  const float k_fr = static_cast<float>(params_.k_fr);
  model.chains.resize(skeleton.chains.size());
  model.frame_id = skeleton.frame_id;
  model.stamp = skeleton.stamp;
  updated_ = 0;
  std::size_t first = 0;  // index of the chain's first centre among all
  for (std::size_t c = 0; c < skeleton.chains.size(); ++c) {
    const SkeletonChain& chain = skeleton.chains[c];
    std::vector<float>& radii = radii_[chain.name];
    SphereChain& out = model.chains[c];
    out.name = chain.name;
    out.centres = chain.points;
    out.link.resize(chain.points.size());
    out.movable.resize(chain.points.size());
    out.support.resize(chain.points.size());
    for (std::size_t k = 0; k < chain.points.size(); ++k) {
      const std::uint32_t link = chain.point_link[k];
      out.link[k] = link;
      out.movable[k] = chain.movable(link) ? 1 : 0;
      out.support[k] = support_[first + k];
      // seed 001, Alg. 3 and Remark 6: update only when X_k has at least T_k points.
      if (support_[first + k] >= params_.min_points) {
        const float raw = std::sqrt(farthest_squared_[first + k]);  // r_k
        radii[k] = k_fr * radii[k] + (1.0f - k_fr) * raw;          // seed 001, eq. 10
        ++updated_;
      }
    }
    out.radii = radii;
    first += chain.points.size();
  }
}

}  // namespace plexus::approximators
