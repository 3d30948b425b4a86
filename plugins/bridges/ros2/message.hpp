// message.hpp — what every ROS 2 conversion shares (issue 13): the holder that owns an
// idlc-generated C message, the builders of its strings and sequences, the stamp conversion
// between builtin_interfaces/Time and plexus::Stamp, and RefusedMessage.
//
//   plexus::ros2::Owned<nav_msgs_msg_dds__Path_> path;        // zeroed, frees itself
//   plexus::ros2::set_string(path->header.frame_id, "map");
//   plexus::ros2::resize_sequence(path->poses, 3);            // zeroed elements, owned
//   path->header.stamp = plexus::ros2::ros_time_from_stamp(12.25);
//
// conversions_sensor.hpp and conversions_nav.hpp both build on this header, so a stage may
// include both (conversions_both_test.cpp checks that they coexist).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <dds/dds.h>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "geometry_msgs/msg/TransformStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "plexus/error.hpp"
#include "plexus/stamp.hpp"
#include "sensor_msgs/msg/CameraInfo.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace plexus::ros2 {

// A ROS message that cannot be converted (a bad message from outside, not a bug in the
// pipeline); the source stage counts it as dropped and goes on.
class RefusedMessage : public Error {
 public:
  using Error::Error;
};

// ---- the holder ------------------------------------------------------------------------------

// The idlc descriptor of each message type held in an Owned<Msg>: one registration per type
// the conversions build or the tests construct.
template <class Msg>
struct MessageDescriptor;
#define PLEXUS_ROS2_MESSAGE_DESCRIPTOR(Msg)                           \
  template <>                                                         \
  struct MessageDescriptor<Msg> {                                     \
    static const dds_topic_descriptor_t& get() { return Msg##_desc; } \
  };
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(sensor_msgs_msg_dds__PointCloud2_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(sensor_msgs_msg_dds__Image_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(sensor_msgs_msg_dds__CameraInfo_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(sensor_msgs_msg_dds__Imu_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(sensor_msgs_msg_dds__JointState_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(nav_msgs_msg_dds__Odometry_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(nav_msgs_msg_dds__OccupancyGrid_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(nav_msgs_msg_dds__Path_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(geometry_msgs_msg_dds__PoseStamped_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(geometry_msgs_msg_dds__PoseWithCovarianceStamped_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(geometry_msgs_msg_dds__TransformStamped_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(geometry_msgs_msg_dds__Twist_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(tf2_msgs_msg_dds__TFMessage_)
PLEXUS_ROS2_MESSAGE_DESCRIPTOR(visualization_msgs_msg_dds__MarkerArray_)
#undef PLEXUS_ROS2_MESSAGE_DESCRIPTOR

// A generated C message that owns its strings and sequence buffers: allocated with dds_alloc /
// dds_string_dup (every sequence with _release = true), freed by
// dds_sample_free(DDS_FREE_CONTENTS) through the type's descriptor, as Cyclone frees its own
// samples (the generated <Type>_free macro is that call). Starts zeroed. Move only; a move
// assignment frees what the target held.
template <class Msg>
class Owned {
 public:
  Owned() { std::memset(&msg_, 0, sizeof msg_); }
  ~Owned() { free_contents(); }
  Owned(Owned&& other) noexcept {
    std::memcpy(&msg_, &other.msg_, sizeof msg_);
    std::memset(&other.msg_, 0, sizeof other.msg_);
  }
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      free_contents();
      std::memcpy(&msg_, &other.msg_, sizeof msg_);
      std::memset(&other.msg_, 0, sizeof other.msg_);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;

  Msg& operator*() { return msg_; }
  const Msg& operator*() const { return msg_; }
  Msg* operator->() { return &msg_; }
  const Msg* operator->() const { return &msg_; }

 private:
  void free_contents() { dds_sample_free(&msg_, &MessageDescriptor<Msg>::get(), DDS_FREE_CONTENTS); }

  Msg msg_;
};

// Short names for the sensor holders, which the sensor conversions and their tests spell often.
using OwnedPointCloud2 = Owned<sensor_msgs_msg_dds__PointCloud2_>;
using OwnedImage = Owned<sensor_msgs_msg_dds__Image_>;
using OwnedCameraInfo = Owned<sensor_msgs_msg_dds__CameraInfo_>;
using OwnedImu = Owned<sensor_msgs_msg_dds__Imu_>;
using OwnedJointState = Owned<sensor_msgs_msg_dds__JointState_>;
using OwnedOdometry = Owned<nav_msgs_msg_dds__Odometry_>;
using OwnedPoseStamped = Owned<geometry_msgs_msg_dds__PoseStamped_>;

// ---- strings and sequences -------------------------------------------------------------------

// Replaces an owned C string (frees the old one) with a dds_string_dup of `value`. Throws
// plexus::Error when out of memory.
void set_string(char*& field, const std::string& value);
// A message's C string as a std::string; NULL (a zeroed field) reads as "".
std::string get_string(const char* field);

// Resizes a message's sequence to `length` zeroed elements owned by the message (_release
// set), freeing what it owned before. Throws plexus::Error for a length beyond a sequence's
// uint32 or when out of memory.
template <class Seq>
void resize_sequence(Seq& seq, std::size_t length) {
  if (length > std::numeric_limits<std::uint32_t>::max())
    throw Error("ros2: a sequence of " + std::to_string(length) +
                " elements exceeds the 2^32 - 1 a ROS sequence holds");
  if (seq._release) dds_free(seq._buffer);
  seq._buffer = nullptr;
  seq._length = seq._maximum = 0;
  seq._release = true;
  if (length == 0) return;
  const std::size_t bytes = sizeof(*seq._buffer) * length;
  seq._buffer = static_cast<decltype(seq._buffer)>(dds_alloc(bytes));
  if (!seq._buffer) throw Error("ros2: out of memory for a " + std::to_string(bytes) + "-byte sequence");
  std::memset(seq._buffer, 0, bytes);
  seq._length = seq._maximum = static_cast<std::uint32_t>(length);
}

// ---- stamps ----------------------------------------------------------------------------------
//
// plexus keeps stamps as whole nanoseconds (plexus::Stamp), so a ROS Time (int32 sec + uint32
// nanosec) converts both ways exactly: ROS → plexus → ROS and plexus → ROS → plexus return the
// same nanoseconds, in one process or across two.
using RosTime = builtin_interfaces_msg_dds__Time_;

// Throws RefusedMessage for nanosec ≥ 1e9 (not a normalized Time), its text starting with
// `where` (the message and field, e.g. "nav_msgs/Path header.stamp").
Stamp stamp_from_ros(const RosTime& time, const std::string& where = "builtin_interfaces/Time");
// Throws plexus::Error naming `where` for a negative stamp or one ≥ 2^31 s: a stamp ROS cannot
// carry is a bug upstream, not a bad message.
RosTime ros_time_from_stamp(Stamp stamp, const std::string& where = "stamp");

}  // namespace plexus::ros2
