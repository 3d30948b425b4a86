// collision_jsonl.cpp — one JSON line per frame of CollisionPoints.
#include "collision_jsonl.hpp"

#include <set>

#include "obstacle_jsonl.hpp"
#include "plexus/error.hpp"

namespace plexus::sinks {

std::string collisions_json_line(std::int64_t frame, const CollisionPoints& collisions) {
  JsonLineBuilder b("collision_jsonl", frame);
  b.raw("{\"frame\": ");
  b.integer(frame);
  b.raw(", \"stamp\": ");
  b.number(collisions.stamp, "the stamp");
  b.raw(", \"arms\": {");
  std::set<std::string> seen;
  for (std::size_t a = 0; a < collisions.arms.size(); ++a) {
    const ArmCollision& arm = collisions.arms[a];
    if (!seen.insert(arm.chain).second)
      throw Error("collision_jsonl: frame " + std::to_string(frame) + " has two arms called '" +
                  arm.chain + "'");
    for (const char c : arm.chain)
      if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20)
        throw Error("collision_jsonl: arm name '" + arm.chain + "' needs JSON escaping");
    if (a > 0) b.raw(", ");
    b.raw("\"");
    b.raw(arm.chain);
    b.raw("\": ");
    if (!arm.nearest) {
      b.raw("null");
      continue;
    }
    const CollisionPoint& cp = *arm.nearest;
    const std::string who = "arm '" + arm.chain + "': ";
    b.raw("{\"distance\": ");
    b.number(cp.distance, who + "distance");
    b.raw(", \"sphere\": ");
    b.integer(cp.sphere);
    b.raw(", \"p_cr\": ");
    b.vector(cp.p_cr, who + "p_cr");
    b.raw(", \"p_co\": ");
    b.vector(cp.p_co, who + "p_co");
    b.raw(", \"p_co_filtered\": ");
    b.vector(cp.p_co_filtered, who + "p_co_filtered");
    b.raw(", \"velocity\": ");
    b.vector(cp.velocity, who + "velocity");
    b.raw("}");
  }
  b.raw("}}\n");
  return b.take();
}

}  // namespace plexus::sinks
