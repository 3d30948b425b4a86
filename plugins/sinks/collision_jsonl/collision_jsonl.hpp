// collision_jsonl.hpp — the arms' collision points as JSON Lines (seed 001, 3.5 and 4.2), one
// line per frame, written whole with obstacle_jsonl's JsonlFile.
//
//   plexus::sinks::JsonlFile file("out/baxter/collisions.jsonl");
//   file.append(plexus::sinks::collisions_json_line(ctx.frame(), collisions));
//
// A line looks like (one line in the file; numbers in shortest round-trip form, sensor frame):
//   {"frame": 3, "stamp": 0.1, "arms": {"left": {"distance": 0.12, "sphere": 14,
//    "p_cr": [x,y,z], "p_co": [x,y,z], "p_co_filtered": [x,y,z], "velocity": [vx,vy,vz]},
//    "right": null}}
#pragma once

#include <cstdint>
#include <string>

#include "plexus/types/robot.hpp"

namespace plexus::sinks {

// The JSON line (ending in '\n') for one frame: one key per arm, in the order of
// collisions.arms, null when the arm has no obstacle. Throws plexus::Error naming the frame,
// the arm and the field when a value is NaN or infinite, or when two arms share a name.
std::string collisions_json_line(std::int64_t frame, const CollisionPoints& collisions);

}  // namespace plexus::sinks
