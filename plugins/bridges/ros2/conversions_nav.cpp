// conversions_nav.cpp — see conversions_nav.hpp (issue 13).
#include "conversions_nav.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "plexus/error.hpp"

namespace plexus::ros2 {
namespace {

using HeaderMsg = std_msgs_msg_dds__Header_;
using PoseMsg = geometry_msgs_msg_dds__Pose_;
using QuaternionMsg = geometry_msgs_msg_dds__Quaternion_;
using MarkerMsg = visualization_msgs_msg_dds__Marker_;

[[noreturn]] void fail(const std::string& message, const std::string& field,
                       const std::string& what) {
  throw Error("ros2: " + message + " " + field + ": " + what);
}

void require_finite(double value, const std::string& message, const std::string& field) {
  if (!std::isfinite(value)) {
    std::ostringstream what;
    what << "expected a finite number, got " << value;
    fail(message, field, what.str());
  }
}

void require_finite(const Eigen::Vector3d& v, const std::string& message,
                    const std::string& field) {
  for (int i = 0; i < 3; ++i) require_finite(v[i], message, field + "xyz"[i]);
}

void fill_header(HeaderMsg& header, const std::string& frame_id, Stamp stamp,
                 const std::string& message) {
  header.stamp = ros_time_from_stamp(stamp, message + " header.stamp");
  set_string(header.frame_id, frame_id);
}

void read_header(const HeaderMsg& header, std::string& frame_id, Stamp& stamp,
                 const std::string& message) {
  frame_id = get_string(header.frame_id);
  stamp = stamp_from_ros(header.stamp, message + " header.stamp");
}

QuaternionMsg quaternion_msg(const Eigen::Quaterniond& q) {
  return QuaternionMsg{q.x(), q.y(), q.z(), q.w()};
}

// A unit quaternion from a message's; a zero or non-finite one is an error naming the field.
Eigen::Quaterniond quaternion_from(const QuaternionMsg& q, const std::string& message,
                                   const std::string& field) {
  require_finite(q.x, message, field + ".x");
  require_finite(q.y, message, field + ".y");
  require_finite(q.z, message, field + ".z");
  require_finite(q.w, message, field + ".w");
  const Eigen::Quaterniond quaternion(q.w, q.x, q.y, q.z);
  const double norm = quaternion.norm();
  if (!(norm > 1e-9)) fail(message, field, "a quaternion of zero norm is not a rotation");
  return quaternion.normalized();
}

Eigen::Quaterniond yaw_quaternion(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

// The heading of the rotated x axis (as planar_pose_of): roll and pitch are dropped.
double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

PoseMsg planar_pose_msg(const PlanarPose& p, const std::string& message,
                        const std::string& field) {
  require_finite(p.x, message, field + ".x");
  require_finite(p.y, message, field + ".y");
  require_finite(p.yaw, message, field + ".yaw");
  PoseMsg pose{};
  pose.position = {p.x, p.y, 0.0};
  pose.orientation = quaternion_msg(yaw_quaternion(p.yaw));
  return pose;
}

PlanarPose planar_pose_from(const PoseMsg& pose, const std::string& message,
                            const std::string& field) {
  require_finite(pose.position.x, message, field + ".position.x");
  require_finite(pose.position.y, message, field + ".position.y");
  const Eigen::Quaterniond q = quaternion_from(pose.orientation, message, field + ".orientation");
  return {pose.position.x, pose.position.y, yaw_of(q)};
}

PoseMsg pose_msg(const Eigen::Isometry3d& iso) {
  PoseMsg pose{};
  pose.position = {iso.translation().x(), iso.translation().y(), iso.translation().z()};
  pose.orientation = quaternion_msg(Eigen::Quaterniond(iso.rotation()));
  return pose;
}

Eigen::Isometry3d isometry_from(const Eigen::Vector3d& translation, const QuaternionMsg& q,
                                const std::string& message, const std::string& translation_field,
                                const std::string& rotation_field) {
  require_finite(translation, message, translation_field + ".");
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = quaternion_from(q, message, rotation_field).toRotationMatrix();
  iso.translation() = translation;
  return iso;
}

// A zero Marker with every string allocated (empty: Cyclone's serializer must not meet a NULL
// string), identity orientation, lifetime 0.
void init_marker(MarkerMsg& m, const Obstacles& obstacles, const std::string& ns,
                 std::int32_t id, std::int32_t action) {
  std::memset(&m, 0, sizeof m);
  fill_header(m.header, obstacles.frame_id, obstacles.stamp, "visualization_msgs/MarkerArray");
  set_string(m.ns, ns);
  m.id = id;
  m.action = action;
  m.pose.orientation.w = 1.0;
  set_string(m.texture_resource, "");
  set_string(m.texture.header.frame_id, "");
  set_string(m.texture.format, "");
  set_string(m.text, "");
  set_string(m.mesh_resource, "");
  set_string(m.mesh_file.filename, "");
}

void set_color(MarkerMsg& m, const MarkerColor& c) { m.color = {c.r, c.g, c.b, c.a}; }

void set_sphere(MarkerMsg& m, const Eigen::Vector3d& centre, double radius) {
  m.type = visualization_msgs_msg_dds__Marker_Constants_SPHERE;
  m.pose.position = {centre.x(), centre.y(), centre.z()};
  m.scale = {2.0 * radius, 2.0 * radius, 2.0 * radius};
}

// RViz warns about a zero scale; a line-SSV whose ends coincide is drawn by its end spheres.
constexpr double kMinCylinderLength = 1e-4;

void set_cylinder(MarkerMsg& m, const LineSsv& line) {
  m.type = visualization_msgs_msg_dds__Marker_Constants_CYLINDER;
  const Eigen::Vector3d mid = 0.5 * (line.p1 + line.p2);
  const Eigen::Vector3d axis = line.p2 - line.p1;
  const double length = axis.norm();
  m.pose.position = {mid.x(), mid.y(), mid.z()};
  // RViz's cylinder is along its local z: rotate z onto the segment.
  const Eigen::Quaterniond q = length > 0.0
                                   ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis)
                                   : Eigen::Quaterniond::Identity();
  m.pose.orientation = quaternion_msg(q.normalized());
  m.scale = {2.0 * line.radius, 2.0 * line.radius, std::max(length, kMinCylinderLength)};
}

void check_radius(double radius, const std::string& field) {
  require_finite(radius, "visualization_msgs/MarkerArray", field);
  if (radius < 0.0)
    fail("visualization_msgs/MarkerArray", field, "expected a radius >= 0");
}

}  // namespace

// ---- MarkerArray -------------------------------------------------------------------------------

std::int32_t marker_id(std::int64_t obstacle_id, int slot) {
  std::int64_t block = obstacle_id % kObstacleIdModulus;
  if (block < 0) block += kObstacleIdModulus;
  return static_cast<std::int32_t>(block * kMarkersPerObstacle + slot);
}

MarkerTracker::MarkerTracker(MarkerStyle style) : style_(std::move(style)) {}

Owned<visualization_msgs_msg_dds__MarkerArray_> MarkerTracker::update(const Obstacles& obstacles) {
  const std::string message = "visualization_msgs/MarkerArray";
  // Validate everything first so that a throw leaves live_ids_ as it was.
  std::size_t adds = 0;
  for (const Obstacle& o : obstacles.objects) {
    const std::string who = "obstacle " + std::to_string(o.id);
    if (o.point_ssvs.size() > static_cast<std::size_t>(kMaxPointSsvs) ||
        o.line_ssvs.size() > static_cast<std::size_t>(kMaxLineSsvs))
      fail(message, who, "has " + std::to_string(o.point_ssvs.size()) + " point-SSVs and " +
                             std::to_string(o.line_ssvs.size()) + " line-SSVs; marker ids hold " +
                             std::to_string(kMaxPointSsvs) + " of each");
    for (std::size_t k = 0; k < o.point_ssvs.size(); ++k) {
      const std::string field = who + " point_ssvs[" + std::to_string(k) + "]";
      require_finite(o.point_ssvs[k].center, message, field + ".center.");
      check_radius(o.point_ssvs[k].radius, field + ".radius");
    }
    for (std::size_t j = 0; j < o.line_ssvs.size(); ++j) {
      const std::string field = who + " line_ssvs[" + std::to_string(j) + "]";
      require_finite(o.line_ssvs[j].p1, message, field + ".p1.");
      require_finite(o.line_ssvs[j].p2, message, field + ".p2.");
      check_radius(o.line_ssvs[j].radius, field + ".radius");
    }
    adds += o.point_ssvs.size() + 3 * o.line_ssvs.size();
  }
  ros_time_from_stamp(obstacles.stamp, message + " header.stamp");

  std::set<std::int32_t> ids;
  for (const Obstacle& o : obstacles.objects) {
    for (std::size_t k = 0; k < o.point_ssvs.size(); ++k)
      ids.insert(marker_id(o.id, static_cast<int>(k)));
    for (std::size_t j = 0; j < o.line_ssvs.size(); ++j)
      for (int part = 0; part < 3; ++part)
        ids.insert(marker_id(o.id, kMaxPointSsvs + 3 * static_cast<int>(j) + part));
  }
  if (ids.size() != adds)
    fail(message, "objects", "two obstacles map to the same marker ids (duplicate obstacle ids, "
                             "or ids equal modulo 2^21)");
  std::vector<std::int32_t> deletes;
  for (std::int32_t id : live_ids_)
    if (!ids.count(id)) deletes.push_back(id);

  Owned<visualization_msgs_msg_dds__MarkerArray_> out;
  resize_sequence(out->markers, adds + deletes.size());
  MarkerMsg* m = out->markers._buffer;
  for (const Obstacle& o : obstacles.objects) {
    const MarkerColor& color = o.state == ObstacleState::real ? style_.real : style_.phantom;
    for (std::size_t k = 0; k < o.point_ssvs.size(); ++k, ++m) {
      init_marker(*m, obstacles, style_.ns, marker_id(o.id, static_cast<int>(k)),
                  visualization_msgs_msg_dds__Marker_Constants_ADD);
      set_sphere(*m, o.point_ssvs[k].center, o.point_ssvs[k].radius);
      set_color(*m, color);
    }
    for (std::size_t j = 0; j < o.line_ssvs.size(); ++j) {
      const LineSsv& line = o.line_ssvs[j];
      const int first = kMaxPointSsvs + 3 * static_cast<int>(j);
      init_marker(*m, obstacles, style_.ns, marker_id(o.id, first),
                  visualization_msgs_msg_dds__Marker_Constants_ADD);
      set_cylinder(*m, line);
      set_color(*m, color);
      ++m;
      init_marker(*m, obstacles, style_.ns, marker_id(o.id, first + 1),
                  visualization_msgs_msg_dds__Marker_Constants_ADD);
      set_sphere(*m, line.p1, line.radius);
      set_color(*m, color);
      ++m;
      init_marker(*m, obstacles, style_.ns, marker_id(o.id, first + 2),
                  visualization_msgs_msg_dds__Marker_Constants_ADD);
      set_sphere(*m, line.p2, line.radius);
      set_color(*m, color);
      ++m;
    }
  }
  for (std::int32_t id : deletes) {
    init_marker(*m, obstacles, style_.ns, id, visualization_msgs_msg_dds__Marker_Constants_DELETE);
    ++m;
  }
  live_ids_ = std::move(ids);
  return out;
}

// ---- OccupancyGrid -----------------------------------------------------------------------------

Owned<nav_msgs_msg_dds__OccupancyGrid_> to_ros(const OccupancyGrid& grid) {
  const std::string message = "nav_msgs/OccupancyGrid (from plexus OccupancyGrid)";
  if (grid.width < 0 || grid.height < 0)
    fail(message, "info.width/height", "expected sizes >= 0, got " + std::to_string(grid.width) +
                                           " x " + std::to_string(grid.height));
  const std::size_t cells = static_cast<std::size_t>(grid.width) * grid.height;
  if (grid.cells.size() != cells)
    fail(message, "data", "expected width x height = " + std::to_string(cells) +
                              " cells, the grid has " + std::to_string(grid.cells.size()));
  require_finite(grid.resolution, message, "info.resolution");
  if (!(grid.resolution > 0.0)) fail(message, "info.resolution", "expected > 0");
  require_finite(grid.origin_x, message, "info.origin.position.x");
  require_finite(grid.origin_y, message, "info.origin.position.y");
  for (std::size_t i = 0; i < cells; ++i)
    if (grid.cells[i] < -1 || grid.cells[i] > 100)
      fail(message, "data[" + std::to_string(i) + "]",
           "expected -1 (unknown) or 0..100, got " + std::to_string(grid.cells[i]));

  Owned<nav_msgs_msg_dds__OccupancyGrid_> out;
  fill_header(out->header, grid.frame_id, grid.stamp, message);
  out->info.map_load_time = out->header.stamp;
  out->info.resolution = static_cast<float>(grid.resolution);
  out->info.width = static_cast<std::uint32_t>(grid.width);
  out->info.height = static_cast<std::uint32_t>(grid.height);
  out->info.origin.position = {grid.origin_x, grid.origin_y, 0.0};
  out->info.origin.orientation.w = 1.0;
  resize_sequence(out->data, cells);
  if (cells) std::memcpy(out->data._buffer, grid.cells.data(), cells);
  return out;
}

OccupancyGrid from_ros(const nav_msgs_msg_dds__OccupancyGrid_& msg) {
  const std::string message = "nav_msgs/OccupancyGrid";
  constexpr std::uint32_t kIntMax = static_cast<std::uint32_t>(std::numeric_limits<int>::max());
  if (msg.info.width > kIntMax || msg.info.height > kIntMax)
    fail(message, "info.width/height", "too large for a plexus grid");
  const std::uint64_t cells = std::uint64_t{msg.info.width} * msg.info.height;
  if (msg.data._length != cells)
    fail(message, "data", "length " + std::to_string(msg.data._length) +
                              " != info.width x info.height = " + std::to_string(msg.info.width) +
                              " x " + std::to_string(msg.info.height));
  if (cells > 0 && msg.data._buffer == nullptr) fail(message, "data", "no buffer");
  require_finite(msg.info.resolution, message, "info.resolution");
  if (!(msg.info.resolution > 0.0f)) fail(message, "info.resolution", "expected > 0");
  require_finite(msg.info.origin.position.x, message, "info.origin.position.x");
  require_finite(msg.info.origin.position.y, message, "info.origin.position.y");
  const Eigen::Quaterniond q =
      quaternion_from(msg.info.origin.orientation, message, "info.origin.orientation");
  if (q.angularDistance(Eigen::Quaterniond::Identity()) > 1e-6)
    fail(message, "info.origin.orientation",
         "a rotated grid (by " + std::to_string(q.angularDistance(Eigen::Quaterniond::Identity())) +
             " rad) has no plexus OccupancyGrid, whose cells are axis-aligned");

  OccupancyGrid grid;
  grid.width = static_cast<int>(msg.info.width);
  grid.height = static_cast<int>(msg.info.height);
  grid.resolution = static_cast<double>(msg.info.resolution);
  grid.origin_x = msg.info.origin.position.x;
  grid.origin_y = msg.info.origin.position.y;
  grid.cells.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const std::int8_t v = msg.data._buffer[i];
    if (v < -1 || v > 100)
      fail(message, "data[" + std::to_string(i) + "]",
           "expected -1 (unknown) or 0..100, got " + std::to_string(v));
    grid.cells[i] = v;
  }
  read_header(msg.header, grid.frame_id, grid.stamp, message);
  return grid;
}

// ---- Path --------------------------------------------------------------------------------------

Owned<nav_msgs_msg_dds__Path_> to_ros(const Path& path) {
  const std::string message = "nav_msgs/Path (from plexus Path)";
  Owned<nav_msgs_msg_dds__Path_> out;
  fill_header(out->header, path.frame_id, path.stamp, message);
  resize_sequence(out->poses, path.poses.size());
  for (std::size_t i = 0; i < path.poses.size(); ++i) {
    geometry_msgs_msg_dds__PoseStamped_& p = out->poses._buffer[i];
    p.header.stamp = out->header.stamp;
    set_string(p.header.frame_id, path.frame_id);
    p.pose = planar_pose_msg(path.poses[i], message, "poses[" + std::to_string(i) + "]");
  }
  return out;
}

Path from_ros(const nav_msgs_msg_dds__Path_& msg) {
  const std::string message = "nav_msgs/Path";
  Path path;
  read_header(msg.header, path.frame_id, path.stamp, message);
  if (msg.poses._length > 0 && msg.poses._buffer == nullptr) fail(message, "poses", "no buffer");
  path.poses.reserve(msg.poses._length);
  for (std::uint32_t i = 0; i < msg.poses._length; ++i) {
    const std::string field = "poses[" + std::to_string(i) + "]";
    const std::string frame = get_string(msg.poses._buffer[i].header.frame_id);
    if (!frame.empty() && frame != path.frame_id)
      fail(message, field + ".header.frame_id",
           "'" + frame + "' differs from the path's '" + path.frame_id +
               "' (a plexus Path has one frame)");
    path.poses.push_back(planar_pose_from(msg.poses._buffer[i].pose, message, field + ".pose"));
    if (i > 0)
      path.length += std::hypot(path.poses[i].x - path.poses[i - 1].x,
                                path.poses[i].y - path.poses[i - 1].y);
  }
  return path;
}

// ---- Twist -------------------------------------------------------------------------------------

Owned<geometry_msgs_msg_dds__Twist_> to_ros(const Twist& twist) {
  const std::string message = "geometry_msgs/Twist (from plexus Twist)";
  require_finite(twist.linear, message, "linear.");
  require_finite(twist.angular, message, "angular.");
  Owned<geometry_msgs_msg_dds__Twist_> out;
  out->linear = {twist.linear.x(), twist.linear.y(), twist.linear.z()};
  out->angular = {twist.angular.x(), twist.angular.y(), twist.angular.z()};
  return out;
}

Twist from_ros(const geometry_msgs_msg_dds__Twist_& msg, const std::string& frame_id,
               Stamp stamp) {
  const std::string message = "geometry_msgs/Twist";
  Twist twist;
  twist.linear = {msg.linear.x, msg.linear.y, msg.linear.z};
  twist.angular = {msg.angular.x, msg.angular.y, msg.angular.z};
  require_finite(twist.linear, message, "linear.");
  require_finite(twist.angular, message, "angular.");
  twist.frame_id = frame_id;
  twist.stamp = stamp;
  return twist;
}

// ---- /tf ---------------------------------------------------------------------------------------

namespace {

void fill_transform(geometry_msgs_msg_dds__TransformStamped_& t, const Pose& pose,
                    const std::string& message) {
  require_valid(pose, message);
  if (pose.sensor_frame_id.empty())
    fail(message, "child_frame_id", "the pose has no sensor_frame_id (tf needs a child frame)");
  if (pose.frame_id.empty())
    fail(message, "header.frame_id", "the pose has no frame_id (tf needs a parent frame)");
  fill_header(t.header, pose.frame_id, pose.stamp, message);
  set_string(t.child_frame_id, pose.sensor_frame_id);
  const Eigen::Vector3d& p = pose.world_from_sensor.translation();
  t.transform.translation = {p.x(), p.y(), p.z()};
  t.transform.rotation = quaternion_msg(Eigen::Quaterniond(pose.world_from_sensor.rotation()));
}

Pose pose_from_transform(const geometry_msgs_msg_dds__TransformStamped_& msg,
                         const std::string& message) {
  const auto& tr = msg.transform.translation;
  Pose pose;
  pose.world_from_sensor = isometry_from({tr.x, tr.y, tr.z}, msg.transform.rotation, message,
                                         "transform.translation", "transform.rotation");
  read_header(msg.header, pose.frame_id, pose.stamp, message);
  pose.sensor_frame_id = get_string(msg.child_frame_id);
  return pose;
}

}  // namespace

Owned<geometry_msgs_msg_dds__TransformStamped_> to_transform(const Pose& pose) {
  Owned<geometry_msgs_msg_dds__TransformStamped_> out;
  fill_transform(*out, pose, "geometry_msgs/TransformStamped (from plexus Pose)");
  return out;
}

Pose from_ros(const geometry_msgs_msg_dds__TransformStamped_& msg) {
  return pose_from_transform(msg, "geometry_msgs/TransformStamped");
}

Owned<tf2_msgs_msg_dds__TFMessage_> to_tf_message(const std::vector<Pose>& poses) {
  Owned<tf2_msgs_msg_dds__TFMessage_> out;
  resize_sequence(out->transforms, poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    fill_transform(out->transforms._buffer[i], poses[i],
                   "tf2_msgs/TFMessage transforms[" + std::to_string(i) + "] (from plexus Pose)");
  return out;
}

std::vector<Pose> transforms_between(const tf2_msgs_msg_dds__TFMessage_& msg,
                                     const std::string& parent, const std::string& child) {
  std::vector<Pose> found;
  if (msg.transforms._length > 0 && msg.transforms._buffer == nullptr)
    fail("tf2_msgs/TFMessage", "transforms", "no buffer");
  for (std::uint32_t i = 0; i < msg.transforms._length; ++i) {
    const auto& t = msg.transforms._buffer[i];
    const std::string from = get_string(t.header.frame_id);
    const std::string to = get_string(t.child_frame_id);
    const bool direct = from == parent && to == child;
    const bool inverse = from == child && to == parent;
    if (!direct && !inverse) continue;
    Pose pose =
        pose_from_transform(t, "tf2_msgs/TFMessage transforms[" + std::to_string(i) + "]");
    if (inverse) {
      pose.world_from_sensor = pose.world_from_sensor.inverse(Eigen::Isometry);
      pose.frame_id = parent;
      pose.sensor_frame_id = child;
    }
    found.push_back(std::move(pose));
  }
  return found;
}

std::optional<Pose> find_transform(const tf2_msgs_msg_dds__TFMessage_& msg,
                                   const std::string& parent, const std::string& child) {
  std::optional<Pose> best;
  for (Pose& pose : transforms_between(msg, parent, child))
    if (!best || pose.stamp > best->stamp) best = std::move(pose);
  return best;
}

// ---- PoseWithCovarianceStamped -----------------------------------------------------------------

Owned<geometry_msgs_msg_dds__PoseWithCovarianceStamped_> to_pose_with_covariance(const Pose& pose) {
  const std::string message = "geometry_msgs/PoseWithCovarianceStamped (from plexus Pose)";
  require_valid(pose, message);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c)
      require_finite(pose.covariance(r, c), message,
                     "pose.covariance[" + std::to_string(6 * r + c) + "]");
  Owned<geometry_msgs_msg_dds__PoseWithCovarianceStamped_> out;
  fill_header(out->header, pose.frame_id, pose.stamp, message);
  out->pose.pose = pose_msg(pose.world_from_sensor);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out->pose.covariance[6 * r + c] = pose.covariance(r, c);
  return out;
}

Pose from_ros(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& msg,
              const std::string& sensor_frame_id) {
  const std::string message = "geometry_msgs/PoseWithCovarianceStamped";
  const auto& p = msg.pose.pose.position;
  Pose pose;
  pose.world_from_sensor = isometry_from({p.x, p.y, p.z}, msg.pose.pose.orientation, message,
                                         "pose.pose.position", "pose.pose.orientation");
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      const double v = msg.pose.covariance[6 * r + c];
      require_finite(v, message, "pose.covariance[" + std::to_string(6 * r + c) + "]");
      pose.covariance(r, c) = v;
    }
  read_header(msg.header, pose.frame_id, pose.stamp, message);
  pose.sensor_frame_id = sensor_frame_id;
  return pose;
}

// ---- Goal --------------------------------------------------------------------------------------

Owned<geometry_msgs_msg_dds__PoseStamped_> to_goal_pose(const Goal& goal) {
  const std::string message = "geometry_msgs/PoseStamped (from plexus Goal)";
  Owned<geometry_msgs_msg_dds__PoseStamped_> out;
  fill_header(out->header, goal.frame_id, goal.stamp, message);
  out->pose = planar_pose_msg(goal.pose, message, "pose");
  return out;
}

Goal goal_from_ros(const geometry_msgs_msg_dds__PoseStamped_& msg) {
  const std::string message = "geometry_msgs/PoseStamped (as a plexus Goal)";
  Goal goal;
  goal.pose = planar_pose_from(msg.pose, message, "pose");
  read_header(msg.header, goal.frame_id, goal.stamp, message);
  return goal;
}

}  // namespace plexus::ros2
