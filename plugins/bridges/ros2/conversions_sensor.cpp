// conversions_sensor.cpp — ROS 2 sensor messages ↔ plexus port types (issue 13).
#include "conversions_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <opencv2/core.hpp>

#include "plexus/rgbd.hpp"

namespace plexus::ros2 {

namespace point_field {
std::size_t size_of(std::uint8_t datatype) {
  switch (datatype) {
    case INT8: case UINT8: return 1;
    case INT16: case UINT16: return 2;
    case INT32: case UINT32: case FLOAT32: return 4;
    case FLOAT64: return 8;
    default: return 0;
  }
}
}  // namespace point_field

namespace {

void require_finite(double value, const char* type, const std::string& what) {
  if (!std::isfinite(value))
    throw RefusedMessage(std::string(type) + ": " + what + " is " + std::to_string(value) +
                         ", expected a finite number");
}

template <class Vec3>
Eigen::Vector3d vector_from_ros(const Vec3& v, const char* type, const std::string& what) {
  require_finite(v.x, type, what + ".x");
  require_finite(v.y, type, what + ".y");
  require_finite(v.z, type, what + ".z");
  return {v.x, v.y, v.z};
}

Eigen::Isometry3d isometry_from_ros(const geometry_msgs_msg_dds__Pose_& p, const char* type) {
  const Eigen::Vector3d t = vector_from_ros(p.position, type, "pose.position");
  const auto& q = p.orientation;
  for (const auto& [value, name] : {std::pair{q.x, "x"}, {q.y, "y"}, {q.z, "z"}, {q.w, "w"}})
    require_finite(value, type, std::string("pose.orientation.") + name);
  Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  if (std::abs(rotation.norm() - 1.0) > 1e-3)
    throw RefusedMessage(std::string(type) + ": pose.orientation has norm " +
                         std::to_string(rotation.norm()) + ", expected a unit quaternion (within 1e-3)");
  rotation.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation.toRotationMatrix();
  pose.translation() = t;
  return pose;
}

void covariance_from_ros(const double (&ros)[36], Eigen::Matrix<double, 6, 6>& out,
                         const char* type, const char* what) {
  for (int i = 0; i < 36; ++i) {
    require_finite(ros[i], type, std::string(what) + "[" + std::to_string(i) + "]");
    out(i / 6, i % 6) = ros[i];
  }
}

// ---- PointCloud2 reading --------------------------------------------------------------------

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";

const char* datatype_name(std::uint8_t datatype) {
  static const char* names[] = {"?", "INT8", "UINT8", "INT16", "UINT16",
                                "INT32", "UINT32", "FLOAT32", "FLOAT64"};
  return datatype >= 1 && datatype <= 8 ? names[datatype] : "unknown";
}

double read_scalar(const std::uint8_t* at, std::uint8_t datatype) {
  switch (datatype) {
    case point_field::INT8: { std::int8_t v; std::memcpy(&v, at, 1); return v; }
    case point_field::UINT8: return *at;
    case point_field::INT16: { std::int16_t v; std::memcpy(&v, at, 2); return v; }
    case point_field::UINT16: { std::uint16_t v; std::memcpy(&v, at, 2); return v; }
    case point_field::INT32: { std::int32_t v; std::memcpy(&v, at, 4); return v; }
    case point_field::UINT32: { std::uint32_t v; std::memcpy(&v, at, 4); return v; }
    case point_field::FLOAT32: { float v; std::memcpy(&v, at, 4); return v; }
    default: { double v; std::memcpy(&v, at, 8); return v; }
  }
}

struct FieldLayout {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
};

}  // namespace

// ---- frame ids ------------------------------------------------------------------------------

FrameMap default_ros_to_plexus_frames() {
  FrameMap map;
  map.exact = {{"map", kWorldFrame}, {"odom", kWorldFrame}};
  map.suffix = {{"_optical_frame", "camera"}};
  return map;
}

FrameMap parse_frame_map(const std::vector<std::string>& entries, const std::string& param) {
  FrameMap map;
  std::set<std::string> seen;
  for (const std::string& entry : entries) {
    const auto colon = entry.find(':');
    const std::string from = colon == std::string::npos ? entry : entry.substr(0, colon);
    const std::string to = colon == std::string::npos ? std::string() : entry.substr(colon + 1);
    const bool by_suffix = !from.empty() && from.front() == '*';
    const std::string key = by_suffix ? from.substr(1) : from;
    if (colon == std::string::npos || key.empty() || to.empty())
      throw ParamError(param, "frame map entry '" + entry +
                                  "': expected 'from:to' or '*ending:to' with both sides non-empty");
    if (!seen.insert(from).second)
      throw ParamError(param, "frame map entry '" + entry + "': '" + from + "' is mapped twice");
    (by_suffix ? map.suffix : map.exact).emplace_back(key, to);
  }
  return map;
}

std::string map_frame_id(const FrameMap& map, const std::string& frame_id) {
  for (const auto& [from, to] : map.exact)
    if (frame_id == from) return to;
  for (const auto& [ending, to] : map.suffix)
    if (frame_id.size() >= ending.size() &&
        frame_id.compare(frame_id.size() - ending.size(), ending.size(), ending) == 0)
      return to;
  return frame_id;
}

// ---- PointCloud2 ----------------------------------------------------------------------------

CloudWithLabels cloud_from_ros(const sensor_msgs_msg_dds__PointCloud2_& msg) {
  auto refuse = [](const std::string& why) { return RefusedMessage(std::string(kCloudType) + ": " + why); };
  if (msg.is_bigendian)
    throw refuse("is_bigendian = true; only little-endian data is read (every ROS 2 platform "
                 "plexus runs beside is little endian)");
  std::optional<FieldLayout> xyz[3];
  std::optional<FieldLayout> label;
  static const char* axis[3] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < msg.fields._length; ++i) {
    const auto& field = msg.fields._buffer[i];
    const std::string name = get_string(field.name);
    const std::size_t size = point_field::size_of(field.datatype);
    if (size == 0)
      throw refuse("field '" + name + "' has datatype " + std::to_string(field.datatype) +
                   ", expected 1 (INT8) .. 8 (FLOAT64)");
    const std::uint64_t end =
        std::uint64_t(field.offset) + std::uint64_t(size) * std::max<std::uint32_t>(field.count, 1);
    if (end > msg.point_step)
      throw refuse("field '" + name + "' ends at byte " + std::to_string(end) + " but point_step is " +
                   std::to_string(msg.point_step));
    for (int a = 0; a < 3; ++a)
      if (name == axis[a]) {
        if (field.datatype != point_field::FLOAT32 && field.datatype != point_field::FLOAT64)
          throw refuse("field '" + name + "' is " + datatype_name(field.datatype) +
                       ", expected FLOAT32 or FLOAT64");
        if (field.count < 1) throw refuse("field '" + name + "' has count 0, expected 1");
        xyz[a] = FieldLayout{field.offset, field.datatype};
      }
    if (name == "label") {
      if (field.datatype == point_field::FLOAT32 || field.datatype == point_field::FLOAT64)
        throw refuse("field 'label' is " + std::string(datatype_name(field.datatype)) +
                     ", expected an integer type");
      label = FieldLayout{field.offset, field.datatype};
    }
  }
  for (int a = 0; a < 3; ++a)
    if (!xyz[a]) throw refuse(std::string("no field '") + axis[a] + "', expected x, y and z");

  const std::uint64_t width = msg.width, height = msg.height;
  if (width * msg.point_step > msg.row_step)
    throw refuse("row_step " + std::to_string(msg.row_step) + " is below width " +
                 std::to_string(width) + " × point_step " + std::to_string(msg.point_step));
  const std::uint64_t needed = std::uint64_t(msg.row_step) * height;
  if (needed > msg.data._length)
    throw refuse("data holds " + std::to_string(msg.data._length) + " bytes, expected row_step " +
                 std::to_string(msg.row_step) + " × height " + std::to_string(height) + " = " +
                 std::to_string(needed));

  CloudWithLabels out;
  Cloud& cloud = out.cloud;
  cloud.frame_id = get_string(msg.header.frame_id);
  cloud.stamp = stamp_from_ros(msg.header.stamp);
  cloud.points.resize(width * height);
  cloud.points.width = static_cast<std::uint32_t>(width);
  cloud.points.height = static_cast<std::uint32_t>(height);
  if (label) {
    out.labels.emplace();
    out.labels->values.resize(width * height);
    out.labels->frame_id = cloud.frame_id;
    out.labels->stamp = cloud.stamp;
  }
  bool dense = true;
  for (std::uint64_t v = 0; v < height; ++v) {
    const std::uint8_t* row = msg.data._buffer + v * msg.row_step;
    for (std::uint64_t u = 0; u < width; ++u) {
      const std::uint8_t* point = row + u * msg.point_step;
      pcl::PointXYZ& p = cloud.points[v * width + u];
      p.x = static_cast<float>(read_scalar(point + xyz[0]->offset, xyz[0]->datatype));
      p.y = static_cast<float>(read_scalar(point + xyz[1]->offset, xyz[1]->datatype));
      p.z = static_cast<float>(read_scalar(point + xyz[2]->offset, xyz[2]->datatype));
      dense = dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      if (label) {
        const double value = read_scalar(point + label->offset, label->datatype);
        if (value < 0)
          throw refuse("label " + std::to_string(static_cast<long long>(value)) + " at point " +
                       std::to_string(v * width + u) + " is negative, expected ≥ 0");
        out.labels->values[v * width + u] = static_cast<std::uint32_t>(value);
      }
    }
  }
  cloud.points.is_dense = dense;
  return out;
}

OwnedPointCloud2 cloud_to_ros(const Cloud& cloud, const Labels* labels) {
  const std::size_t n = cloud.points.size();
  if (std::size_t(cloud.points.width) * cloud.points.height != n)
    throw Error("ros2: cloud '" + cloud.frame_id + "' is " + std::to_string(cloud.points.width) +
                " × " + std::to_string(cloud.points.height) + " but holds " + std::to_string(n) +
                " points");
  if (labels && labels->values.size() != n)
    throw Error("ros2: " + std::to_string(labels->values.size()) + " labels for a cloud of " +
                std::to_string(n) + " points");
  const std::uint32_t point_step = labels ? 16 : 12;
  const std::uint64_t bytes = std::uint64_t(n) * point_step;
  if (bytes > std::numeric_limits<std::uint32_t>::max())
    throw Error("ros2: a cloud of " + std::to_string(n) + " points exceeds PointCloud2's 4 GiB");

  OwnedPointCloud2 out;
  auto& msg = *out;
  msg.header.stamp = ros_time_from_stamp(cloud.stamp);
  set_string(msg.header.frame_id, cloud.frame_id);
  msg.width = cloud.points.width;
  msg.height = cloud.points.height;
  msg.is_bigendian = false;
  msg.point_step = point_step;
  msg.row_step = msg.width * point_step;
  resize_sequence(msg.fields, labels ? 4 : 3);
  static const char* names[4] = {"x", "y", "z", "label"};
  for (std::uint32_t i = 0; i < msg.fields._length; ++i) {
    auto& field = msg.fields._buffer[i];
    set_string(field.name, names[i]);
    field.offset = 4 * i;
    field.datatype = i < 3 ? point_field::FLOAT32 : point_field::UINT32;
    field.count = 1;
  }
  resize_sequence(msg.data, static_cast<std::uint32_t>(bytes));
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    const pcl::PointXYZ& p = cloud.points[i];
    std::uint8_t* at = msg.data._buffer + i * point_step;
    std::memcpy(at, &p.x, 4);
    std::memcpy(at + 4, &p.y, 4);
    std::memcpy(at + 8, &p.z, 4);
    if (labels) std::memcpy(at + 12, &labels->values[i], 4);
    dense = dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  msg.is_dense = dense;
  return out;
}

// ---- images ---------------------------------------------------------------------------------

namespace {

constexpr const char* kImageType = "sensor_msgs/Image";

// Copies the image rows (step may exceed width × pixel size) into a new Mat of `cv_type`.
cv::Mat mat_from_ros(const sensor_msgs_msg_dds__Image_& image, int cv_type) {
  auto refuse = [](const std::string& why) { return RefusedMessage(std::string(kImageType) + ": " + why); };
  const std::string encoding = get_string(image.encoding);
  const std::size_t pixel = CV_ELEM_SIZE(cv_type);
  if (image.is_bigendian && CV_ELEM_SIZE1(cv_type) > 1)
    throw refuse("is_bigendian = 1 for " + encoding + "; only little-endian data is read");
  const std::uint64_t row_bytes = std::uint64_t(image.width) * pixel;
  if (image.step < row_bytes)
    throw refuse("step " + std::to_string(image.step) + " is below width " +
                 std::to_string(image.width) + " × " + std::to_string(pixel) + " bytes of " + encoding);
  const std::uint64_t needed = std::uint64_t(image.step) * image.height;
  if (needed > image.data._length)
    throw refuse("data holds " + std::to_string(image.data._length) + " bytes, expected step " +
                 std::to_string(image.step) + " × height " + std::to_string(image.height) + " = " +
                 std::to_string(needed));
  if (image.width > std::uint32_t(std::numeric_limits<int>::max()) ||
      image.height > std::uint32_t(std::numeric_limits<int>::max()))
    throw refuse("size " + std::to_string(image.width) + " × " + std::to_string(image.height) +
                 " is beyond what an image can be");
  cv::Mat mat(static_cast<int>(image.height), static_cast<int>(image.width), cv_type);
  for (int v = 0; v < mat.rows; ++v)
    std::memcpy(mat.ptr(v), image.data._buffer + std::uint64_t(v) * image.step, row_bytes);
  return mat;
}

OwnedImageWithInfo image_to_ros(const cv::Mat& mat, const char* encoding,
                                const PinholeIntrinsics& k, const std::string& frame_id,
                                Stamp stamp) {
  OwnedImageWithInfo out;
  auto& image = *out.image;
  auto& info = *out.info;
  const RosTime time = ros_time_from_stamp(stamp);
  for (auto* header : {&image.header, &info.header}) {
    header->stamp = time;
    set_string(header->frame_id, frame_id);
  }
  image.width = static_cast<std::uint32_t>(mat.cols);
  image.height = static_cast<std::uint32_t>(mat.rows);
  set_string(image.encoding, encoding);
  image.is_bigendian = 0;
  const std::size_t row_bytes = std::size_t(mat.cols) * mat.elemSize();
  image.step = static_cast<std::uint32_t>(row_bytes);
  resize_sequence(image.data, static_cast<std::uint32_t>(row_bytes * mat.rows));
  for (int v = 0; v < mat.rows; ++v)
    std::memcpy(image.data._buffer + std::size_t(v) * row_bytes, mat.ptr(v), row_bytes);

  info.width = image.width;
  info.height = image.height;
  set_string(info.distortion_model, "plumb_bob");
  resize_sequence(info.d, 5);  // zeros: rectified
  const double K[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  std::copy(K, K + 9, info.k);
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::copy(R, R + 9, info.r);
  const double P[12] = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  std::copy(P, P + 12, info.p);
  return out;
}

}  // namespace

PinholeIntrinsics intrinsics_from_ros(const sensor_msgs_msg_dds__CameraInfo_& info,
                                      std::uint32_t image_width, std::uint32_t image_height) {
  constexpr const char* type = "sensor_msgs/CameraInfo";
  if (info.width != image_width || info.height != image_height)
    throw RefusedMessage(std::string(type) + ": size " + std::to_string(info.width) + " × " +
                         std::to_string(info.height) + " differs from the image's " +
                         std::to_string(image_width) + " × " + std::to_string(image_height));
  for (int i : {0, 2, 4, 5}) require_finite(info.k[i], type, "k[" + std::to_string(i) + "]");
  if (info.k[0] <= 0 || info.k[4] <= 0)
    throw RefusedMessage(std::string(type) + ": focal lengths k[0] = " + std::to_string(info.k[0]) +
                         ", k[4] = " + std::to_string(info.k[4]) +
                         ", expected positive (K = 0 means an uncalibrated camera)");
  return {info.k[0], info.k[4], info.k[2], info.k[5]};
}

DepthImage depth_from_ros(const sensor_msgs_msg_dds__Image_& image,
                          const sensor_msgs_msg_dds__CameraInfo_& info) {
  const std::string encoding = get_string(image.encoding);
  DepthImage depth;
  if (encoding == "16UC1") {
    depth.depth = mat_from_ros(image, CV_16UC1);
    depth.depth_scale = 1000;  // REP 118: millimetres
  } else if (encoding == "32FC1") {
    depth.depth = mat_from_ros(image, CV_32FC1);
  } else {
    throw RefusedMessage(std::string(kImageType) + ": depth encoding '" + encoding +
                         "', expected 16UC1 (mm) or 32FC1 (m)");
  }
  depth.intrinsics = intrinsics_from_ros(info, image.width, image.height);
  depth.frame_id = get_string(image.header.frame_id);
  depth.stamp = stamp_from_ros(image.header.stamp);
  return depth;
}

ColorImage color_from_ros(const sensor_msgs_msg_dds__Image_& image,
                          const sensor_msgs_msg_dds__CameraInfo_& info) {
  const std::string encoding = get_string(image.encoding);
  if (encoding != "rgb8" && encoding != "bgr8")
    throw RefusedMessage(std::string(kImageType) + ": colour encoding '" + encoding +
                         "', expected rgb8 or bgr8");
  ColorImage color;
  color.image = mat_from_ros(image, CV_8UC3);
  if (encoding == "rgb8") {
    // opencv_core's mixChannels, not imgproc's cvtColor: the library links core only.
    cv::Mat bgr(color.image.size(), CV_8UC3);
    const int from_to[] = {0, 2, 1, 1, 2, 0};
    cv::mixChannels(&color.image, 1, &bgr, 1, from_to, 3);
    color.image = bgr;
  }
  color.intrinsics = intrinsics_from_ros(info, image.width, image.height);
  color.frame_id = get_string(image.header.frame_id);
  color.stamp = stamp_from_ros(image.header.stamp);
  return color;
}

OwnedImageWithInfo depth_to_ros(const DepthImage& depth) {
  if (depth.depth.type() == CV_16UC1 && depth.depth_scale == 1000)
    return image_to_ros(depth.depth, "16UC1", depth.intrinsics, depth.frame_id, depth.stamp);
  if (depth.depth.type() == CV_32FC1)  // as is: NaN stays NaN (REP 118's "no return")
    return image_to_ros(depth.depth, "32FC1", depth.intrinsics, depth.frame_id, depth.stamp);
  if (depth.depth.type() == CV_16UC1)
    return image_to_ros(depth_in_metres(depth), "32FC1", depth.intrinsics, depth.frame_id,
                        depth.stamp);
  throw Error("ros2: depth image '" + depth.frame_id + "' has OpenCV type " +
              std::to_string(depth.depth.type()) + ", expected CV_16UC1 or CV_32FC1");
}

OwnedImageWithInfo color_to_ros(const ColorImage& color) {
  if (color.image.type() != CV_8UC3)
    throw Error("ros2: colour image '" + color.frame_id + "' has OpenCV type " +
                std::to_string(color.image.type()) + ", expected CV_8UC3 (BGR)");
  return image_to_ros(color.image, "bgr8", color.intrinsics, color.frame_id, color.stamp);
}

// ---- Imu, Odometry, JointState --------------------------------------------------------------

ImuSamples imu_from_ros(const sensor_msgs_msg_dds__Imu_& msg) {
  constexpr const char* type = "sensor_msgs/Imu";
  ImuSample sample;
  sample.stamp = stamp_from_ros(msg.header.stamp);
  sample.angular_velocity = vector_from_ros(msg.angular_velocity, type, "angular_velocity");
  sample.linear_acceleration = vector_from_ros(msg.linear_acceleration, type, "linear_acceleration");
  ImuSamples out;
  out.samples.push_back(sample);
  out.from = out.to = sample.stamp;
  out.frame_id = get_string(msg.header.frame_id);
  return out;
}

Odometry odometry_from_ros(const nav_msgs_msg_dds__Odometry_& msg) {
  constexpr const char* type = "nav_msgs/Odometry";
  OdometrySample sample;
  sample.stamp = stamp_from_ros(msg.header.stamp);
  sample.has_pose = true;
  sample.pose = isometry_from_ros(msg.pose.pose, type);
  covariance_from_ros(msg.pose.covariance, sample.pose_covariance, type, "pose.covariance");
  sample.has_twist = true;
  sample.linear = vector_from_ros(msg.twist.twist.linear, type, "twist.linear");
  sample.angular = vector_from_ros(msg.twist.twist.angular, type, "twist.angular");
  covariance_from_ros(msg.twist.covariance, sample.twist_covariance, type, "twist.covariance");
  Odometry out;
  out.samples.push_back(sample);
  out.from = out.to = sample.stamp;
  out.frame_id = get_string(msg.header.frame_id);
  out.child_frame_id = get_string(msg.child_frame_id);
  return out;
}

JointState joint_state_from_ros(const sensor_msgs_msg_dds__JointState_& msg) {
  constexpr const char* type = "sensor_msgs/JointState";
  const std::uint32_t n = msg.name._length;
  auto check_length = [&](std::uint32_t length, const char* what, bool may_be_empty) {
    if (length != n && !(may_be_empty && length == 0))
      throw RefusedMessage(std::string(type) + ": " + std::to_string(length) + " " + what + " for " +
                           std::to_string(n) + " names, expected one per name" +
                           (may_be_empty ? " or none" : ""));
  };
  check_length(msg.position._length, "positions", false);
  check_length(msg.velocity._length, "velocities", true);
  check_length(msg.effort._length, "efforts", true);
  JointState out;
  out.stamp = stamp_from_ros(msg.header.stamp);
  std::set<std::string> seen;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::string name = get_string(msg.name._buffer[i]);
    if (name.empty()) throw RefusedMessage(std::string(type) + ": name[" + std::to_string(i) + "] is empty");
    if (!seen.insert(name).second)
      throw RefusedMessage(std::string(type) + ": joint '" + name + "' appears twice");
    require_finite(msg.position._buffer[i], type, "position of '" + name + "'");
    if (msg.velocity._length) require_finite(msg.velocity._buffer[i], type, "velocity of '" + name + "'");
    if (msg.effort._length) require_finite(msg.effort._buffer[i], type, "effort of '" + name + "'");
    out.names.push_back(name);
    out.positions.push_back(msg.position._buffer[i]);
  }
  return out;
}

// ---- PoseStamped ----------------------------------------------------------------------------

Pose pose_from_ros(const geometry_msgs_msg_dds__PoseStamped_& msg,
                   const std::string& sensor_frame_id) {
  Pose pose;
  pose.world_from_sensor = isometry_from_ros(msg.pose, "geometry_msgs/PoseStamped");
  pose.frame_id = get_string(msg.header.frame_id);
  pose.sensor_frame_id = sensor_frame_id;
  pose.stamp = stamp_from_ros(msg.header.stamp);
  return pose;
}

OwnedPoseStamped pose_to_ros(const Pose& pose) {
  require_valid(pose, "ros2 PoseStamped");
  OwnedPoseStamped out;
  auto& msg = *out;
  msg.header.stamp = ros_time_from_stamp(pose.stamp);
  set_string(msg.header.frame_id, pose.frame_id);
  const Eigen::Vector3d t = pose.world_from_sensor.translation();
  msg.pose.position.x = t.x();
  msg.pose.position.y = t.y();
  msg.pose.position.z = t.z();
  const Eigen::Quaterniond q(pose.world_from_sensor.rotation());
  msg.pose.orientation.x = q.x();
  msg.pose.orientation.y = q.y();
  msg.pose.orientation.z = q.z();
  msg.pose.orientation.w = q.w();
  return out;
}

}  // namespace plexus::ros2
