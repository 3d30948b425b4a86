// sphere_skeleton.hpp — the robot's simplified model learnt from its points (seed 001, 3.3.1,
// 3.3.3: Alg. 3 and eq. 10), without the framework: a sphere at each interpolation point x_k
// of every skeleton chain, radii starting at 0.
//
//   plexus::approximators::SphereSkeleton model({0.8, 20});     // k_fr, T_k
//   plexus::SphereModel spheres;
//   model.update(roi.points, categories.values, skeleton, spheres);   // once per frame
//
// Each point labelled robot goes to the nearest centre over all chains (X_k); a sphere whose
// X_k holds at least T_k points takes r_k = the largest distance of its points to x_k and
// filters it, r*_k(t) = k_fr r*_k(t-1) + (1 - k_fr) r_k(t) (eq. 10); a sphere with fewer keeps
// r*_k(t-1). The radii are kept per chain name and sphere index: the chains and their numbers
// of x_k must stay those of the first frame (an error otherwise; see update()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/types/robot.hpp"

namespace plexus::approximators {

struct SphereSkeletonParams {
  double k_fr = 0.8;           // eq. 10's filter factor (the seed leaves it open; README)
  std::size_t min_points = 20; // T_k (the seed's Remark 6)
};

class SphereSkeleton {
 public:
  explicit SphereSkeleton(SphereSkeletonParams params) : params_(params) {}

  // One frame of Alg. 3: assigns the points of `cloud` whose `categories` entry is
  // robot_category::robot, updates the radii, and writes the model (centres, r*_k, links,
  // movable flags, |X_k| as support) into `model`, in the skeleton's chain order, frame and
  // stamp. Throws plexus::Error when categories are not one per point, the skeleton has no
  // interpolation point, or its chains (names, numbers of x_k) differ from the first frame's.
  // `nearest`, when given, is each point's nearest x_k already found (skeleton_roi's: eq. 6's
  // minimum is over the same x_k), so Alg. 3's search is not made again; one entry per point,
  // each below the skeleton's point count (an error otherwise).
  void update(const pcl::PointCloud<pcl::PointXYZ>& cloud,
              const std::vector<std::uint32_t>& categories, const Skeleton& skeleton,
              SphereModel& model, const std::vector<std::uint32_t>* nearest = nullptr);

  // Spheres updated (|X_k| >= T_k) on the last frame.
  std::size_t updated() const { return updated_; }
  // Robot points assigned on the last frame.
  std::size_t robot_points() const { return robot_points_; }

 private:
  void check_or_start(const Skeleton& skeleton);
  void assign_robot_points();
  void gather_robot_points(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                           const std::vector<std::uint32_t>& categories);
  void assign_known_nearest(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const std::vector<std::uint32_t>& categories,
                            const std::vector<std::uint32_t>& nearest);
  void finish_update(const Skeleton& skeleton, SphereModel& model);

  SphereSkeletonParams params_;
  std::map<std::string, std::vector<float>> radii_;  // r*_k per chain name (state of eq. 10)
  bool started_ = false;
  std::size_t updated_ = 0, robot_points_ = 0;
  // Buffers reused from frame to frame: all chains' centres and the robot points, coordinates
  // apart; per centre the largest squared distance and the count of X_k.
  std::vector<float> cx_, cy_, cz_, px_, py_, pz_;
  std::vector<float> farthest_squared_;
  std::vector<std::uint32_t> support_;
};

}  // namespace plexus::approximators
