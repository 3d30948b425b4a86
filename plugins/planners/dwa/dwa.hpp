// dwa.hpp — the Dynamic Window Approach local planner (seed 003, 4.2.3; Nav2's DWB critics),
// without the framework.
//
//   plexus::planners::DwaPlanner dwa(plexus::planners::DwaParams{});   // Nav2-like defaults
//   plexus::planners::DwaVelocity last{0.1, 0.0};                       // the last command
//   plexus::planners::DwaResult r = dwa.plan(robot, last, grid, path.poses, goal_xy);
//   cmd.linear.x() = r.command.v;  cmd.angular.z() = r.command.omega;
//
// One call: the dynamic window around the current velocity (what the accelerations reach in one
// control period, within the speed limits), a vx_samples × vtheta_samples grid of (v, ω) over it,
// each rolled out with the unicycle model for sim_time in steps of time_step, trajectories
// touching a lethal or inscribed cell (or an unknown one, or leaving the grid) rejected, the
// others scored by the weighted critics (the README has each) and the cheapest chosen. When
// none is admissible the command is v = 0 and a rotation in place toward the path.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"

namespace plexus::planners {

struct DwaParams {
  double max_vel_x = 0.2;        // m/s, the seed's lab speed
  double min_vel_x = 0.0;        // m/s, no reversing (the camera looks forward)
  double max_vel_theta = 0.6;    // rad/s, |ω| limit
  double acc_lim_x = 0.5;        // m/s², speeding up
  double decel_lim_x = 0.5;      // m/s², slowing down (a magnitude)
  double acc_lim_theta = 1.5;    // rad/s²
  double control_period = 0.1;   // s, the time the window's accelerations act over
  int vx_samples = 20;
  int vtheta_samples = 20;
  double sim_time = 1.7;         // s
  double time_step = 0.05;       // s
  double forward_point_distance = 0.325;  // m, PathAlign's and GoalAlign's look-ahead point
  double path_dist_scale = 32.0;
  double goal_dist_scale = 24.0;
  double path_align_scale = 32.0;
  double goal_align_scale = 24.0;
  double obstacle_scale = 0.02;
  double speed_scale = 8.0;
  bool obstacle_sum = false;     // BaseObstacle: sum of the costs (true) or their maximum
  bool reject_unknown = true;    // cost 255 rejects a trajectory
  double lookahead = 1.5;        // m of path past the robot's nearest pose that the critics see
};

// Throws plexus::ParamError naming the parameter when the values cannot work together.
void check_dwa_params(const DwaParams& p);

struct DwaVelocity {
  double v = 0.0;      // m/s forward
  double omega = 0.0;  // rad/s counter-clockwise
};

struct DwaWindow {
  double v_min = 0.0, v_max = 0.0;
  double omega_min = 0.0, omega_max = 0.0;
};

// [v − decel·T, v + acc·T] ∩ [min_vel_x, max_vel_x], [ω − α·T, ω + α·T] ∩ [−ω_max, ω_max]
// (T = control_period). A current velocity outside the limits is first clamped into them.
DwaWindow dynamic_window(const DwaVelocity& current, const DwaParams& p);

// The unicycle rolled out at constant (v, ω) from `start`: the poses after each time step,
// the last at sim_time exactly (a shorter final step when sim_time is not a multiple). Each step
// is the exact arc, so every pose lies on the circle of radius v/ω (the line for ω = 0).
std::vector<PlanarPose> simulate(const PlanarPose& start, const DwaVelocity& velocity,
                                 double sim_time, double time_step);

enum class DwaVerdict { admissible, lethal, inscribed, unknown, off_grid };

// Why a trajectory is refused (or admissible), and its BaseObstacle score (sum or max of the
// costs of the cells its poses fall in, the start's cell included).
struct DwaObstacleCheck {
  DwaVerdict verdict = DwaVerdict::admissible;
  double cost = 0.0;
};
DwaObstacleCheck check_trajectory(const PlanarPose& start, const std::vector<PlanarPose>& poses,
                                  const OccupancyGrid& grid, bool sum, bool reject_unknown);

struct DwaScores {
  double path_dist = 0, goal_dist = 0, path_align = 0, goal_align = 0, obstacle = 0, speed = 0;
  double total = 0;  // the weighted sum
};

struct DwaResult {
  DwaVelocity command;
  std::vector<PlanarPose> trajectory;  // the chosen one (the rotation's when rotating in place)
  DwaScores scores;                    // the chosen one's, unweighted (all 0 when rotating)
  bool rotate_in_place = false;        // no admissible trajectory
  int admissible = 0;
  int rejected = 0;
  int rejected_lethal = 0, rejected_inscribed = 0, rejected_unknown = 0, rejected_off_grid = 0;
};

class DwaPlanner {
 public:
  explicit DwaPlanner(DwaParams params);  // check_dwa_params()

  // One command. `grid.cost` must hold width × height values; `path` must not be empty (both
  // throw plexus::Error). `goal`: where GoalDist and GoalAlign pull; none: the path's last pose
  // within reach (see the README). The robot's pose, path and goal in the grid's frame.
  DwaResult plan(const PlanarPose& robot, const DwaVelocity& current, const OccupancyGrid& grid,
                 const std::vector<PlanarPose>& path,
                 const std::optional<Eigen::Vector2d>& goal) const;

  const DwaParams& params() const { return params_; }

 private:
  DwaParams params_;
};

}  // namespace plexus::planners
