// dwa.cpp — the Dynamic Window Approach local planner (dwa.hpp has the interface).
//
//   plexus::planners::DwaPlanner dwa(plexus::planners::DwaParams{});
//   auto r = dwa.plan(robot, last_command, grid, path.poses, std::nullopt);
#include "dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "plexus/error.hpp"

namespace plexus::planners {
namespace {

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The distance of p to the polyline (one point: the distance to it).
double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  if (line.size() == 1) return (p - line[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i)
    best = std::min(best, distance_to_segment(p, line[i - 1], line[i]));
  return best;
}

// `n` evenly spaced values from lo to hi (both included; lo alone when they are equal).
std::vector<double> samples(double lo, double hi, int n) {
  if (hi - lo < 1e-12) return {lo};
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  return out;
}

}  // namespace

void check_dwa_params(const DwaParams& p) {
  if (!(p.max_vel_x > 0.0)) throw ParamError("max_vel_x", "must be positive");
  if (p.min_vel_x > p.max_vel_x) throw ParamError("min_vel_x", "must not exceed max_vel_x");
  if (!(p.max_vel_theta > 0.0)) throw ParamError("max_vel_theta", "must be positive");
  if (!(p.acc_lim_x > 0.0)) throw ParamError("acc_lim_x", "must be positive");
  if (!(p.decel_lim_x > 0.0)) throw ParamError("decel_lim_x", "must be positive");
  if (!(p.acc_lim_theta > 0.0)) throw ParamError("acc_lim_theta", "must be positive");
  if (!(p.control_period > 0.0)) throw ParamError("control_period", "must be positive");
  if (p.vx_samples < 2) throw ParamError("vx_samples", "must be at least 2");
  if (p.vtheta_samples < 2) throw ParamError("vtheta_samples", "must be at least 2");
  if (!(p.sim_time > 0.0)) throw ParamError("sim_time", "must be positive");
  if (!(p.time_step > 0.0) || p.time_step > p.sim_time)
    throw ParamError("time_step", "must be positive and at most sim_time");
}

DwaWindow dynamic_window(const DwaVelocity& current, const DwaParams& p) {
  const double v = std::clamp(current.v, p.min_vel_x, p.max_vel_x);
  const double w = std::clamp(current.omega, -p.max_vel_theta, p.max_vel_theta);
  const double T = p.control_period;
  DwaWindow win;
  win.v_min = std::max(p.min_vel_x, v - p.decel_lim_x * T);
  win.v_max = std::min(p.max_vel_x, v + p.acc_lim_x * T);
  win.omega_min = std::max(-p.max_vel_theta, w - p.acc_lim_theta * T);
  win.omega_max = std::min(p.max_vel_theta, w + p.acc_lim_theta * T);
  return win;
}

std::vector<PlanarPose> simulate(const PlanarPose& start, const DwaVelocity& velocity,
                                 double sim_time, double time_step) {
  const int steps = std::max(1, static_cast<int>(std::ceil(sim_time / time_step - 1e-9)));
  std::vector<PlanarPose> out;
  out.reserve(static_cast<std::size_t>(steps));
  PlanarPose p = start;
  const double v = velocity.v;
  const double w = velocity.omega;
  for (int i = 1; i <= steps; ++i) {
    const double dt = std::min(time_step, sim_time - (i - 1) * time_step);
    const double yaw1 = p.yaw + w * dt;
    if (std::abs(w) < 1e-9) {
      p.x += v * dt * std::cos(p.yaw);
      p.y += v * dt * std::sin(p.yaw);
    } else {
      const double r = v / w;
      p.x += r * (std::sin(yaw1) - std::sin(p.yaw));
      p.y -= r * (std::cos(yaw1) - std::cos(p.yaw));
    }
    p.yaw = wrap_angle(yaw1);
    out.push_back(p);
  }
  return out;
}

DwaObstacleCheck check_trajectory(const PlanarPose& start, const std::vector<PlanarPose>& poses,
                                  const OccupancyGrid& grid, bool sum, bool reject_unknown) {
  DwaObstacleCheck check;
  auto score = [&](const PlanarPose& pose, bool may_reject) {
    const auto cell = grid.cell_at(pose.x, pose.y);
    if (!cell) {
      if (may_reject) check.verdict = DwaVerdict::off_grid;
      return;
    }
    const std::uint8_t c = grid.cost[grid.index(cell->x, cell->y)];
    if (may_reject) {
      if (c == cost::kLethal) check.verdict = DwaVerdict::lethal;
      else if (c == cost::kInscribed) check.verdict = DwaVerdict::inscribed;
      else if (c == cost::kUnknown && reject_unknown) check.verdict = DwaVerdict::unknown;
      if (check.verdict != DwaVerdict::admissible) return;
    }
    // An unknown cell that is let through counts as the highest non-inscribed cost.
    const double value = c == cost::kUnknown ? 252.0 : static_cast<double>(c);
    check.cost = sum ? check.cost + value : std::max(check.cost, value);
  };
  // The start's cell scores but never rejects: the robot is there already, and refusing every
  // trajectory because of it would only leave it spinning where it stands.
  score(start, false);
  for (const PlanarPose& pose : poses) {
    score(pose, true);
    if (check.verdict != DwaVerdict::admissible) break;
  }
  return check;
}

DwaPlanner::DwaPlanner(DwaParams params) : params_(params) { check_dwa_params(params_); }

DwaResult DwaPlanner::plan(const PlanarPose& robot, const DwaVelocity& current,
                           const OccupancyGrid& grid, const std::vector<PlanarPose>& path,
                           const std::optional<Eigen::Vector2d>& goal) const {
  const DwaParams& p = params_;
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.cost.size() != static_cast<std::size_t>(grid.width) * grid.height)
    throw Error("dwa needs the grid's costmap: cost holds " + std::to_string(grid.cost.size()) +
                " values for " + std::to_string(grid.width) + " x " +
                std::to_string(grid.height) + " cells");
  if (path.empty()) throw Error("dwa got an empty path");
  if (p.max_vel_x * p.time_step > grid.resolution)
    throw Error("dwa: max_vel_x * time_step (" + std::to_string(p.max_vel_x * p.time_step) +
                " m) exceeds the grid's resolution (" + std::to_string(grid.resolution) +
                " m): a trajectory could step over a lethal cell");

  // The path the critics see: from the pose nearest the robot on, `lookahead` metres of it.
  const Eigen::Vector2d here(robot.x, robot.y);
  std::size_t nearest = 0;
  double nearest_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d2 = (Eigen::Vector2d(path[i].x, path[i].y) - here).squaredNorm();
    if (d2 < nearest_d2) {
      nearest_d2 = d2;
      nearest = i;
    }
  }
  std::vector<Eigen::Vector2d> local{{path[nearest].x, path[nearest].y}};
  double along = 0.0;
  std::size_t last = nearest;
  while (last + 1 < path.size() && along < p.lookahead) {
    ++last;
    const Eigen::Vector2d q(path[last].x, path[last].y);
    along += (q - local.back()).norm();
    local.push_back(q);
  }
  // GoalDist's target: the goal once the window reaches the path's end, else the window's end.
  const bool reaches_end = last + 1 == path.size();
  const Eigen::Vector2d target = reaches_end && goal ? *goal : local.back();
  // GoalAlign's target: as Nav2, the target pushed forward_point_distance on along the
  // direction from the robot to it, so that the nose is drawn to where it will point.
  Eigen::Vector2d to_target = target - here;
  const double target_dist = to_target.norm();
  if (target_dist > 1e-9) to_target /= target_dist;
  const Eigen::Vector2d align_target = target + p.forward_point_distance * to_target;
  // As Nav2, PathAlign is off near the target: keeping the nose on the path destabilises there.
  const bool path_align_on = target_dist > p.forward_point_distance;

  const DwaWindow win = dynamic_window(current, p);
  const double inv_res = 1.0 / grid.resolution;
  DwaResult result;
  double best_total = std::numeric_limits<double>::infinity();
  for (const double v : samples(win.v_min, win.v_max, p.vx_samples)) {
    for (const double w : samples(win.omega_min, win.omega_max, p.vtheta_samples)) {
      std::vector<PlanarPose> traj = simulate(robot, {v, w}, p.sim_time, p.time_step);
      const DwaObstacleCheck check =
          check_trajectory(robot, traj, grid, p.obstacle_sum, p.reject_unknown);
      switch (check.verdict) {
        case DwaVerdict::admissible: break;
        case DwaVerdict::lethal: ++result.rejected_lethal; break;
        case DwaVerdict::inscribed: ++result.rejected_inscribed; break;
        case DwaVerdict::unknown: ++result.rejected_unknown; break;
        case DwaVerdict::off_grid: ++result.rejected_off_grid; break;
      }
      if (check.verdict != DwaVerdict::admissible) {
        ++result.rejected;
        continue;
      }
      ++result.admissible;
      const PlanarPose& end = traj.back();
      const Eigen::Vector2d e(end.x, end.y);
      const Eigen::Vector2d nose = e + p.forward_point_distance *
                                           Eigen::Vector2d(std::cos(end.yaw), std::sin(end.yaw));
      DwaScores s;
      s.path_dist = distance_to_polyline(e, local) * inv_res;
      s.goal_dist = (e - target).norm() * inv_res;
      s.path_align = path_align_on ? distance_to_polyline(nose, local) * inv_res : 0.0;
      s.goal_align = (nose - align_target).norm() * inv_res;
      s.obstacle = check.cost;
      s.speed = (p.max_vel_x - v) / p.max_vel_x;
      // PathAlign's weight carries Nav2's factor 0.5 * resolution (PathAlignCritic::getScale).
      s.total = p.path_dist_scale * s.path_dist + p.goal_dist_scale * s.goal_dist +
                p.path_align_scale * 0.5 * grid.resolution * s.path_align +
                p.goal_align_scale * s.goal_align + p.obstacle_scale * s.obstacle +
                p.speed_scale * s.speed;
      if (s.total < best_total) {
        best_total = s.total;
        result.command = {v, w};
        result.trajectory = std::move(traj);
        result.scores = s;
      }
    }
  }

  if (result.admissible == 0) {
    // Stop and turn toward the path: toward its pose forward_point_distance ahead of the
    // nearest, at max_vel_theta clamped into the window (a turn the other way first slows).
    Eigen::Vector2d aim = local.back();
    double acc = 0.0;
    for (std::size_t i = 1; i < local.size(); ++i) {
      acc += (local[i] - local[i - 1]).norm();
      if (acc >= p.forward_point_distance) {
        aim = local[i];
        break;
      }
    }
    const Eigen::Vector2d d = aim - here;
    const double bearing = d.squaredNorm() > 1e-12 ? std::atan2(d.y(), d.x()) : path[last].yaw;
    const double turn = wrap_angle(bearing - robot.yaw);
    const double w = std::clamp((turn >= 0.0 ? 1.0 : -1.0) * p.max_vel_theta, win.omega_min,
                                win.omega_max);
    result.command = {0.0, w};
    result.trajectory = simulate(robot, result.command, p.sim_time, p.time_step);
    result.scores = DwaScores{};
    result.rotate_in_place = true;
  }
  return result;
}

}  // namespace plexus::planners
