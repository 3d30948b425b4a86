// plugins/planners/docking/docking.cpp — door-frame errors and the serial modal corrections
// of seed 002 §V (docking.hpp).
//
//   DockingController ctl({}, {});
//   ModalCommand c = ctl.next(door_error(robot, entry));
#include "docking.hpp"

#include <cmath>

namespace plexus::planners {

DoorError door_error(const PlanarPose& robot, const PlanarPose& entry) {
  const double c = std::cos(entry.yaw), s = std::sin(entry.yaw);
  const double ex = robot.x - entry.x, ey = robot.y - entry.y;
  DoorError e;
  e.dx = c * ex + s * ey;
  e.dy = -s * ex + c * ey;
  e.dtheta = wrap_angle(robot.yaw - entry.yaw);
  return e;
}

bool in_zone(const DoorError& e, const DockingZone& zone) {
  return std::abs(e.dx) <= zone.x && std::abs(e.dy) <= zone.y &&
         std::abs(e.dtheta) <= zone.theta;
}

ModalCommand DockingController::next(const DoorError& e) {
  ModalCommand cmd;
  if (in_zone(e, zone_)) {
    active_ = -1;
    return cmd;
  }
  const double err[3] = {e.dtheta, e.dx, e.dy};
  const double tol[3] = {zone_.theta, zone_.x, zone_.y};
  const double step[3] = {steps_.turn, steps_.step, steps_.step};
  int first_out = -1;
  for (int i = 0; i < 3 && first_out < 0; ++i)
    if (std::abs(err[i]) > tol[i]) first_out = i;
  if (active_ >= 0) {
    const double v = err[active_];
    const bool settled = std::abs(v) <= 0.5 * step[active_] || v * active_sign_ < 0.0;
    if (settled || first_out < active_) active_ = -1;
  }
  if (active_ < 0) {
    active_ = first_out;
    active_sign_ = err[active_] >= 0.0 ? 1.0 : -1.0;
  }
  const bool positive = err[active_] > 0.0;
  cmd.amount = step[active_];
  if (active_ == 0)
    cmd.kind = positive ? ModalKind::turn_right : ModalKind::turn_left;
  else if (active_ == 1)
    cmd.kind = positive ? ModalKind::step_backward : ModalKind::step_forward;
  else
    cmd.kind = positive ? ModalKind::sidestep_right : ModalKind::sidestep_left;
  return cmd;
}

}  // namespace plexus::planners
