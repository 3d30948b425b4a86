// message.cpp — the holder's helpers and the stamp conversion shared by the ROS 2 conversions.
#include "message.hpp"

#include <cstdint>
#include <limits>

namespace plexus::ros2 {

void set_string(char*& field, const std::string& value) {
  dds_free(field);
  field = dds_string_dup(value.c_str());
  if (!field) throw Error("ros2: out of memory for a string");
}

std::string get_string(const char* field) { return field ? std::string(field) : std::string(); }

Stamp stamp_from_ros(const RosTime& time, const std::string& where) {
  if (time.nanosec >= 1000000000u)
    throw RefusedMessage(where + ": nanosec " + std::to_string(time.nanosec) +
                         " is not below 1e9 (builtin_interfaces/Time)");
  return Stamp::from_nanoseconds(static_cast<std::int64_t>(time.sec) * Stamp::kPerSecond +
                                 static_cast<std::int64_t>(time.nanosec));
}

RosTime ros_time_from_stamp(Stamp stamp, const std::string& where) {
  constexpr std::int64_t kEnd =
      (static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max()) + 1) * Stamp::kPerSecond;
  if (stamp.nanoseconds() < 0 || stamp.nanoseconds() >= kEnd)
    throw Error("ros2: " + where + " " + std::to_string(stamp.seconds()) +
                " s cannot be a builtin_interfaces/Time (int32 sec, 0 .. 2^31 s)");
  RosTime time;
  time.sec = static_cast<std::int32_t>(stamp.nanoseconds() / Stamp::kPerSecond);
  time.nanosec = static_cast<std::uint32_t>(stamp.nanoseconds() % Stamp::kPerSecond);
  return time;
}

}  // namespace plexus::ros2
