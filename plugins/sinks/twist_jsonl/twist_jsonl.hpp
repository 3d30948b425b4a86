// twist_jsonl.hpp — velocity commands (the future ROS 2 /cmd_vel) as JSON Lines, one line per
// tick, written whole with obstacle_jsonl's JsonlFile.
//
//   plexus::sinks::JsonlFile file("out/g1/cmd_vel.jsonl");
//   file.append(plexus::sinks::twist_json_line(ctx.frame(), *cmd));
//   file.append(plexus::sinks::no_twist_json_line(ctx.frame(), ctx.tick_stamp()));
//
// The lines look like (numbers in shortest round-trip form, the robot's base frame):
//   {"frame": 3, "stamp": 0.1, "linear": [0.2,0,0], "angular": [0,0,0.1]}
//   {"frame": 0, "stamp": 0, "twist": null}          a tick without a command
//   {"frame": 0, "twist": null}                      ... in a pipeline without a clock
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "plexus/types/navigation.hpp"

namespace plexus::sinks {

// The JSON line (ending in '\n') of a command: frame, the twist's stamp, linear and angular.
// Throws plexus::Error naming the frame and the field when a value is NaN or infinite.
std::string twist_json_line(std::int64_t frame, const Twist& twist);

// The JSON line of a tick without a command: "twist": null, and the tick's stamp when the
// pipeline has a clock (no "stamp" key otherwise: a stamp is never made up, never null).
std::string no_twist_json_line(std::int64_t frame, std::optional<double> tick_stamp);

}  // namespace plexus::sinks
