// collision_predictor.cpp — the nearest obstacle point–sphere pair per arm in vectorised
// blocks of points, eq. 13's filter and eq. 16's velocity.
#include "collision_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "plexus/contract.hpp"
#include "plexus/error.hpp"

namespace plexus::trackers {

namespace {

constexpr std::size_t kBlock = 16;  // obstacle points tested against each sphere at once

// For kBlock points (coordinates apart), the smallest clearance ||x_k - p|| - r_k over
// `spheres` spheres and the index of that sphere; the first sphere wins a tie. Out of line
// and branch-free so that GCC vectorises the inner loop.
__attribute__((noinline)) void nearest_spheres(
    const float* __restrict__ px, const float* __restrict__ py, const float* __restrict__ pz,
    const float* __restrict__ sx, const float* __restrict__ sy, const float* __restrict__ sz,
    const float* __restrict__ sr, std::size_t spheres, float* __restrict__ best,
    std::int32_t* __restrict__ nearest) {
  for (std::size_t j = 0; j < kBlock; ++j) {
    best[j] = std::numeric_limits<float>::infinity();
    nearest[j] = 0;
  }
  for (std::size_t k = 0; k < spheres; ++k) {
    const float x = sx[k], y = sy[k], z = sz[k], r = sr[k];
    const std::int32_t index = static_cast<std::int32_t>(k);
    for (std::size_t j = 0; j < kBlock; ++j) {
      const float dx = px[j] - x, dy = py[j] - y, dz = pz[j] - z;
      const float clearance = std::sqrt(dx * dx + dy * dy + dz * dz) - r;
      const std::int32_t nearer = -static_cast<std::int32_t>(clearance < best[j]);
      best[j] = std::min(best[j], clearance);
      nearest[j] = (nearest[j] & ~nearer) | (index & nearer);
    }
  }
}

}  // namespace

void check_collision_params(const CollisionParams& p) {
  if (!(p.d_c < p.d_o))
    throw ParamError("d_c", "d_c (" + format_number(p.d_c) + " m) must be below d_o (" +
                                format_number(p.d_o) + " m): eq. 16 slows down between them");
}

Eigen::Vector3f avoidance_velocity(float d, const Eigen::Vector3f& u, const CollisionParams& p) {
  // seed 001, eq. 16, with the clearance d and the unit direction u.
  const float d_o = static_cast<float>(p.d_o), d_c = static_cast<float>(p.d_c);
  const float v_max = static_cast<float>(p.v_max);
  if (d >= d_o) return Eigen::Vector3f::Zero();
  if (d > d_c) return (d_o - d) / (d_o - d_c) * v_max * u;
  return v_max * u;
}

CollisionPredictor::CollisionPredictor(CollisionParams params) : params_(params) {
  check_collision_params(params_);
  arms_ = {Arm{"left", robot_category::obstacle_left, std::nullopt},
           Arm{"right", robot_category::obstacle_right, std::nullopt}};
}

std::optional<CollisionPoint> CollisionPredictor::predict_arm(
    Arm& arm, const SphereChain& chain, const pcl::PointCloud<pcl::PointXYZ>& cloud,
    const std::vector<std::uint32_t>& categories) {
  sx_.clear();
  sy_.clear();
  sz_.clear();
  sr_.clear();
  sphere_index_.clear();
  const std::size_t spheres = chain.centres.size();
  if (chain.radii.size() != spheres || chain.movable.size() != spheres)
    throw Error("input 'spheres': chain '" + chain.name + "' has " + std::to_string(spheres) +
                " centres, " + std::to_string(chain.radii.size()) + " radii and " +
                std::to_string(chain.movable.size()) + " movable flags");
  for (std::size_t k = 0; k < spheres; ++k) {
    if (!chain.movable[k]) continue;  // seed 001, 3.4: an arm's obstacles face its movable links
    sx_.push_back(chain.centres[k].x());
    sy_.push_back(chain.centres[k].y());
    sz_.push_back(chain.centres[k].z());
    sr_.push_back(chain.radii[k]);
    sphere_index_.push_back(static_cast<std::uint32_t>(k));
  }
  if (sx_.empty())
    throw Error("input 'spheres': chain '" + chain.name + "' has no sphere on a movable link");

  px_.clear();
  py_.clear();
  pz_.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t c = categories[i];
    if (c != arm.own_category && c != robot_category::obstacle_both) continue;
    const pcl::PointXYZ& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    px_.push_back(p.x);
    py_.push_back(p.y);
    pz_.push_back(p.z);
  }
  const std::size_t n = px_.size();
  if (n == 0) {
    arm.filtered.reset();  // eq. 13 restarts with the next obstacle
    return std::nullopt;
  }
  const std::size_t padded = (n + kBlock - 1) / kBlock * kBlock;
  px_.resize(padded, px_[0]);
  py_.resize(padded, py_[0]);
  pz_.resize(padded, pz_[0]);

  // seed 001, 3.5: the pair (p_co, x_k) nearest each other, by clearance.
  float best[kBlock];
  std::int32_t nearest[kBlock];
  float clearance = std::numeric_limits<float>::infinity();
  std::size_t point = 0, sphere = 0;
  for (std::size_t start = 0; start < n; start += kBlock) {
    nearest_spheres(px_.data() + start, py_.data() + start, pz_.data() + start, sx_.data(),
                    sy_.data(), sz_.data(), sr_.data(), sx_.size(), best, nearest);
    const std::size_t in_block = std::min(kBlock, n - start);
    for (std::size_t j = 0; j < in_block; ++j) {
      if (best[j] < clearance) {
        clearance = best[j];
        point = start + j;
        sphere = static_cast<std::size_t>(nearest[j]);
      }
    }
  }

  CollisionPoint cp;
  cp.distance = clearance;
  cp.sphere = sphere_index_[sphere];
  cp.p_co = Eigen::Vector3f(px_[point], py_[point], pz_[point]);
  const Eigen::Vector3f centre(sx_[sphere], sy_[sphere], sz_[sphere]);
  const Eigen::Vector3f outward = cp.p_co - centre;
  const float length = outward.norm();
  // The point of sphere k's surface facing p_co (the centre itself when p_co is on it).
  cp.p_cr = length > 0.0f ? Eigen::Vector3f(centre + sr_[sphere] / length * outward) : centre;

  // seed 001, eq. 13.
  const float k_fo = static_cast<float>(params_.k_fo);
  cp.p_co_filtered = arm.filtered ? Eigen::Vector3f(k_fo * *arm.filtered + (1.0f - k_fo) * cp.p_co)
                                  : cp.p_co;
  arm.filtered = cp.p_co_filtered;

  // seed 001, eq. 16 at p*_co: its clearance to the nearest movable sphere, away from it.
  float filtered_clearance = std::numeric_limits<float>::infinity();
  Eigen::Vector3f away = Eigen::Vector3f::Zero();
  for (std::size_t k = 0; k < sx_.size(); ++k) {
    const Eigen::Vector3f towards_centre = Eigen::Vector3f(sx_[k], sy_[k], sz_[k]) - cp.p_co_filtered;
    const float distance = towards_centre.norm();
    if (distance - sr_[k] < filtered_clearance) {
      filtered_clearance = distance - sr_[k];
      away = distance > 0.0f ? Eigen::Vector3f(towards_centre / distance)
                             : Eigen::Vector3f::Zero();
    }
  }
  cp.velocity = avoidance_velocity(filtered_clearance, away, params_);
  return cp;
}

void CollisionPredictor::predict(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                 const std::vector<std::uint32_t>& categories,
                                 const SphereModel& spheres, CollisionPoints& out) {
  if (categories.size() != cloud.size())
    throw Error("input 'categories' has " + std::to_string(categories.size()) +
                " labels but input 'cloud' has " + std::to_string(cloud.size()) +
                " points: they must be aligned (the self-identification of this ROI cloud)");
  out.arms.clear();
  out.frame_id = spheres.frame_id;
  out.stamp = spheres.stamp;
  for (Arm& arm : arms_) {
    const SphereChain* chain = spheres.chain(arm.chain);
    if (chain == nullptr)
      throw Error(std::string("input 'spheres' has no chain '") + arm.chain +
                  "' (the arms must be called 'left' and 'right')");
    out.arms.push_back(ArmCollision{arm.chain, predict_arm(arm, *chain, cloud, categories)});
  }
}

}  // namespace plexus::trackers
