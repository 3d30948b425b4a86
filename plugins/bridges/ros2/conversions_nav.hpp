// conversions_nav.hpp — plexus's navigation, obstacle and pose types as ROS 2 Humble messages
// (issue 13): Obstacles -> visualization_msgs/MarkerArray, OccupancyGrid <-> nav_msgs/OccupancyGrid,
// Path <-> nav_msgs/Path, Twist <-> geometry_msgs/Twist (/cmd_vel), Pose <-> /tf
// (tf2_msgs/TFMessage), geometry_msgs/PoseWithCovarianceStamped <-> Pose, Goal <->
// geometry_msgs/PoseStamped (RViz's "2D Goal Pose", Nav2's /goal_pose).
//
//   plexus::ros2::MarkerTracker tracker;                      // one per published topic
//   auto markers = tracker.update(obstacles);                 // ADD + DELETE for the vanished
//   writer.write(*markers);
//   plexus::ros2::Owned<nav_msgs_msg_dds__OccupancyGrid_> map = plexus::ros2::to_ros(grid);
//   plexus::OccupancyGrid back = plexus::ros2::from_ros(*map);
//
// Pure functions, no DDS traffic. A message built here is an Owned<Msg> (message.hpp, shared
// with conversions_sensor.hpp): its strings and sequence buffers are dds_alloc'ed and freed by
// dds_sample_free(DDS_FREE_CONTENTS) when the holder dies, as the descriptors idlc generated
// say. Stamps go through message.hpp's stamp_from_ros / ros_time_from_stamp. Frame ids
// pass unchanged (the ROS <-> plexus frame-id mapping is the stages' job). Bad input — a NaN, a
// zero quaternion, grid data of the wrong length — is a plexus::Error naming the message and the field; a bad stamp in a received
// message is a RefusedMessage (nanosec >= 1e9), and a stamp ROS cannot carry (negative, NaN,
// >= 2^31 s) a plexus::Error, both naming the message and header.stamp.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "message.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::ros2 {

// ---- Obstacles -> MarkerArray ----------------------------------------------------------------

struct MarkerColor {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

// How obstacles look in RViz. Real obstacles (confirmed by the tracker, seed 000 IV-F) are an
// opaque-ish red, phantoms (not yet confirmed) a translucent amber: a phantom is a candidate,
// drawn so it does not hide what is behind it.
struct MarkerStyle {
  std::string ns = "plexus_obstacles";
  MarkerColor real{0.9f, 0.1f, 0.1f, 0.8f};
  MarkerColor phantom{1.0f, 0.75f, 0.0f, 0.35f};
};

// Marker ids: obstacle `id` owns the block [ (id mod kObstacleIdModulus) * kMarkersPerObstacle,
// + kMarkersPerObstacle ): point-SSV k is slot k (k < kMaxPointSsvs), line-SSV j is the three
// slots kMaxPointSsvs + 3j + {0 cylinder, 1 sphere at p1, 2 sphere at p2} (j < kMaxLineSsvs).
// The modulus keeps ids in int32; two live obstacles collide only if their ids differ by a
// multiple of 2^21 (the tracker numbers obstacles consecutively, so they do not).
inline constexpr int kMaxPointSsvs = 256;
inline constexpr int kMaxLineSsvs = 256;
inline constexpr std::int32_t kMarkersPerObstacle = 1024;
inline constexpr std::int64_t kObstacleIdModulus = std::int64_t{1} << 21;
static_assert(kMaxPointSsvs + 3 * kMaxLineSsvs <= kMarkersPerObstacle, "marker slots overlap");
std::int32_t marker_id(std::int64_t obstacle_id, int slot);

// Turns successive Obstacles into MarkerArrays for one topic: every SSV an ADD marker (lifetime
// 0: it stays until replaced or deleted), then a DELETE for every marker id the previous call
// sent and this one does not (an obstacle died, or lost an SSV). Each id is deleted once.
class MarkerTracker {
 public:
  explicit MarkerTracker(MarkerStyle style = {});
  // Throws plexus::Error for a non-finite centre, end point or radius, a negative radius, or
  // more SSVs than the id layout holds, naming the obstacle and the field; the remembered ids
  // are then unchanged.
  Owned<visualization_msgs_msg_dds__MarkerArray_> update(const Obstacles& obstacles);
  const std::set<std::int32_t>& live_ids() const { return live_ids_; }

 private:
  MarkerStyle style_;
  std::set<std::int32_t> live_ids_;
};

// ---- OccupancyGrid <-> nav_msgs/OccupancyGrid --------------------------------------------------
// info.origin is (origin_x, origin_y, 0) with no rotation; info.map_load_time is the grid's
// stamp. `cost` (the inflated costmap) has no field in nav_msgs/OccupancyGrid and is not sent;
// a grid read from ROS has an empty `cost`. info.resolution is float32: a resolution comes back
// as the nearest float (0.05 -> 0.0500000007).
Owned<nav_msgs_msg_dds__OccupancyGrid_> to_ros(const OccupancyGrid& grid);
// Throws plexus::Error for data.length != width * height, a cell outside -1..100, a resolution
// that is not positive and finite, a zero or non-finite origin quaternion, or a rotated origin
// (plexus grids are axis-aligned). origin.position.z is dropped.
OccupancyGrid from_ros(const nav_msgs_msg_dds__OccupancyGrid_& msg);

// ---- Path <-> nav_msgs/Path --------------------------------------------------------------------
// Each pose is a PoseStamped with the path's header, position (x, y, 0) and the yaw as a
// rotation about z. Path.cost has no field and is not sent; a path read back has cost 0 and the
// length summed over its poses' (x, y).
Owned<nav_msgs_msg_dds__Path_> to_ros(const Path& path);
// Throws plexus::Error for a non-finite value, a zero quaternion, or a pose whose frame_id is
// set and differs from the path's. z, roll and pitch are dropped (a planar path).
Path from_ros(const nav_msgs_msg_dds__Path_& msg);

// ---- Twist <-> geometry_msgs/Twist (/cmd_vel) --------------------------------------------------
// geometry_msgs/Twist has no header: the frame and stamp are not sent, and from_ros takes them.
Owned<geometry_msgs_msg_dds__Twist_> to_ros(const Twist& twist);
Twist from_ros(const geometry_msgs_msg_dds__Twist_& msg, const std::string& frame_id = "base",
               Stamp stamp = {});

// ---- Pose <-> /tf ------------------------------------------------------------------------------
// header.frame_id = pose.frame_id (the parent), child_frame_id = pose.sensor_frame_id; the
// covariance is not sent (tf has none). Throws for an empty child frame (tf cannot hold it), a
// NaN, or a rotation that is not orthonormal.
Owned<geometry_msgs_msg_dds__TransformStamped_> to_transform(const Pose& pose);
Pose from_ros(const geometry_msgs_msg_dds__TransformStamped_& msg);
Owned<tf2_msgs_msg_dds__TFMessage_> to_tf_message(const std::vector<Pose>& poses);
// The pose of `child` in `parent` from one /tf message: the transform parent -> child, else the
// inverse of a transform child -> parent; of several matches the latest stamp (the first among
// equal stamps). Chains (parent -> a -> child) are not composed. Frame ids compare exactly.
std::optional<Pose> find_transform(const tf2_msgs_msg_dds__TFMessage_& msg,
                                   const std::string& parent, const std::string& child);
// Every transform of one /tf message that gives `child` in `parent` (parent -> child, or the
// inverse of child -> parent), in message order, each stamped with its header's exact Time (the
// source stage pairs a tf pose with its trigger by it). find_transform is the latest of these.
std::vector<Pose> transforms_between(const tf2_msgs_msg_dds__TFMessage_& msg,
                                     const std::string& parent, const std::string& child);

// ---- PoseWithCovarianceStamped <-> Pose --------------------------------------------------------
// The 6x6 covariance is row-major over (x, y, z, rotation about X, Y, Z) in ROS and over
// (x, y, z, roll, pitch, yaw) in plexus (pose.hpp): the same order, copied as is. The message
// has no child frame: from_ros takes it.
Owned<geometry_msgs_msg_dds__PoseWithCovarianceStamped_> to_pose_with_covariance(const Pose& pose);
Pose from_ros(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& msg,
              const std::string& sensor_frame_id = {});

// ---- Goal <-> geometry_msgs/PoseStamped --------------------------------------------------------
// A Goal is sent as its pose (position (x, y, 0), yaw about z), as RViz's "2D Goal Pose" tool and
// Nav2's /goal_pose carry it; tolerance, index, count and all_reached have no field and are not
// sent. A Goal read from ROS has the default tolerance and is waypoint 0 of 1.
Owned<geometry_msgs_msg_dds__PoseStamped_> to_goal_pose(const Goal& goal);
Goal goal_from_ros(const geometry_msgs_msg_dds__PoseStamped_& msg);

}  // namespace plexus::ros2
