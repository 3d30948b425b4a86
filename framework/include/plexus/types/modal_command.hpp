// plexus/types/modal_command.hpp — one directive of a modal walking controller (port type
// "ModalCommand"): Hubo 2+'s "walk forward", "turn in place left", "stop" (seed 002 §IV),
// with the sizes of §V's shortened steps and sidesteps.
//
//   plexus::ModalCommand turn{plexus::ModalKind::turn_left, 0.35};   // 20 deg, in place
//   plexus::ModalCommand walk{plexus::ModalKind::step_forward, 1.2};  // 1.2 m straight on
//   std::string name = plexus::modal_kind_name(walk.kind);            // "step_forward"
//
// A modal controller takes a discrete directive and its size, not a velocity: it "cannot turn
// while walking" and these moves "cannot be combined" (seed 002 §IV–§V), so a Twist would
// describe motions it cannot make.
#pragma once

#include <optional>
#include <string>

#include "plexus/port_type.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

enum class ModalKind { stop, turn_left, turn_right, step_forward, step_backward, sidestep_left,
                       sidestep_right };

const char* modal_kind_name(ModalKind kind);
// The kind named `name` (as modal_kind_name spells it), or nothing.
std::optional<ModalKind> modal_kind_from_name(const std::string& name);

// One directive: its kind and size, metres for steps and sidesteps, radians for turns (>= 0),
// in the robot's own frame (x forward, y left).
struct ModalCommand {
  ModalKind kind = ModalKind::stop;
  double amount = 0.0;
  std::string frame_id = "base";
  Stamp stamp;
};

}  // namespace plexus

PLEXUS_PORT_TYPE(plexus::ModalCommand, "ModalCommand")
