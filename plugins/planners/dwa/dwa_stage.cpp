// dwa_stage.cpp — the dwa planner stage (seed 003's local planner) and the plugin's manifest.
//
//   local:
//     use: dwa
//     inputs: { grid: costmap.grid, path: global.path, pose: ekf.pose, goal: goals.goal }
//     params: { max_vel_x: 0.2, sim_time: 1.7 }
#include <cmath>
#include <optional>
#include <utility>

#include "dwa.hpp"
#include "plexus/frame_check.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

DwaParams read_params(const plexus::Params& p) {
  DwaParams d;
  d.max_vel_x = p.real("max_vel_x");
  d.min_vel_x = p.real("min_vel_x");
  d.max_vel_theta = p.real("max_vel_theta");
  d.acc_lim_x = p.real("acc_lim_x");
  d.decel_lim_x = p.real("decel_lim_x");
  d.acc_lim_theta = p.real("acc_lim_theta");
  d.control_period = p.real("control_period");
  d.vx_samples = static_cast<int>(p.integer("vx_samples"));
  d.vtheta_samples = static_cast<int>(p.integer("vtheta_samples"));
  d.sim_time = p.real("sim_time");
  d.time_step = p.real("time_step");
  d.forward_point_distance = p.real("forward_point_distance");
  d.path_dist_scale = p.real("path_dist_scale");
  d.goal_dist_scale = p.real("goal_dist_scale");
  d.path_align_scale = p.real("path_align_scale");
  d.goal_align_scale = p.real("goal_align_scale");
  d.obstacle_scale = p.real("obstacle_scale");
  d.speed_scale = p.real("speed_scale");
  d.obstacle_sum = p.boolean("obstacle_sum");
  d.reject_unknown = p.boolean("reject_unknown");
  d.lookahead = p.real("lookahead");
  check_dwa_params(d);
  return d;
}

class DwaStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const DwaParams d;
    auto scale = [](const char* name, double value, const char* doc) {
      return ParamSpec::real(name, value).at_least(0.0).doc(doc);
    };
    return plexus::ContractBuilder("dwa", plexus::StageKind::planner)
        .doc("Dynamic Window Approach local planner (seed 003, 4.2.3; Nav2 DWB's critics). The "
             "window is what acc_lim_x, decel_lim_x and acc_lim_theta reach from the current "
             "velocity in control_period, within the speed limits; the current velocity is this "
             "stage's own last command (zero on the first tick and after the goal is reached). "
             "vx_samples x vtheta_samples (v, w) over it are rolled out with the unicycle model "
             "for sim_time; a trajectory through a lethal (254) or inscribed (253) cell, off the "
             "grid, or through an unknown cell (255) when reject_unknown, is rejected; the others "
             "are scored by PathDist, GoalDist, PathAlign, GoalAlign (distances in cells), "
             "BaseObstacle (costs) and a speed preference, and the cheapest is commanded. None "
             "admissible: v = 0 and a rotation in place toward the path (counted). Within the "
             "goal's tolerance (or goal_tolerance of the path's end without a goal): zero.")
        .input<plexus::OccupancyGrid>("grid", "the local costmap (its `cost` is required), in "
                                              "the frame of the path and the pose")
        .input<plexus::Path>("path", "the global path (astar), in the grid's frame")
            .needs_same(property::frame, "grid", property::frame)
        .input<plexus::Pose>("pose", "the robot's base in the grid's frame: position and yaw "
                                     "of world_from_sensor")
            .needs_same(property::frame, "grid", property::frame)
        .optional_input<plexus::Goal>("goal", "the goal: where GoalDist pulls once the path's "
                                              "end is in view, and its tolerance; none: the "
                                              "path's end with goal_tolerance")
        .output<plexus::Twist>("cmd_vel", "linear.x = v (m/s), angular.z = w (rad/s), in the "
                                          "base frame")
            .has_from_param(property::frame, "base_frame")
        .output<plexus::Path>("trajectory", "the chosen trajectory's poses (the rotation's "
                                            "when rotating in place; empty at the goal), for "
                                            "drawing")
            .has_like(property::frame, "grid")
        .param(ParamSpec::real("max_vel_x", d.max_vel_x).unit("m/s").range(0.0, 2.0)
                   .doc("top forward speed: the seed's lab speed"))
        .param(ParamSpec::real("min_vel_x", d.min_vel_x).unit("m/s").range(-2.0, 2.0)
                   .doc("lowest forward speed (negative: reversing)"))
        .param(ParamSpec::real("max_vel_theta", d.max_vel_theta).unit("rad/s").range(0.0, 5.0)
                   .doc("largest |w|"))
        .param(ParamSpec::real("acc_lim_x", d.acc_lim_x).unit("m/s^2").range(0.0, 10.0)
                   .doc("forward acceleration limit"))
        .param(ParamSpec::real("decel_lim_x", d.decel_lim_x).unit("m/s^2").range(0.0, 10.0)
                   .doc("deceleration limit (a magnitude)"))
        .param(ParamSpec::real("acc_lim_theta", d.acc_lim_theta).unit("rad/s^2").range(0.0, 20.0)
                   .doc("angular acceleration limit"))
        .param(ParamSpec::real("control_period", d.control_period).unit("s").range(0.001, 2.0)
                   .doc("the time between two commands, over which the accelerations act"))
        .param(ParamSpec::integer("vx_samples", d.vx_samples).range(2, 200)
                   .doc("samples of v across the window (Nav2 DWB: 20)"))
        .param(ParamSpec::integer("vtheta_samples", d.vtheta_samples).range(2, 200)
                   .doc("samples of w across the window (Nav2 DWB: 20)"))
        .param(ParamSpec::real("sim_time", d.sim_time).unit("s").range(0.05, 10.0)
                   .doc("how far ahead each (v, w) is rolled out (Nav2 DWB: 1.7)"))
        .param(ParamSpec::real("time_step", d.time_step).unit("s").range(0.001, 1.0)
                   .doc("roll-out step; max_vel_x * time_step must not exceed the grid's "
                        "resolution (checked per tick)"))
        .param(ParamSpec::real("forward_point_distance", d.forward_point_distance).unit("m")
                   .range(0.0, 5.0)
                   .doc("PathAlign's and GoalAlign's point ahead of the trajectory's end "
                        "(Nav2: 0.325)"))
        .param(scale("path_dist_scale", d.path_dist_scale, "PathDist weight (Nav2: 32)"))
        .param(scale("goal_dist_scale", d.goal_dist_scale, "GoalDist weight (Nav2: 24)"))
        .param(scale("path_align_scale", d.path_align_scale,
                     "PathAlign weight, times 0.5 * resolution as in Nav2 (Nav2: 32)"))
        .param(scale("goal_align_scale", d.goal_align_scale, "GoalAlign weight (Nav2: 24)"))
        .param(scale("obstacle_scale", d.obstacle_scale, "BaseObstacle weight (Nav2: 0.02)"))
        .param(scale("speed_scale", d.speed_scale,
                     "weight of (max_vel_x - v) / max_vel_x, a preference for speed (not in "
                     "Nav2's default critics)"))
        .param(ParamSpec::boolean("obstacle_sum", d.obstacle_sum)
                   .doc("BaseObstacle sums the costs along the trajectory (else their maximum)"))
        .param(ParamSpec::boolean("reject_unknown", d.reject_unknown)
                   .doc("a trajectory through an unknown cell (255) is rejected (else it costs "
                        "252)"))
        .param(ParamSpec::real("lookahead", d.lookahead).unit("m").range(0.0, 100.0)
                   .doc("metres of path past the robot's nearest path pose that the critics see; "
                        "its end is GoalDist's target until the path's end is in view"))
        .param(ParamSpec::real("goal_tolerance", 0.25).unit("m").range(0.0, 10.0)
                   .doc("reached distance to the path's end when no goal is connected (Nav2's "
                        "xy_goal_tolerance 0.25)"))
        .param(ParamSpec::string("base_frame", "base").doc("cmd_vel's frame_id"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_params(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    planner_.emplace(read_params(params));
    goal_tolerance_ = params.real("goal_tolerance");
    base_frame_ = params.string("base_frame");
  }

  void process(plexus::StageContext& ctx) override {
    const auto grid = ctx.input<plexus::OccupancyGrid>("grid");
    const auto path = ctx.input<plexus::Path>("path");
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto goal = ctx.input<plexus::Goal>("goal");
    plexus::require_same_frame(grid->frame_id, path->frame_id, "path");
    plexus::require_same_frame(grid->frame_id, pose->frame_id, "pose");
    if (goal) plexus::require_same_frame(grid->frame_id, goal->frame_id, "goal");
    plexus::require_valid(*pose, "dwa");

    const PlanarPose robot = plexus::planar_pose_of(pose->world_from_sensor);
    plexus::Results& r = ctx.results();
    plexus::Twist cmd;
    cmd.frame_id = base_frame_;
    cmd.stamp = pose->stamp;
    plexus::Path traj;
    traj.frame_id = grid->frame_id;
    traj.stamp = pose->stamp;

    std::optional<Eigen::Vector2d> goal_xy;
    double tolerance = goal_tolerance_;
    if (goal) {
      goal_xy = Eigen::Vector2d(goal->pose.x, goal->pose.y);
      tolerance = goal->tolerance;
    } else if (!path->poses.empty()) {
      goal_xy = Eigen::Vector2d(path->poses.back().x, path->poses.back().y);
    }
    const bool reached =
        goal_xy && (*goal_xy - Eigen::Vector2d(robot.x, robot.y)).norm() <= tolerance;
    if (reached) {
      r.count("goal_reached");
      last_ = DwaVelocity{};
    } else {
      const DwaResult res = planner_->plan(robot, last_, *grid, path->poses,
                                           goal ? goal_xy : std::nullopt);
      r.count("admissible", res.admissible);
      r.count("rejected", res.rejected);
      r.count("rejected_lethal", res.rejected_lethal);
      r.count("rejected_inscribed", res.rejected_inscribed);
      r.count("rejected_unknown", res.rejected_unknown);
      r.count("rejected_off_grid", res.rejected_off_grid);
      if (res.rotate_in_place) r.count("rotate_in_place");
      last_ = res.command;
      traj.poses = res.trajectory;
      for (std::size_t i = 1; i < traj.poses.size(); ++i)
        traj.length += std::hypot(traj.poses[i].x - traj.poses[i - 1].x,
                                  traj.poses[i].y - traj.poses[i - 1].y);
      traj.cost = res.scores.total;
    }
    cmd.linear.x() = last_.v;
    cmd.angular.z() = last_.omega;
    r.record("v", last_.v);
    r.record("omega", last_.omega);
    ctx.output("cmd_vel", std::move(cmd));
    ctx.output("trajectory", std::move(traj));
  }

 private:
  std::optional<DwaPlanner> planner_;
  DwaVelocity last_;  // the last command: the velocity the window is built around
  double goal_tolerance_ = 0.25;
  std::string base_frame_ = "base";
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("dwa");
  m.stage<DwaStage>();
  return m;
}

}  // namespace
}  // namespace plexus::planners

PLEXUS_PLUGIN(plexus::planners::manifest)
