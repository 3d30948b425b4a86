// plexus/types/navigation.hpp — what a planar robot is told and does: a planned path, a goal,
// a velocity command (port types "Path", "Goal", "Twist").
//
//   plexus::Path path;                          // from astar_grid, in path.frame_id
//   path.poses.push_back({1.0, 2.0, 0.0});      // x, y (m), yaw (rad)
//   plexus::Twist cmd;                          // from dwa: the future ROS 2 /cmd_vel
//   cmd.linear.x() = 0.2;                       // m/s forward
//   cmd.angular.z() = 0.1;                      // rad/s, counter-clockwise seen from above
//
// Planar poses are in a z-up frame (world, map or odom): yaw about z, 0 along x.
#pragma once

#include <string>
#include <vector>

#include <cmath>

#include <Eigen/Geometry>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

struct PlanarPose {
  double x = 0.0;    // metres
  double y = 0.0;
  double yaw = 0.0;  // radians, about z
};

// An angle in (-pi, pi] (radians): headings and their differences.
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 6.283185307179586476925;
  a = std::remainder(a, kTwoPi);
  return a <= -kTwoPi / 2 ? a + kTwoPi : a;
}

// A 3-D pose's planar part in its z-up frame: the position's x, y and the heading of its x axis.
inline PlanarPose planar_pose_of(const Eigen::Isometry3d& pose) {
  const auto& r = pose.linear();
  return {pose.translation().x(), pose.translation().y(), std::atan2(r(1, 0), r(0, 0))};
}

// A planned path: poses from the start to the goal.
struct Path {
  std::vector<PlanarPose> poses;
  double length = 0.0;  // metres along the poses
  double cost = 0.0;    // the planner's cost of it (its own units; see the planner)
  std::string frame_id = "world";
  Stamp stamp;
};

// Where to go: one waypoint of a list, and when it counts as reached.
struct Goal {
  PlanarPose pose;
  double tolerance = 0.25;  // metres: reached when the robot is within this of pose's (x, y)
  int index = 0;            // which waypoint of the list (0-based)
  int count = 1;            // how many the list has
  bool all_reached = false; // the last one is reached: the list is done (pose is the last)
  std::string frame_id = "world";
  Stamp stamp;
};

// A velocity command, as geometry_msgs/Twist: in the robot's base frame (x forward, z up).
struct Twist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // m/s
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // rad/s
  std::string frame_id = "base";
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::Path, "Path")
PLEXUS_PORT_TYPE(plexus::Goal, "Goal")
PLEXUS_PORT_TYPE(plexus::Twist, "Twist")
