// collision_predictor.hpp — the collision points of each arm and its avoidance velocity
// (seed 001, 3.5 with eq. 13; 4.2 with eq. 16), without the framework.
//
//   plexus::trackers::CollisionPredictor predictor({0.5, 0.25, 0.05, 0.3});  // k_fo d_o d_c v_max
//   plexus::CollisionPoints collisions;
//   predictor.predict(roi.points, categories.values, spheres, collisions);   // once per frame
//
// For arm "left" (and alike "right"): over its obstacle points (categories obstacle_left and
// obstacle_both) and its spheres on movable links, the pair (p_co, k) with the smallest
// clearance d = ||x_k - p_co|| - r*_k; p_cr = x_k + r*_k (p_co - x_k) / ||p_co - x_k||, the point of
// sphere k's surface facing p_co. p*_co = k_fo p*_co(t-1) + (1 - k_fo) p_co (eq. 13), restarted
// at p_co when the arm had no obstacle on the previous frame. The velocity (eq. 16) is taken
// at p*_co: its clearance d* and unit direction u = (x_k - p*_co) / ||x_k - p*_co|| to the
// movable sphere nearest it. No obstacle point: nearest = nullopt (and the filter restarts).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/robot.hpp"

namespace plexus::trackers {

struct CollisionParams {
  double k_fo = 0.5;   // eq. 13's filter factor (the seed leaves it open; README)
  double d_o = 0.25;   // m, eq. 16: avoidance starts below this clearance
  double d_c = 0.05;   // m, eq. 16: full speed at or below this clearance
  double v_max = 0.3;  // m/s, eq. 16's largest avoidance speed
};

// Throws plexus::ParamError on d_c unless d_c < d_o (eq. 16's middle band would be empty or
// reversed).
void check_collision_params(const CollisionParams& params);

// Eq. 16 with the clearance d and the unit direction u away from the obstacle: 0 for d >= d_o,
// (d_o - d) / (d_o - d_c) v_max u for d_c < d < d_o, v_max u for d <= d_c (d <= 0 included).
Eigen::Vector3f avoidance_velocity(float d, const Eigen::Vector3f& u, const CollisionParams& p);

class CollisionPredictor {
 public:
  explicit CollisionPredictor(CollisionParams params);  // check_collision_params()

  // One frame: fills `out.arms` with one ArmCollision per arm ("left", "right"), in the
  // spheres' frame and stamp. Throws plexus::Error when categories are not one per point, or
  // the sphere model lacks an arm chain or its spheres on movable links.
  void predict(const pcl::PointCloud<pcl::PointXYZ>& cloud,
               const std::vector<std::uint32_t>& categories, const SphereModel& spheres,
               CollisionPoints& out);

 private:
  struct Arm {
    const char* chain;
    std::uint32_t own_category;                  // obstacle_left or obstacle_right
    std::optional<Eigen::Vector3f> filtered;     // p*_co(t-1); none: no obstacle last frame
  };
  std::optional<CollisionPoint> predict_arm(Arm& arm, const SphereChain& chain,
                                            const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                            const std::vector<std::uint32_t>& categories);

  CollisionParams params_;
  std::array<Arm, 2> arms_;
  // Buffers reused from frame to frame: an arm's obstacle points and movable spheres,
  // coordinates apart, and each sphere's index in its chain.
  std::vector<float> px_, py_, pz_, sx_, sy_, sz_, sr_;
  std::vector<std::uint32_t> sphere_index_;
};

}  // namespace plexus::trackers
