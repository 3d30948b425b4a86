// obstacle_pool.cpp — matching, low-pass update, ageing and freezing of the obstacle pool
// (seed 000, IV-F and VI-A). The rules are listed in obstacle_pool.hpp.
#include "obstacle_pool.hpp"

#include <cmath>
#include <string>

#include "plexus/contract.hpp"  // format_number
#include "plexus/error.hpp"

namespace plexus::trackers {

namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Throws plexus::Error naming detection `index` and the field when a value is not finite.
void require_finite(const Obstacle& detection, std::size_t index) {
  const std::string where = "obstacle_pool: detection " + std::to_string(index) + ": ";
  if (!finite(detection.centroid)) throw Error(where + "the centroid is NaN or infinite");
  for (std::size_t k = 0; k < detection.point_ssvs.size(); ++k) {
    const PointSsv& s = detection.point_ssvs[k];
    if (!finite(s.center) || !std::isfinite(s.radius))
      throw Error(where + "point-SSV " + std::to_string(k) + " is NaN or infinite");
  }
  for (std::size_t k = 0; k < detection.line_ssvs.size(); ++k) {
    const LineSsv& s = detection.line_ssvs[k];
    if (!finite(s.p1) || !finite(s.p2) || !std::isfinite(s.radius))
      throw Error(where + "line-SSV " + std::to_string(k) + " is NaN or infinite");
  }
}

// The detection's approximation moved by `shift` (seed 000, IV-F: r_disp), radii kept.
void take_shifted(Obstacle& target, const Obstacle& detection, const Eigen::Vector3d& shift) {
  target.centroid = detection.centroid + shift;
  target.point_ssvs.assign(detection.point_ssvs.begin(), detection.point_ssvs.end());
  for (PointSsv& s : target.point_ssvs) s.center += shift;
  target.line_ssvs.assign(detection.line_ssvs.begin(), detection.line_ssvs.end());
  for (LineSsv& s : target.line_ssvs) {
    s.p1 += shift;
    s.p2 += shift;
  }
}

}  // namespace

ObstaclePool::ObstaclePool(const ObstaclePoolParams& params) : params_(params) {
  if (params.noc_real < 0)
    throw ParamError("noc_real", "obstacle_pool: noc_real must be >= 0, got " +
                                     std::to_string(params.noc_real));
  if (params.noc_die < 1)
    throw ParamError("noc_die", "obstacle_pool: noc_die must be >= 1, got " +
                                    std::to_string(params.noc_die));
  if (!(params.rho >= 0.0 && params.rho <= 1.0))
    throw ParamError("rho", "obstacle_pool: rho must be in [0, 1], got " +
                                format_number(params.rho));
  if (!(params.eps_max > 0.0) || !std::isfinite(params.eps_max))
    throw ParamError("eps_max", "obstacle_pool: eps_max must be > 0 m, got " +
                                    format_number(params.eps_max));
  if (!(params.freeze_distance >= 0.0) || !std::isfinite(params.freeze_distance))
    throw ParamError("freeze_distance", "obstacle_pool: freeze_distance must be >= 0 m, got " +
                                            format_number(params.freeze_distance));
}

PoolUpdateStats ObstaclePool::update(const std::vector<Obstacle>& detections, double stamp,
                                     const Eigen::Vector3d& robot_position) {
  // Every check comes before any change, so a throw leaves the pool as it was.
  if (!std::isfinite(stamp))
    throw Error("obstacle_pool: the stamp is NaN or infinite");
  if (has_stamp_ && !(stamp > last_stamp_))
    throw Error("obstacle_pool: stamps must increase from frame to frame, got " +
                format_number(stamp) + " s after " + format_number(last_stamp_) +
                " s (the velocity is a displacement over the stamp difference)");
  if (!finite(robot_position))
    throw Error("obstacle_pool: the robot position is NaN or infinite");
  for (std::size_t i = 0; i < detections.size(); ++i) require_finite(detections[i], i);

  PoolUpdateStats stats;
  const std::size_t n_old = pool_.size();
  const std::size_t n_new = detections.size();

  // 1. Freeze real objects near the robot on the ground plane (seed 000, VI-A: the camera
  //    loses them as the robot approaches; not updating them keeps them in the model).
  const double freeze2 = params_.freeze_distance * params_.freeze_distance;
  for (PooledObstacle& p : pool_) {
    const Eigen::Vector2d ground = p.obstacle.centroid.head<2>() - robot_position.head<2>();
    p.frozen = p.obstacle.state == ObstacleState::real && ground.squaredNorm() < freeze2;
    if (p.frozen) ++stats.frozen;
  }

  // 2. Each detection picks its nearest old object within eps_max (seed 000, eq. 9).
  const double eps2 = params_.eps_max * params_.eps_max;
  pick_.assign(n_new, -1);
  pick_dist2_.assign(n_new, 0.0);
  for (std::size_t i = 0; i < n_new; ++i) {
    double best = eps2;  // strict: a pick must be nearer than eps_max
    for (std::size_t j = 0; j < n_old; ++j) {
      const double d2 = (detections[i].centroid - pool_[j].obstacle.centroid).squaredNorm();
      if (d2 < best) {  // strict: equal distances keep the earlier (lower id) object
        best = d2;
        pick_[i] = static_cast<int>(j);
      }
    }
    pick_dist2_[i] = best;
  }
  // Several detections on one object (rare, IV-F): the nearest wins, equal ones the earlier.
  winner_.assign(n_old, -1);
  consumed_.assign(n_new, 0);
  for (std::size_t i = 0; i < n_new; ++i) {
    const int j = pick_[i];
    if (j < 0) continue;
    if (pool_[j].frozen) {
      consumed_[i] = 1;
      ++stats.absorbed;
      continue;
    }
    if (winner_[j] < 0 || pick_dist2_[i] < pick_dist2_[winner_[j]])
      winner_[j] = static_cast<int>(i);
  }
  for (std::size_t j = 0; j < n_old; ++j)
    if (winner_[j] >= 0) consumed_[winner_[j]] = 1;

  // 3./4. Update the matched objects, age the others.
  remove_.assign(n_old, 0);
  for (std::size_t j = 0; j < n_old; ++j) {
    PooledObstacle& p = pool_[j];
    if (p.frozen) continue;
    if (winner_[j] >= 0) {
      const Obstacle& detection = detections[winner_[j]];
      const Eigen::Vector3d before = p.obstacle.centroid;
      // seed 000, IV-F: r_disp = rho (p_old - p_new), added to the new approximation.
      take_shifted(p.obstacle, detection, params_.rho * (before - detection.centroid));
      p.obstacle.velocity = (p.obstacle.centroid - before) / (stamp - p.last_update_stamp);
      p.last_update_stamp = stamp;
      ++p.detections_in_a_row;
      p.misses_in_a_row = 0;
      if (p.obstacle.state == ObstacleState::phantom && p.detections_in_a_row > params_.noc_real) {
        p.obstacle.state = ObstacleState::real;
        ++stats.became_real;
      }
    } else if (p.obstacle.state == ObstacleState::phantom) {
      remove_[j] = 1;
      ++stats.dropped_phantoms;
    } else {
      p.detections_in_a_row = 0;
      if (++p.misses_in_a_row >= params_.noc_die) {
        remove_[j] = 1;
        ++stats.died;
      }
    }
  }
  std::size_t kept = 0;
  for (std::size_t j = 0; j < n_old; ++j) {
    if (remove_[j]) continue;
    if (kept != j) pool_[kept] = std::move(pool_[j]);
    ++kept;
  }
  pool_.resize(kept);

  // 5. What matched nothing (or lost its object to a nearer detection) is a new phantom.
  for (std::size_t i = 0; i < n_new; ++i) {
    if (consumed_[i]) continue;
    PooledObstacle p;
    p.obstacle = detections[i];
    p.obstacle.id = next_id_++;
    p.obstacle.velocity = Eigen::Vector3d::Zero();
    p.detections_in_a_row = 1;
    p.last_update_stamp = stamp;
    // noc_real = 0: "detected more than 0 frames in a row" holds at the first detection.
    p.obstacle.state = p.detections_in_a_row > params_.noc_real ? ObstacleState::real
                                                                 : ObstacleState::phantom;
    if (p.obstacle.state == ObstacleState::real) ++stats.became_real;
    pool_.push_back(std::move(p));
    ++stats.created;
  }

  has_stamp_ = true;
  last_stamp_ = stamp;
  return stats;
}

void ObstaclePool::write_all(Obstacles& out) const {
  out.objects.clear();
  out.objects.reserve(pool_.size());
  for (const PooledObstacle& p : pool_) out.objects.push_back(p.obstacle);
}

void ObstaclePool::write_real(Obstacles& out) const {
  out.objects.clear();
  out.objects.reserve(real_count());
  for (const PooledObstacle& p : pool_)
    if (p.obstacle.state == ObstacleState::real) out.objects.push_back(p.obstacle);
}

std::size_t ObstaclePool::real_count() const {
  std::size_t n = 0;
  for (const PooledObstacle& p : pool_) n += p.obstacle.state == ObstacleState::real;
  return n;
}

std::size_t ObstaclePool::phantom_count() const { return pool_.size() - real_count(); }

}  // namespace plexus::trackers
