// fixed_radius_robot.hpp — the seed's "previous method" (seed 001, section 5, after its ref.
// [15]): every ROI point nearer than a fixed radius to the skeleton is robot, the others are
// obstacles; no superpixels. Without the framework.
//
//   plexus::segmenters::FixedRadiusRobot previous({radius, 0.3});   // radius, d_obs
//   std::vector<std::uint32_t> categories;
//   previous.segment(roi.points, d.values, skeleton, categories);
//
// A point with d(p) < radius is robot. Any other point is an obstacle of each arm whose x_k on
// movable links are nearer than d_obs to it (eq. 12 applied per point: obstacle_left,
// obstacle_right, obstacle_both when near both), and other when near neither. The seed's
// previous method knows no operated object; with `d_pd` set, points nearer than d_pd to an
// arm's end-effector are operated (eq. 11 per point), for a comparison that excludes it alike.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "../common/arm_reach.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::segmenters {

struct FixedRadiusParams {
  double radius = 0.0;           // m; the seed's rule: see radius_enclosing_robot()
  double d_obs = 0.3;            // m, as eq. 12's (the seed's 300 mm)
  std::optional<double> d_pd;    // m; unset: no operated object, as the seed's previous method
};

class FixedRadiusRobot {
 public:
  explicit FixedRadiusRobot(FixedRadiusParams params) : params_(params) {}

  // Labels every point of `cloud` (the ROI) into `categories`, resized to cloud.size(), and
  // returns the number of points per category. Throws plexus::Error when `distance` is not
  // one value per point or the skeleton lacks an arm ('left', 'right') with movable links.
  std::array<std::size_t, robot_category::count> segment(
      const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<float>& distance,
      const Skeleton& skeleton, std::vector<std::uint32_t>& categories);

 private:
  FixedRadiusParams params_;
  ArmReach left_, right_;  // buffers reused from frame to frame
};

// The seed's rule for the previous method's radius (section 5: "as small as possible under
// the premise that no points on the robot will be considered as the obstacle"): the smallest
// float radius for which every point labelled `robot_label` in `truth` (ground truth aligned
// with the ROI cloud, as `distance` is) has d(p) < radius — the next float above the largest
// such d(p). For several frames, take the largest of the frames' radii. Throws plexus::Error
// when the sizes differ, no point is robot, or a robot point's d(p) is not finite.
float radius_enclosing_robot(const std::vector<float>& distance,
                             const std::vector<std::uint32_t>& truth,
                             std::uint32_t robot_label = robot_category::robot);

}  // namespace plexus::segmenters
