// plugins/planners/docking/docking_stage.cpp — stage `docking`: seed 002 §V's position-based
// servoing to the entry pose with shortened modal steps.
//
//   dock: { use: docking, inputs: { pose: vo.pose, entry: doorway.entry },
//           params: { step: 0.025, turn_step_deg: 2, zone_x: 0.05, zone_y: 0.05,
//                     zone_theta_deg: 2.5 } }
//
// Outputs `state` (the door-frame error and in_zone) and `command` (one ModalCommand, stop
// inside the zone). The last entry pose seen is kept while the doorway is not tracked.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "docking.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::planners {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct DockingConfig {
  DockingZone zone;
  DockingSteps steps;
};

DockingConfig read_docking(const plexus::Params& p) {
  DockingConfig c;
  c.zone.x = p.real("zone_x");
  c.zone.y = p.real("zone_y");
  c.zone.theta = p.real("zone_theta_deg") * kDeg;
  c.steps.step = p.real("step");
  c.steps.turn = p.real("turn_step_deg") * kDeg;
  // A step longer than the zone's width can jump over it on every try.
  if (c.steps.step > 2.0 * std::min(c.zone.x, c.zone.y))
    throw plexus::ParamError("step", "must be at most the zone's width (2 * min(zone_x, zone_y))");
  if (c.steps.turn > 2.0 * c.zone.theta)
    throw plexus::ParamError("turn_step_deg", "must be at most the zone's angular width "
                                              "(2 * zone_theta_deg)");
  return c;
}

class Docking final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("docking", plexus::StageKind::planner)
        .doc("Seed 002 §V's docking phase: the robot's error (dx, dy, dtheta) to the entry pose "
             "in door coordinates (x along the entry heading, the door's normal into the "
             "vehicle; y along the door), in_zone inside the target zone (0.1 m x 0.1 m x 5 deg "
             "centred on it), else the next modal command (turn, step forward/back, sidestep) "
             "of one shortened step, reducing first dtheta, then dx, then dy. The robot's "
             "heading is the x axis of its pose. Results: `in_zone` per frame, `dx`, `dy`, "
             "`dtheta_deg`, and a count per command kind.")
        .input<plexus::Pose>("pose", "the robot in the world (its x axis is its heading)")
        .optional_input<plexus::Goal>("entry", "P_entry (doorway.entry); the last one seen "
                                               "is kept when empty")
        .output<plexus::planners::DockingState>("state", "door-frame error and in_zone")
        .output<plexus::ModalCommand>("command", "the next modal directive, stop in "
                                                           "the zone or without an entry")
        .param(ParamSpec::real("step", 0.025).unit("m").range(0.001, 0.2)
                   .doc("step length of forward/backward steps and sidesteps (seed: 2.5 cm)"))
        .param(ParamSpec::real("turn_step_deg", 2.0).unit("deg").range(0.1, 30.0)
                   .doc("angle of one turn in place; at most the zone's 5 deg"))
        .param(ParamSpec::real("zone_x", 0.05).unit("m").range(0.001, 1.0)
                   .doc("half-depth of the target zone along the door's normal"))
        .param(ParamSpec::real("zone_y", 0.05).unit("m").range(0.001, 1.0)
                   .doc("half-width of the target zone along the door"))
        .param(ParamSpec::real("zone_theta_deg", 2.5).unit("deg").range(0.1, 45.0)
                   .doc("half-angle of the target zone"))
        .check(plexus::check_by_throwing(&read_docking))
        .build();
  }

  void configure(const plexus::Params& p) override {
    const DockingConfig c = read_docking(p);
    zone_ = c.zone;
    controller_.emplace(c.zone, c.steps);
  }

  void process(plexus::StageContext& ctx) override {
    const auto pose = ctx.input<plexus::Pose>("pose");
    plexus::require_valid(*pose, ctx.stage_id() + ": input 'pose'");
    if (const auto entry = ctx.input<plexus::Goal>("entry")) {
      if (entry->frame_id != pose->frame_id)
        throw plexus::Error("docking: entry is in frame '" + entry->frame_id +
                            "' but pose is in '" + pose->frame_id + "'");
      entry_ = entry->pose;
    }
    DockingState state;
    state.frame_id = pose->frame_id;
    state.stamp = pose->stamp;
    ModalCommand cmd;
    cmd.stamp = pose->stamp;
    if (entry_) {
      const DoorError e = door_error(plexus::planar_pose_of(pose->world_from_sensor), *entry_);
      state.dx = e.dx;
      state.dy = e.dy;
      state.dtheta = e.dtheta;
      state.in_zone = in_zone(e, zone_);
      state.has_entry = true;
      cmd = controller_->next(e);
      cmd.stamp = pose->stamp;
      ctx.results().record("dx", e.dx);
      ctx.results().record("dy", e.dy);
      ctx.results().record("dtheta_deg", e.dtheta / kDeg);
    } else {
      ctx.results().count("no_entry");
    }
    ctx.results().record("in_zone", state.in_zone ? 1.0 : 0.0);
    ctx.results().count(modal_kind_name(cmd.kind));
    ctx.output("state", std::move(state));
    ctx.output("command", std::move(cmd));
  }

 private:
  DockingZone zone_;
  std::optional<DockingController> controller_;
  std::optional<plexus::PlanarPose> entry_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("docking");
  m.port_type<plexus::planners::DockingState>(
      "the robot's error (dx, dy, dtheta) to the entry pose in door coordinates and whether it "
      "lies in the target zone");
  m.stage<Docking>();
  return m;
}

}  // namespace
}  // namespace plexus::planners

PLEXUS_PLUGIN(plexus::planners::manifest)
