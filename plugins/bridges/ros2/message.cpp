// message.cpp — the holder's helpers and the stamp conversion shared by the ROS 2 conversions.
#include "message.hpp"

#include <cmath>

namespace plexus::ros2 {

void set_string(char*& field, const std::string& value) {
  dds_free(field);
  field = dds_string_dup(value.c_str());
  if (!field) throw Error("ros2: out of memory for a string");
}

std::string get_string(const char* field) { return field ? std::string(field) : std::string(); }

double seconds_from_ros(const RosTime& time, const std::string& where) {
  if (time.nanosec >= 1000000000u)
    throw RefusedMessage(where + ": nanosec " + std::to_string(time.nanosec) +
                         " is not below 1e9 (builtin_interfaces/Time)");
  // One rounding only: nanosec / 1e9 is correctly rounded, then the sum (nanosec * 1e-9 would
  // round twice, 1e-9 having no exact double).
  return static_cast<double>(time.sec) + static_cast<double>(time.nanosec) / 1e9;
}

RosTime ros_time_from_seconds(double seconds, const std::string& where) {
  constexpr double kEnd = static_cast<double>(std::numeric_limits<std::int32_t>::max()) + 1.0;
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds >= kEnd)
    throw Error("ros2: " + where + " " + std::to_string(seconds) +
                " s cannot be a builtin_interfaces/Time (int32 sec, 0 .. 2^31 s)");
  double whole = std::floor(seconds);
  // seconds - whole is exact (both are doubles of the same binade or the fraction is smaller).
  auto nanosec = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  if (nanosec >= 1000000000) {
    whole += 1.0;
    nanosec -= 1000000000;
  }
  if (whole >= kEnd)
    throw Error("ros2: " + where + " " + std::to_string(seconds) +
                " s rounds to 2^31 s, past builtin_interfaces/Time's int32 sec");
  RosTime time;
  time.sec = static_cast<std::int32_t>(whole);
  time.nanosec = static_cast<std::uint32_t>(nanosec);
  return time;
}

double RosTimeMemory::remember(const RosTime& time) {
  const double seconds = seconds_from_ros(time);
  if (capacity_ == 0) return seconds;
  if (recent_.size() == capacity_) recent_.erase(recent_.begin());
  recent_.emplace_back(seconds, time);
  return seconds;
}

RosTime RosTimeMemory::to_ros(double seconds) const {
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it)
    if (it->first == seconds) return it->second;
  return ros_time_from_seconds(seconds);
}

}  // namespace plexus::ros2
