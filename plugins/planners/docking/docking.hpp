// plugins/planners/docking/docking.hpp — seed 002 §V's docking phase: the robot's error to
// the entry pose in door coordinates, the target zone, and the serial modal corrections
// (port type "DockingState"; the commands are plexus/types/modal_command.hpp's).
//
//   plexus::planners::DockingController ctl(DockingZone{}, DockingSteps{});
//   const auto e = plexus::planners::door_error(robot_planar, entry.pose);
//   plexus::ModalCommand cmd = ctl.next(e);              // stop when in the zone
//   if (cmd.kind == ModalKind::step_forward) walk(cmd.amount);  // 0.025 m
//
// Door coordinates: origin at P_entry, x along P_entry's heading (the door's normal, into
// the vehicle), y along the door (left of that heading), theta the robot's yaw minus
// P_entry's yaw, wrapped to (-pi, pi].
#pragma once

#include <string>

#include "plexus/port_type.hpp"
#include "plexus/types/modal_command.hpp"
#include "plexus/types/navigation.hpp"

namespace plexus::planners {

// The robot's error to P_entry in door coordinates and whether it is inside the target zone.
struct DockingState {
  double dx = 0.0;      // m, along the door's normal (positive: beyond P_entry, into the car)
  double dy = 0.0;      // m, along the door (positive: left of P_entry)
  double dtheta = 0.0;  // rad, the robot's yaw minus P_entry's
  bool in_zone = false;
  bool has_entry = false;  // false: no P_entry seen yet, the errors are meaningless
  std::string frame_id = "world";
  double stamp = 0.0;
};

struct DoorError {
  double dx = 0.0;
  double dy = 0.0;
  double dtheta = 0.0;
};

// The target zone's half-widths: seed 002 §V's 0.1 m x 0.1 m x 5 deg centred on P_entry.
struct DockingZone {
  double x = 0.05;
  double y = 0.05;
  double theta = 0.0436332312998582;  // 2.5 deg
};

// The shortened modal steps of seed 002 §V (2.5 cm) and the angle of one turn in place.
struct DockingSteps {
  double step = 0.025;
  double turn = 0.0349065850398866;  // 2 deg
};

// `robot` expressed in the door frame of `entry`.
DoorError door_error(const PlanarPose& robot, const PlanarPose& entry);

bool in_zone(const DoorError& e, const DockingZone& zone);

// The serial corrections of seed 002 §V: "the robot serially reduces first Δθ, then Δx,
// then Δy". The first axis outside the zone is corrected; once started, an axis is corrected
// until its error is within half a step or changes sign (so it does not stop at the zone's
// border, where noise would push it out again), unless an earlier axis leaves the zone.
class DockingController {
 public:
  DockingController(const DockingZone& zone, const DockingSteps& steps)
      : zone_(zone), steps_(steps) {}
  ModalCommand next(const DoorError& e);
  int active_axis() const { return active_; }  // 0 theta, 1 x, 2 y, -1 none

 private:
  DockingZone zone_;
  DockingSteps steps_;
  int active_ = -1;
  double active_sign_ = 0.0;
};

}  // namespace plexus::planners

PLEXUS_PORT_TYPE(plexus::planners::DockingState, "DockingState")
