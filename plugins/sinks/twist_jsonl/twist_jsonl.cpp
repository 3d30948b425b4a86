// twist_jsonl.cpp — the JSON lines of twist_jsonl, built with obstacle_jsonl's JsonLineBuilder.
#include "twist_jsonl.hpp"

#include "obstacle_jsonl.hpp"

namespace plexus::sinks {

std::string twist_json_line(std::int64_t frame, const Twist& twist) {
  JsonLineBuilder b("twist_jsonl", frame);
  b.raw("{\"frame\": ");
  b.integer(frame);
  b.raw(", \"stamp\": ");
  b.number(twist.stamp, "the stamp");
  b.raw(", \"linear\": ");
  b.vector(twist.linear, "linear");
  b.raw(", \"angular\": ");
  b.vector(twist.angular, "angular");
  b.raw("}\n");
  return b.take();
}

std::string no_twist_json_line(std::int64_t frame, std::optional<double> tick_stamp) {
  JsonLineBuilder b("twist_jsonl", frame);
  b.raw("{\"frame\": ");
  b.integer(frame);
  if (tick_stamp) {
    b.raw(", \"stamp\": ");
    b.number(*tick_stamp, "the tick's stamp");
  }
  b.raw(", \"twist\": null}\n");
  return b.take();
}

}  // namespace plexus::sinks
