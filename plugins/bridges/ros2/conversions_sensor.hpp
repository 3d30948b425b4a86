// conversions_sensor.hpp — ROS 2 sensor messages ↔ plexus port types (issue 13), pure
// functions over the C structs idlc generates from idl/ (no DDS traffic).
//
//   const auto& msg = **reader.take(timeout);                       // sensor_msgs/PointCloud2
//   try {
//     plexus::ros2::CloudWithLabels in = plexus::ros2::cloud_from_ros(msg);
//     in.cloud.frame_id = plexus::ros2::map_frame_id(frames, in.cloud.frame_id);
//   } catch (const plexus::ros2::RefusedMessage& e) { ++dropped; }  // count it, go on
//
//   plexus::ros2::OwnedPointCloud2 out = plexus::ros2::cloud_to_ros(cloud);   // frees itself
//   writer.write(*out);
//
// Refusals: a message that cannot be converted faithfully (big-endian data, a missing x/y/z
// field, data shorter than its header says, an unknown encoding, a NaN in a pose, ...) throws
// RefusedMessage, a plexus::Error whose text names the message type and what was expected.
// It is a distinct type so the source stage can count such a message as dropped and go on
// (a ROS graph may hold one bad publisher) while any other error still stops the pipeline.
// Writing a plexus value that ROS cannot carry (a negative stamp, labels of another size than
// the cloud) throws plain plexus::Error: that is a bug upstream in the pipeline, not a bad
// message from outside.
//
// Frame ids are copied verbatim both ways; map them with map_frame_id (a table the stage's
// parameter gives), so one conversion serves every robot's frame naming.
//
// RefusedMessage, the Owned<Msg> holders (OwnedPointCloud2, OwnedImage, ...), set_string,
// resize_sequence and the stamp conversion (stamp_from_ros, ros_time_from_stamp) are in
// message.hpp, shared with conversions_nav.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "message.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::ros2 {

// sensor_msgs/PointField's datatype constants (PointField.msg). They are not in the IDL: idlc
// compares identifiers case-insensitively and INT8, UINT8, ... collide with IDL 4 keywords.
namespace point_field {
inline constexpr std::uint8_t INT8 = 1;
inline constexpr std::uint8_t UINT8 = 2;
inline constexpr std::uint8_t INT16 = 3;
inline constexpr std::uint8_t UINT16 = 4;
inline constexpr std::uint8_t INT32 = 5;
inline constexpr std::uint8_t UINT32 = 6;
inline constexpr std::uint8_t FLOAT32 = 7;
inline constexpr std::uint8_t FLOAT64 = 8;
// Bytes of one element; 0 for a datatype PointField.msg does not define.
std::size_t size_of(std::uint8_t datatype);
}  // namespace point_field

// ---- frame ids -----------------------------------------------------------------------------

// Frame names from one convention to another: exact names first, then suffixes (in order,
// the first that matches), else the name unchanged. The default is ROS → plexus: map and
// odom → world, "*_optical_frame" → camera.
struct FrameMap {
  std::vector<std::pair<std::string, std::string>> exact;   // (from, to)
  std::vector<std::pair<std::string, std::string>> suffix;  // (ending, to)
};
FrameMap default_ros_to_plexus_frames();
// From a parameter's entries "from:to", where a from "*ending" matches by suffix, e.g.
// ["map:world", "odom:world", "*_optical_frame:camera"]. Throws ParamError(`param`, ...) for
// an entry without ':' or with an empty side, or a name given twice.
FrameMap parse_frame_map(const std::vector<std::string>& entries, const std::string& param);
std::string map_frame_id(const FrameMap& map, const std::string& frame_id);

// ---- sensor_msgs/PointCloud2 ↔ Cloud (+ Labels) --------------------------------------------

struct CloudWithLabels {
  Cloud cloud;
  std::optional<Labels> labels;  // when the message has a "label" field
};

// Reads x, y, z (FLOAT32 or FLOAT64, by name, at any offset, in any order; other fields
// ignored) and an integer "label" field, row by row with row_step (which may exceed
// width × point_step). Organized messages (height > 1) stay width × height with their NaNs;
// every point is kept (so labels stay aligned) and is_dense is recomputed from the points, not
// trusted. Refused: big-endian, no x/y/z, x/y/z not float, an unknown datatype, a field beyond
// point_step, row_step < width × point_step, data shorter than row_step × height, a
// non-integer or negative label.
CloudWithLabels cloud_from_ros(const sensor_msgs_msg_dds__PointCloud2_& msg);

// Packed x, y, z FLOAT32 at offsets 0, 4, 8, point_step 12 (no padding: a quarter less on the
// wire than PCL's 16 for a VGA frame; readers go by the field offsets), plus a UINT32 "label"
// at 12 (point_step 16) when `labels` is given; width × height as the cloud (organized stays
// organized), row_step = width × point_step, little endian, is_dense when every point is
// finite. Throws plexus::Error when width × height is not the cloud's size or the labels'
// count differs.
OwnedPointCloud2 cloud_to_ros(const Cloud& cloud, const Labels* labels = nullptr);

// ---- sensor_msgs/Image + CameraInfo ↔ DepthImage, ColorImage -------------------------------

// Intrinsics from K (fx = K[0], fy = K[4], cx = K[2], cy = K[5]). Refused: non-positive or
// non-finite focal lengths (an uncalibrated camera publishes K = 0), a CameraInfo size other
// than the image's. Distortion (D) is not applied: plexus's model is a pinhole, so subscribe
// to rectified images.
PinholeIntrinsics intrinsics_from_ros(const sensor_msgs_msg_dds__CameraInfo_& info,
                                      std::uint32_t image_width, std::uint32_t image_height);

// 16UC1 (millimetres, REP 118: depth_scale 1000) or 32FC1 (metres); rows copied with `step`
// (≥ width × pixel size). Refused: another encoding, is_bigendian = 1, step too small, data
// shorter than step × height.
DepthImage depth_from_ros(const sensor_msgs_msg_dds__Image_& image,
                          const sensor_msgs_msg_dds__CameraInfo_& info);
// rgb8 (swapped to BGR) or bgr8; refusals as for depth.
ColorImage color_from_ros(const sensor_msgs_msg_dds__Image_& image,
                          const sensor_msgs_msg_dds__CameraInfo_& info);

struct OwnedImageWithInfo {
  OwnedImage image;
  OwnedCameraInfo info;  // plumb_bob, D = 0, K from the intrinsics, R = I, P = [K | 0]
};
// CV_16UC1 with depth_scale 1000 → 16UC1; CV_16UC1 at another scale → 32FC1 metres (ROS's
// 16UC1 is millimetres by REP 118); CV_32FC1 → 32FC1. Throws plexus::Error for another type.
OwnedImageWithInfo depth_to_ros(const DepthImage& depth);
// bgr8 (plexus is BGR already). Throws plexus::Error unless CV_8UC3.
OwnedImageWithInfo color_to_ros(const ColorImage& color);

// ---- sensor_msgs/Imu, nav_msgs/Odometry, sensor_msgs/JointState ----------------------------

// One sample (angular velocity, linear acceleration, stamp); from = to = its stamp (the stage
// sets `from` to its previous tick when it batches). ImuSamples has no orientation or
// covariances: those are dropped. Refused: a non-finite value.
ImuSamples imu_from_ros(const sensor_msgs_msg_dds__Imu_& msg);

// One sample with pose, twist and both covariances (6 × 6, row-major in ROS, same
// x y z roll pitch yaw order); frame_id and child_frame_id from the message; from = to = the
// stamp. Refused: a non-finite value, a quaternion whose norm is not within 1e-3 of 1.
Odometry odometry_from_ros(const nav_msgs_msg_dds__Odometry_& msg);

// Names and positions. plexus::JointState has no velocities or efforts: their lengths are
// checked (0 or one per name) and their values dropped. Refused: positions not one per name,
// a duplicate or empty name, a non-finite value.
JointState joint_state_from_ros(const sensor_msgs_msg_dds__JointState_& msg);

// ---- geometry_msgs/PoseStamped ↔ Pose ------------------------------------------------------

// frame_id from the header; PoseStamped has no child frame, so `sensor_frame_id` gives it.
// Covariance zero (unknown). Refused: non-finite values, a quaternion whose norm is not within
// 1e-3 of 1 (it is normalized).
Pose pose_from_ros(const geometry_msgs_msg_dds__PoseStamped_& msg,
                   const std::string& sensor_frame_id);
// Throws plexus::Error for an invalid pose (require_valid). The covariance and the child
// frame are not carried (PoseStamped has neither).
OwnedPoseStamped pose_to_ros(const Pose& pose);

}  // namespace plexus::ros2
