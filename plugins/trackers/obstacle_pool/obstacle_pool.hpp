// obstacle_pool.hpp — the pool of tracked obstacles of seed 000, IV-F (eqs. 9-10) and VI-A:
// phantom and real sets, nearest-centroid matching within eps_max, the rho low-pass
// displacement, freezing of real objects near the robot, stable ids and a velocity estimate.
//
//   plexus::trackers::ObstaclePool pool(plexus::trackers::ObstaclePoolParams{});  // Table II
//   for (each frame) {
//     const auto stats = pool.update(detections.objects, detections.stamp,
//                                    pose.world_from_sensor.translation());
//     plexus::Obstacles real;
//     pool.write_real(real);          // objects sorted by id, state real
//   }
//
// The rules, exactly (README.md repeats them; pipeline tests rely on them). Per update():
//  1. Freeze: a *real* object whose ground (x, y) distance to the robot is < freeze_distance
//     (its centroid at the start of the frame) is frozen for this frame: neither updated nor
//     aged. Phantoms are never frozen (see README: a frozen phantom could never be promoted).
//  2. Match (eq. 9): each detection picks the pool object (as at the start of the frame)
//     whose centroid is nearest in 3-D, if strictly nearer than eps_max; equal distances go
//     to the lower id. A detection whose pick is frozen is absorbed (no update, no phantom).
//     When several detections pick the same unfrozen object, the nearest one wins (equal
//     distances: the earlier detection); the others become new phantoms.
//  3. Update a matched object: r_disp = rho * (old centroid - new centroid); the object takes
//     the detection's centroid and SSVs, all shifted by r_disp, and the detection's radii;
//     velocity = (centroid now - centroid before) / (stamp - stamp of its last update).
//     Detections in a row += 1 and misses in a row = 0; a phantom with detections in a row
//     > noc_real becomes real.
//  4. Age an unmatched, unfrozen object: a phantom is dropped; a real object's misses in a
//     row += 1 and it is removed when that reaches noc_die.
//  5. Each detection left over becomes a phantom with the next id (ids start at 1, are never
//     reused), 1 detection in a row, velocity 0 — real at once when noc_real is 0.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "plexus/types/obstacles.hpp"

namespace plexus::trackers {

// Table II defaults (seed 000, VI-A).
struct ObstaclePoolParams {
  std::int64_t noc_real = 5;     // a phantom detected more than this many frames in a row is real
  std::int64_t noc_die = 10;     // a real object unseen this many frames in a row is removed
  double eps_max = 0.05;         // m, matching radius (eq. 9)
  double rho = 0.5;              // low-pass weight of the old position, in [0, 1]
  double freeze_distance = 1.0;  // m, ground distance below which real objects are frozen
};

// One object of the pool with its bookkeeping.
struct PooledObstacle {
  Obstacle obstacle;
  std::int64_t detections_in_a_row = 0;  // including the frame it was created in
  std::int64_t misses_in_a_row = 0;      // unfrozen frames without a match; real objects only
  double last_update_stamp = 0.0;        // stamp of its creation or latest match
  bool frozen = false;                   // frozen in the latest update()
};

// What one update() did.
struct PoolUpdateStats {
  std::int64_t became_real = 0;       // phantoms promoted (including new ones when noc_real = 0)
  std::int64_t died = 0;              // real objects removed after noc_die misses
  std::int64_t dropped_phantoms = 0;  // phantoms removed at their first miss
  std::int64_t absorbed = 0;          // detections absorbed by frozen objects
  std::int64_t created = 0;           // new phantoms (ids given)
  std::int64_t frozen = 0;            // real objects frozen this frame
};

class ObstaclePool {
 public:
  // Throws plexus::ParamError naming the parameter when noc_real < 0, noc_die < 1,
  // rho outside [0, 1], eps_max <= 0 or freeze_distance < 0 (or any is not finite).
  explicit ObstaclePool(const ObstaclePoolParams& params);

  // One frame: `detections` are this frame's world-frame approximations (their id, state and
  // velocity are ignored), `stamp` in seconds, strictly greater than the previous update's,
  // `robot_position` in the world frame. Throws plexus::Error, leaving the pool unchanged,
  // for a non-increasing stamp, a NaN/infinite centroid or SSV coordinate or radius, or a
  // non-finite robot position.
  PoolUpdateStats update(const std::vector<Obstacle>& detections, double stamp,
                         const Eigen::Vector3d& robot_position);

  // Every object, sorted by id (ids grow with creation, so this is also creation order).
  const std::vector<PooledObstacle>& pooled() const { return pool_; }
  // Replace out.objects with all objects / the real ones, sorted by id; frame and stamp are
  // left to the caller.
  void write_all(Obstacles& out) const;
  void write_real(Obstacles& out) const;

  std::size_t real_count() const;
  std::size_t phantom_count() const;
  std::int64_t max_id() const { return next_id_ - 1; }  // the largest id given, 0 before any
  const ObstaclePoolParams& params() const { return params_; }

 private:
  ObstaclePoolParams params_;
  std::vector<PooledObstacle> pool_;
  std::int64_t next_id_ = 1;
  bool has_stamp_ = false;
  double last_stamp_ = 0.0;

  // Per-frame scratch, kept to avoid allocations in the loop.
  std::vector<int> pick_;            // per detection: index into pool_ or -1
  std::vector<double> pick_dist2_;   // per detection: squared distance to its pick
  std::vector<int> winner_;          // per pool object: index of the detection that updates it
  std::vector<char> consumed_;       // per detection: absorbed or updating an object
  std::vector<char> remove_;         // per pool object: removed this frame
};

}  // namespace plexus::trackers
