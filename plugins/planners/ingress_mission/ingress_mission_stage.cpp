// ingress_mission_stage.cpp — stage `ingress_mission`: seed 002's search → approach →
// docking phases, the one stage that decides what Hubo's modal walking controller does.
//
//   mission:
//     use: ingress_mission
//     inputs: { pose: robot.pose, still: still.no_movement, entry: doorway.entry,
//               subgoals: approach.subgoals@previous, dock: dock.command,
//               dock_state: dock.state }
//   approach: { use: astar_grid, inputs: { grid: map.grid, goal: mission.goal, start: robot.pose } }
//   hubo:     { use: hubo_ingress, inputs: { command: mission.command@previous,
//                                            goal: mission.goal@previous } }
#include <cmath>
#include <optional>
#include <string>

#include "../docking/docking.hpp"
#include "../../trackers/visual_odometry/no_movement.hpp"
#include "ingress_mission.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/modal_command.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

constexpr double kDeg = M_PI / 180.0;

IngressMissionConfig read_config(const Params& p) {
  IngressMissionConfig c;
  c.search_frames = static_cast<int>(p.integer("search_frames"));
  c.search_spread = p.real("search_spread");
  c.search_timeout = p.real("search_timeout");
  c.reach_tolerance = p.real("reach_tolerance");
  c.turn_tolerance = p.real("turn_tolerance") * kDeg;
  c.approach_tolerance = p.real("approach_tolerance");
  c.approach_offset = p.real("approach_offset");
  c.settle_timeout = p.real("settle_timeout");
  c.max_approach_directives = static_cast<int>(p.integer("max_approach_directives"));
  c.docking_timeout = p.real("docking_timeout");
  c.plan_timeout = p.real("plan_timeout");
  if (c.reach_tolerance > c.approach_tolerance)
    throw ParamError("reach_tolerance", "must be at most approach_tolerance");
  return c;
}

void require_frame_of(const std::string& what, const std::string& frame, const Pose& pose,
                      const std::string& who) {
  if (frame != pose.frame_id)
    throw Error(who + ": input '" + what + "' is in frame '" + frame + "' but 'pose' is in '" +
                pose.frame_id + "'; every input must be in the robot pose's frame");
}

class IngressMissionStage final : public Stage {
 public:
  static StageContract contract() {
    return ContractBuilder("ingress_mission", StageKind::planner)
        .doc("Seed 002's phases of vehicle ingress. search: the robot stands while doorway "
             "sightings of P_entry arrive; after search_frames that agree within "
             "search_spread of their median, that median is the goal. approach (§IV): walk the "
             "planner's subgoals by turning in place to face the next one (beyond "
             "turn_tolerance) and walking straight to it; a subgoal within reach_tolerance or "
             "passed is reached, the goal (P_entry moved back by approach_offset) within "
             "approach_tolerance, then turn to P_entry's heading. "
             "docking (§V): pass on the docking planner's shortened steps until its measured "
             "error is in the target zone: done. Each directive waits until visual odometry "
             "reports no movement (§V), after movement was seen or settle_timeout. failed, "
             "with the reason (summary `outcome`), on a search, plan or docking timeout or "
             "too many approach directives. Results: `phase` per frame (0 search, 1 approach, "
             "2 docking, 3 done, 4 failed), a count per directive kind, summaries `outcome`, "
             "`search_end_s`, `approach_end_s`, `docking_end_s`, `entry_x/y/yaw_deg`.")
        .input<Pose>("pose", "the robot in the world (visual odometry); its x axis is its "
                             "heading")
        .input<trackers::NoMovement>("still", "no_movement on the same odometry (seed 002 §V)")
        .optional_input<Goal>("entry", "P_entry seen on this frame (doorway.entry)")
        .optional_input<Path>("subgoals", "the approach planner's subgoals, through a feedback "
                                          "edge (approach.subgoals@previous)")
        .optional_input<ModalCommand>("dock", "the docking planner's next directive")
        .optional_input<DockingState>("dock_state", "the docking planner's measured error")
        .output<ModalCommand>("command", "a new directive when one is decided (none while one "
                                         "runs); stop once done or failed")
        .output<Goal>("goal", "the approach goal once P_entry is chosen (P_entry moved back by "
                              "approach_offset), for the approach planner and the walking "
                              "simulator; all_reached once done")
            .has_like(property::frame, "pose")
        .param(ParamSpec::integer("search_frames", 10).range(1, 1000)
                   .doc("P_entry sightings averaged (median) before walking"))
        .param(ParamSpec::real("search_spread", 0.10).unit("m").range(0.001, 10.0)
                   .doc("sightings farther than this from the median are dropped and the "
                        "search goes on"))
        .param(ParamSpec::real("search_timeout", 15.0).unit("s").range(0.1, 1e6)
                   .doc("no agreed P_entry by then: failed"))
        .param(ParamSpec::real("reach_tolerance", 0.08).unit("m").range(0.001, 10.0)
                   .doc("a subgoal this close (or passed along its segment) is reached"))
        .param(ParamSpec::real("turn_tolerance", 3.0).unit("deg").range(0.1, 90.0)
                   .doc("a heading error above this is turned in place before walking"))
        .param(ParamSpec::real("approach_tolerance", 0.15).unit("m").range(0.001, 10.0)
                   .doc("within this of P_entry the approach ends: docking corrects the rest"))
        .param(ParamSpec::real("approach_offset", 0.10).unit("m").range(0.0, 2.0)
                   .doc("the approach goal is P_entry moved back this far along its heading: "
                        "P_entry lies a stand-off from the vehicle, where the costmap's "
                        "inflation can block it; docking steps the rest"))
        .param(ParamSpec::real("settle_timeout", 1.5).unit("s").range(0.0, 100.0)
                   .doc("a directive that showed no movement counts as over after this"))
        .param(ParamSpec::integer("max_approach_directives", 80).range(1, 100000)
                   .doc("more directives in the approach: failed"))
        .param(ParamSpec::real("docking_timeout", 60.0).unit("s").range(0.1, 1e6)
                   .doc("not in the target zone after this long in docking: failed"))
        .param(ParamSpec::real("plan_timeout", 5.0).unit("s").range(0.1, 1e6)
                   .doc("no subgoals this long into the approach: failed"))
        .check(check_by_throwing(&read_config))
        .build();
  }

  void configure(const Params& p) override { mission_.emplace(read_config(p)); }

  void process(StageContext& ctx) override {
    const std::string who = ctx.stage_id();
    const auto pose = ctx.input<Pose>("pose");
    require_valid(*pose, who + ": input 'pose'");
    MissionStep in;
    in.stamp = pose->stamp;
    in.robot = planar_pose_of(pose->world_from_sensor);
    in.still = ctx.input<trackers::NoMovement>("still")->still;
    if (const auto entry = ctx.input<Goal>("entry")) {
      require_frame_of("entry", entry->frame_id, *pose, who);
      in.entry = entry->pose;
    }
    if (const auto sub = ctx.input<Path>("subgoals")) {
      require_frame_of("subgoals", sub->frame_id, *pose, who);
      in.subgoals = *sub;
    }
    if (const auto dock = ctx.input<ModalCommand>("dock")) in.dock = *dock;
    if (const auto state = ctx.input<DockingState>("dock_state"))
      in.dock_in_zone = state->has_entry && state->in_zone;

    const IngressPhase before = mission_->phase();
    MissionDecision out = mission_->step(in);
    const IngressPhase now = mission_->phase();
    Results& r = ctx.results();
    if (now != before) {
      r.set(std::string(ingress_phase_name(before)) + "_end_s", in.stamp);
      if (now == IngressPhase::done || now == IngressPhase::failed) out.command = ModalCommand{};
      if (now == IngressPhase::approach) {
        r.set("entry_x", mission_->entry()->x);
        r.set("entry_y", mission_->entry()->y);
        r.set("entry_yaw_deg", mission_->entry()->yaw / kDeg);
      }
    }
    r.set("outcome", now == IngressPhase::failed ? "failed: " + mission_->failure()
                                                 : std::string(ingress_phase_name(now)));
    r.record("phase", static_cast<double>(static_cast<int>(now)));
    if (out.command) {
      out.command->stamp = in.stamp;
      r.count(std::string("directive.") + modal_kind_name(out.command->kind));
      ctx.output("command", std::move(*out.command));
    }
    if (out.goal) {
      out.goal->frame_id = pose->frame_id;
      ctx.output("goal", std::move(*out.goal));
    }
  }

 private:
  std::optional<IngressMission> mission_;
};

PluginManifest manifest() {
  PluginManifest m("ingress_mission");
  m.stage<IngressMissionStage>();
  return m;
}

}  // namespace
}  // namespace plexus::planners

PLEXUS_PLUGIN(plexus::planners::manifest)
