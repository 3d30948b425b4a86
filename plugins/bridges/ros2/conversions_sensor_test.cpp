// conversions_sensor_test.cpp — ROS 2 sensor messages ↔ plexus types (issue 13): round trips,
// the odd PointCloud2 layouts real drivers publish, every refusal with its message, and the
// exactness of stamps through plexus's double seconds. In memory only, no DDS traffic.
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "conversions_sensor.hpp"
#include "plexus/rgbd.hpp"

namespace plexus::ros2 {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

RosTime ros_time(std::int32_t sec, std::uint32_t nanosec) {
  RosTime t;
  t.sec = sec;
  t.nanosec = nanosec;
  return t;
}

// The refusal's text must contain `expected`: a clear error, and the right one.
template <class F>
void expect_refused(F&& convert, const std::string& expected) {
  try {
    convert();
    ADD_FAILURE() << "accepted; expected a refusal mentioning '" << expected << "'";
  } catch (const RefusedMessage& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

bool same_float(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same_points(const Cloud& a, const Cloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.points.width, b.points.width);
  EXPECT_EQ(a.points.height, b.points.height);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_TRUE(same_float(a.points[i].x, b.points[i].x)) << i;
    EXPECT_TRUE(same_float(a.points[i].y, b.points[i].y)) << i;
    EXPECT_TRUE(same_float(a.points[i].z, b.points[i].z)) << i;
  }
}

// ---- time -----------------------------------------------------------------------------------

// The issue asks that stamps survive the round trip exactly. plexus::Stamp keeps nanoseconds,
// so an epoch stamp — whose nanoseconds a double cannot hold (238 ns apart near 1.7e9 s) —
// comes back exactly, both ways.
TEST(Ros2Time, EpochStampsRoundTripExactly) {
  std::mt19937 rng(13);
  std::uniform_int_distribution<std::uint32_t> nanosec(0, 999999999);
  for (int i = 0; i < 10000; ++i) {
    const RosTime t = ros_time(1700000000 + i, nanosec(rng));
    const Stamp s = stamp_from_ros(t);
    EXPECT_EQ(s.nanoseconds(), std::int64_t(t.sec) * 1000000000 + t.nanosec);
    const RosTime back = ros_time_from_stamp(s);
    ASSERT_EQ(back.sec, t.sec);
    ASSERT_EQ(back.nanosec, t.nanosec);
  }
  // Two Times 1 ns apart: one double, two Stamps.
  const Stamp a = stamp_from_ros(ros_time(1700000000, 123456789));
  const Stamp b = stamp_from_ros(ros_time(1700000000, 123456790));
  EXPECT_EQ(a.seconds(), b.seconds());
  EXPECT_NE(a, b);
}

// Stamps made from seconds in plexus (what a file source parses) come back from ROS as they
// left, and a fraction of a nanosecond rounds into the next second where it must.
TEST(Ros2Time, PlexusStampsRoundTripThroughRos) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> epoch(0.0, 2e9);
  for (int i = 0; i < 10000; ++i) {
    const Stamp s = epoch(rng);
    ASSERT_EQ(stamp_from_ros(ros_time_from_stamp(s)), s) << s.nanoseconds();
  }
  const RosTime up = ros_time_from_stamp(0.9999999999);
  EXPECT_EQ(up.sec, 1);
  EXPECT_EQ(up.nanosec, 0u);
}

TEST(Ros2Time, BadStampsRefused) {
  expect_refused([] { stamp_from_ros(ros_time(1, 1000000000)); }, "nanosec 1000000000");
  EXPECT_THROW(ros_time_from_stamp(-0.5), Error);
  EXPECT_THROW(ros_time_from_stamp(3e9), Error);
  EXPECT_THROW(ros_time_from_stamp(Stamp::from_nanoseconds(std::int64_t(1) << 62)), Error);
}

// ---- frames ---------------------------------------------------------------------------------

TEST(Ros2Frames, DefaultMapAndParameter) {
  const FrameMap ros_to_plexus = default_ros_to_plexus_frames();
  EXPECT_EQ(map_frame_id(ros_to_plexus, "map"), "world");
  EXPECT_EQ(map_frame_id(ros_to_plexus, "odom"), "world");
  EXPECT_EQ(map_frame_id(ros_to_plexus, "camera_color_optical_frame"), "camera");
  EXPECT_EQ(map_frame_id(ros_to_plexus, "base_link"), "base_link");
  EXPECT_EQ(map_frame_id(ros_to_plexus, "mapx"), "mapx");

  const FrameMap custom = parse_frame_map(
      {"head_camera_optical_frame:head", "*_optical_frame:camera", "odom:odom"}, "frames");
  EXPECT_EQ(map_frame_id(custom, "head_camera_optical_frame"), "head");  // exact before suffix
  EXPECT_EQ(map_frame_id(custom, "left_optical_frame"), "camera");
  EXPECT_EQ(map_frame_id(custom, "odom"), "odom");
  EXPECT_EQ(map_frame_id(custom, "map"), "map");

  for (const char* bad : {"map", "map:", ":world", "*:camera"})
    EXPECT_THROW(parse_frame_map({bad}, "frames"), ParamError) << bad;
  try {
    parse_frame_map({"map:world", "map:odom"}, "frames");
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.param(), "frames");
    EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos);
  }
}

// ---- PointCloud2 ----------------------------------------------------------------------------

struct FieldSpec {
  const char* name;
  std::uint32_t offset;
  std::uint8_t datatype;
};

void write_as(std::uint8_t* at, std::uint8_t datatype, double value) {
  switch (datatype) {
    case point_field::UINT8: { auto v = std::uint8_t(value); std::memcpy(at, &v, 1); break; }
    case point_field::INT16: { auto v = std::int16_t(value); std::memcpy(at, &v, 2); break; }
    case point_field::UINT16: { auto v = std::uint16_t(value); std::memcpy(at, &v, 2); break; }
    case point_field::INT32: { auto v = std::int32_t(value); std::memcpy(at, &v, 4); break; }
    case point_field::UINT32: { auto v = std::uint32_t(value); std::memcpy(at, &v, 4); break; }
    case point_field::FLOAT32: { auto v = float(value); std::memcpy(at, &v, 4); break; }
    case point_field::FLOAT64: std::memcpy(at, &value, 8); break;
    default: break;
  }
}

// What point i's field `name` holds in the test clouds: NaN for every 7th point's x, y, z.
double value_of(const std::string& name, std::size_t i) {
  if (name == "label") return double(i % 5);
  if ((name == "x" || name == "y" || name == "z") && i % 7 == 3) return kNaN;
  if (name == "x") return 0.25 * double(i);
  if (name == "y") return -0.5 * double(i) + 0.125;
  if (name == "z") return 1.0 + 0.0625 * double(i);
  return 1e30;  // extra fields: a value the reader must not mistake for a coordinate
}

// A message with `fields` at their offsets, each point's bytes filled by value_of, the bytes
// between fields and past each row's points 0xFF (a NaN pattern, so reading them shows).
OwnedPointCloud2 make_cloud2(const std::vector<FieldSpec>& fields, std::uint32_t point_step,
                             std::uint32_t width, std::uint32_t height, std::uint32_t row_step) {
  OwnedPointCloud2 out;
  auto& msg = *out;
  msg.header.stamp = ros_time(1700000000, 250000000);
  set_string(msg.header.frame_id, "lidar");
  msg.width = width;
  msg.height = height;
  msg.point_step = point_step;
  msg.row_step = row_step;
  resize_sequence(msg.fields, static_cast<std::uint32_t>(fields.size()));
  for (std::size_t f = 0; f < fields.size(); ++f) {
    set_string(msg.fields._buffer[f].name, fields[f].name);
    msg.fields._buffer[f].offset = fields[f].offset;
    msg.fields._buffer[f].datatype = fields[f].datatype;
    msg.fields._buffer[f].count = 1;
  }
  resize_sequence(msg.data, row_step * height);
  std::memset(msg.data._buffer, 0xFF, msg.data._length);
  for (std::uint32_t v = 0; v < height; ++v)
    for (std::uint32_t u = 0; u < width; ++u)
      for (const FieldSpec& f : fields)
        write_as(msg.data._buffer + v * row_step + u * point_step + f.offset, f.datatype,
                 value_of(f.name, v * width + u));
  msg.is_dense = false;
  return out;
}

void expect_test_values(const CloudWithLabels& in, std::uint32_t width, std::uint32_t height) {
  ASSERT_EQ(in.cloud.points.size(), std::size_t(width) * height);
  EXPECT_EQ(in.cloud.points.width, width);
  EXPECT_EQ(in.cloud.points.height, height);
  EXPECT_EQ(in.cloud.frame_id, "lidar");
  EXPECT_EQ(in.cloud.stamp, 1700000000.25);
  for (std::size_t i = 0; i < in.cloud.points.size(); ++i) {
    EXPECT_TRUE(same_float(in.cloud.points[i].x, float(value_of("x", i)))) << i;
    EXPECT_TRUE(same_float(in.cloud.points[i].y, float(value_of("y", i)))) << i;
    EXPECT_TRUE(same_float(in.cloud.points[i].z, float(value_of("z", i)))) << i;
  }
}

Cloud organized_cloud_with_nan() {
  Cloud cloud;
  cloud.frame_id = "camera";
  cloud.stamp = 1700000000.0333333;
  cloud.points.resize(6 * 4);
  cloud.points.width = 6;
  cloud.points.height = 4;
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    cloud.points[i] = i % 5 == 1 ? pcl::PointXYZ(kNaN, kNaN, kNaN)
                                 : pcl::PointXYZ(0.1f * i, -0.2f * i, 1.0f + 0.01f * i);
  cloud.points.is_dense = false;
  return cloud;
}

TEST(Ros2PointCloud2, OrganizedCloudWithNaNAndLabelsRoundTrips) {
  const Cloud cloud = organized_cloud_with_nan();
  Labels labels;
  for (std::size_t i = 0; i < cloud.size(); ++i) labels.values.push_back(std::uint32_t(i * 3));
  const OwnedPointCloud2 msg = cloud_to_ros(cloud, &labels);
  EXPECT_EQ(msg->point_step, 16u);
  EXPECT_FALSE(msg->is_dense);
  const CloudWithLabels back = cloud_from_ros(*msg);
  expect_same_points(cloud, back.cloud);
  EXPECT_EQ(back.cloud.frame_id, "camera");
  EXPECT_EQ(back.cloud.stamp, cloud.stamp);
  EXPECT_FALSE(back.cloud.points.is_dense);
  ASSERT_TRUE(back.labels.has_value());
  EXPECT_EQ(back.labels->values, labels.values);
  EXPECT_EQ(back.labels->stamp, cloud.stamp);
}

TEST(Ros2PointCloud2, UnorganizedDenseCloudWritesPackedXyz) {
  Cloud cloud;
  cloud.frame_id = "world";
  cloud.stamp = 12.5;
  for (int i = 0; i < 10; ++i) cloud.points.push_back(pcl::PointXYZ(i, 2 * i, 3 * i));
  const OwnedPointCloud2 msg = cloud_to_ros(cloud);
  EXPECT_EQ(msg->height, 1u);
  EXPECT_EQ(msg->width, 10u);
  EXPECT_EQ(msg->point_step, 12u);
  EXPECT_EQ(msg->row_step, 120u);
  EXPECT_EQ(msg->data._length, 120u);
  EXPECT_TRUE(msg->is_dense);
  EXPECT_FALSE(msg->is_bigendian);
  ASSERT_EQ(msg->fields._length, 3u);
  for (std::uint32_t f = 0; f < 3; ++f) {
    EXPECT_EQ(std::string(msg->fields._buffer[f].name), std::string(1, "xyz"[f]));
    EXPECT_EQ(msg->fields._buffer[f].offset, 4 * f);
    EXPECT_EQ(msg->fields._buffer[f].datatype, point_field::FLOAT32);
  }
  float y7;
  std::memcpy(&y7, msg->data._buffer + 7 * 12 + 4, 4);
  EXPECT_EQ(y7, 14.0f);
  const CloudWithLabels back = cloud_from_ros(*msg);
  expect_same_points(cloud, back.cloud);
  EXPECT_TRUE(back.cloud.points.is_dense);
  EXPECT_FALSE(back.labels.has_value());
}

// intensity first, z before x, an rgb and a ring field between, padding, point_step 32.
TEST(Ros2PointCloud2, PaddingExtraFieldsAndXyzNotFirst) {
  const std::vector<FieldSpec> fields = {{"intensity", 0, point_field::FLOAT32},
                                         {"z", 4, point_field::FLOAT32},
                                         {"rgb", 8, point_field::FLOAT32},
                                         {"x", 16, point_field::FLOAT32},
                                         {"ring", 20, point_field::UINT16},
                                         {"y", 24, point_field::FLOAT32}};
  const auto msg = make_cloud2(fields, 32, 9, 1, 9 * 32);
  expect_test_values(cloud_from_ros(*msg), 9, 1);
}

TEST(Ros2PointCloud2, RowStepBeyondWidthTimesPointStep) {
  const std::vector<FieldSpec> fields = {{"x", 0, point_field::FLOAT32},
                                         {"y", 4, point_field::FLOAT32},
                                         {"z", 8, point_field::FLOAT32}};
  const auto msg = make_cloud2(fields, 16, 5, 3, 5 * 16 + 24);  // 24 bytes of row padding
  expect_test_values(cloud_from_ros(*msg), 5, 3);
}

TEST(Ros2PointCloud2, Float64Coordinates) {
  const std::vector<FieldSpec> fields = {{"x", 0, point_field::FLOAT64},
                                         {"y", 8, point_field::FLOAT64},
                                         {"z", 16, point_field::FLOAT64}};
  const auto msg = make_cloud2(fields, 24, 4, 2, 4 * 24);
  expect_test_values(cloud_from_ros(*msg), 4, 2);
}

TEST(Ros2PointCloud2, IsDenseIsRecomputedNotTrusted) {
  const std::vector<FieldSpec> fields = {{"x", 0, point_field::FLOAT32},
                                         {"y", 4, point_field::FLOAT32},
                                         {"z", 8, point_field::FLOAT32}};
  auto with_nan = make_cloud2(fields, 12, 8, 1, 8 * 12);  // point 3 is NaN
  with_nan->is_dense = true;                              // and the publisher lies
  EXPECT_FALSE(cloud_from_ros(*with_nan).cloud.points.is_dense);
  auto finite = make_cloud2(fields, 12, 3, 1, 3 * 12);    // points 0..2: finite
  finite->is_dense = false;
  EXPECT_TRUE(cloud_from_ros(*finite).cloud.points.is_dense);
}

TEST(Ros2PointCloud2, LabelFieldOfAnyIntegerType) {
  for (std::uint8_t type : {point_field::UINT8, point_field::UINT16, point_field::INT32,
                            point_field::UINT32}) {
    const std::vector<FieldSpec> fields = {{"x", 0, point_field::FLOAT32},
                                           {"y", 4, point_field::FLOAT32},
                                           {"z", 8, point_field::FLOAT32},
                                           {"label", 12, type}};
    const auto in = cloud_from_ros(*make_cloud2(fields, 16, 11, 1, 11 * 16));
    ASSERT_TRUE(in.labels.has_value());
    ASSERT_EQ(in.labels->values.size(), 11u);
    for (std::size_t i = 0; i < 11; ++i) EXPECT_EQ(in.labels->values[i], i % 5) << int(type);
  }
}

TEST(Ros2PointCloud2, BadMessagesRefusedClearly) {
  const std::vector<FieldSpec> xyz = {{"x", 0, point_field::FLOAT32},
                                      {"y", 4, point_field::FLOAT32},
                                      {"z", 8, point_field::FLOAT32}};
  {
    auto msg = make_cloud2(xyz, 12, 4, 1, 48);
    msg->is_bigendian = true;
    expect_refused([&] { cloud_from_ros(*msg); }, "is_bigendian");
  }
  {
    const auto msg = make_cloud2({{"x", 0, point_field::FLOAT32}, {"y", 4, point_field::FLOAT32}},
                                 12, 4, 1, 48);
    expect_refused([&] { cloud_from_ros(*msg); }, "no field 'z'");
  }
  {
    auto msg = make_cloud2(xyz, 12, 4, 3, 48);
    msg->data._length -= 1;  // one byte short of row_step × height
    expect_refused([&] { cloud_from_ros(*msg); }, "data holds 143 bytes, expected row_step 48 × height 3");
  }
  {
    auto msg = make_cloud2(xyz, 12, 4, 1, 48);
    msg->point_step = 10;  // z (8..12) does not fit
    msg->row_step = 40;
    expect_refused([&] { cloud_from_ros(*msg); }, "field 'z' ends at byte 12 but point_step is 10");
  }
  {
    auto msg = make_cloud2(xyz, 12, 4, 1, 48);
    msg->row_step = 40;
    expect_refused([&] { cloud_from_ros(*msg); }, "row_step 40 is below width 4");
  }
  {
    auto msg = make_cloud2(xyz, 12, 4, 1, 48);
    msg->fields._buffer[1].datatype = 9;
    expect_refused([&] { cloud_from_ros(*msg); }, "field 'y' has datatype 9");
  }
  {
    auto msg = make_cloud2(xyz, 12, 4, 1, 48);
    msg->fields._buffer[0].datatype = point_field::INT16;
    expect_refused([&] { cloud_from_ros(*msg); }, "field 'x' is INT16, expected FLOAT32 or FLOAT64");
  }
  {
    const auto msg = make_cloud2({xyz[0], xyz[1], xyz[2], {"label", 12, point_field::FLOAT32}},
                                 16, 4, 1, 64);
    expect_refused([&] { cloud_from_ros(*msg); }, "field 'label' is FLOAT32");
  }
  {
    auto msg = make_cloud2({xyz[0], xyz[1], xyz[2], {"label", 12, point_field::INT32}}, 16, 4, 1, 64);
    const std::int32_t minus_one = -1;
    std::memcpy(msg->data._buffer + 2 * 16 + 12, &minus_one, 4);
    expect_refused([&] { cloud_from_ros(*msg); }, "label -1 at point 2 is negative");
  }
}

TEST(Ros2PointCloud2, InconsistentPlexusCloudIsAnError) {
  Cloud cloud = organized_cloud_with_nan();
  Labels labels;
  labels.values.assign(cloud.size() - 1, 0);
  EXPECT_THROW(cloud_to_ros(cloud, &labels), Error);
  cloud.points.width = 5;
  EXPECT_THROW(cloud_to_ros(cloud), Error);
}

// ---- images ---------------------------------------------------------------------------------

OwnedCameraInfo camera_info(std::uint32_t width, std::uint32_t height) {
  OwnedCameraInfo info;
  info->width = width;
  info->height = height;
  const double k[9] = {525, 0, 319.5, 0, 526, 239.5, 0, 0, 1};
  std::copy(k, k + 9, info->k);
  return info;
}

OwnedImage image_msg(const char* encoding, std::uint32_t width, std::uint32_t height,
                     std::uint32_t step, std::uint8_t is_bigendian = 0) {
  OwnedImage image;
  set_string(image->encoding, encoding);
  set_string(image->header.frame_id, "camera_depth_optical_frame");
  image->header.stamp = ros_time(1700000000, 500000000);
  image->width = width;
  image->height = height;
  image->step = step;
  image->is_bigendian = is_bigendian;
  resize_sequence(image->data, step * height);
  for (std::uint32_t i = 0; i < image->data._length; ++i) image->data._buffer[i] = std::uint8_t(i * 7);
  return image;
}

bool same_mat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int v = 0; v < a.rows; ++v)
    if (std::memcmp(a.ptr(v), b.ptr(v), a.cols * a.elemSize()) != 0) return false;
  return true;
}

TEST(Ros2Image, Depth16URoundTrips) {
  DepthImage depth;
  depth.depth = cv::Mat(4, 6, CV_16UC1);
  cv::randu(depth.depth, 0, 65535);
  depth.intrinsics = {525, 526, 319.5, 239.5};
  depth.frame_id = "camera";
  depth.stamp = 1700000000.5;
  const OwnedImageWithInfo msg = depth_to_ros(depth);
  EXPECT_EQ(std::string(msg.image->encoding), "16UC1");
  EXPECT_EQ(msg.image->step, 12u);
  EXPECT_EQ(msg.info->k[0], 525);
  EXPECT_EQ(msg.info->p[5], 526);
  const DepthImage back = depth_from_ros(*msg.image, *msg.info);
  EXPECT_TRUE(same_mat(back.depth, depth.depth));
  EXPECT_EQ(back.depth_scale, 1000);
  EXPECT_TRUE(same_intrinsics(back.intrinsics, depth.intrinsics));
  EXPECT_EQ(back.frame_id, "camera");
  EXPECT_EQ(back.stamp, depth.stamp);
}

TEST(Ros2Image, Depth32FWithNaNRoundTrips) {
  DepthImage depth;
  depth.depth = cv::Mat(3, 5, CV_32FC1);
  for (int i = 0; i < 15; ++i) depth.depth.at<float>(i / 5, i % 5) = i % 4 ? 0.5f * i : kNaN;
  depth.intrinsics = {300, 300, 2, 1.5};
  const OwnedImageWithInfo msg = depth_to_ros(depth);
  EXPECT_EQ(std::string(msg.image->encoding), "32FC1");
  EXPECT_TRUE(same_mat(depth_from_ros(*msg.image, *msg.info).depth, depth.depth));
}

TEST(Ros2Image, DepthAtAnotherScaleIsWrittenInMetres) {
  DepthImage depth;
  depth.depth = cv::Mat(2, 2, CV_16UC1, cv::Scalar(0));
  depth.depth.at<std::uint16_t>(0, 1) = 5000;
  depth.depth_scale = 5000;  // TUM's 1/5000 m
  depth.intrinsics = {1, 1, 0, 0};
  const OwnedImageWithInfo msg = depth_to_ros(depth);
  EXPECT_EQ(std::string(msg.image->encoding), "32FC1");
  const DepthImage back = depth_from_ros(*msg.image, *msg.info);
  EXPECT_EQ(back.depth.at<float>(0, 1), 1.0f);
  EXPECT_EQ(back.depth.at<float>(0, 0), 0.0f);
}

TEST(Ros2Image, StepBeyondWidthIsSkipped) {
  const auto image = image_msg("16UC1", 3, 2, 10);  // 6 bytes of pixels + 4 of padding per row
  const DepthImage depth = depth_from_ros(*image, *camera_info(3, 2));
  ASSERT_EQ(depth.depth.size(), cv::Size(3, 2));
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 3; ++u) {
      std::uint16_t expected;
      std::memcpy(&expected, image->data._buffer + v * 10 + u * 2, 2);
      EXPECT_EQ(depth.depth.at<std::uint16_t>(v, u), expected);
    }
  EXPECT_EQ(depth.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(depth.intrinsics.fy, 526);
}

TEST(Ros2Image, ColorRgbBecomesBgrAndBgrRoundTrips) {
  const auto rgb = image_msg("rgb8", 2, 2, 8);  // 6 bytes + 2 padding per row
  const ColorImage color = color_from_ros(*rgb, *camera_info(2, 2));
  ASSERT_EQ(color.image.type(), CV_8UC3);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 2; ++u)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(color.image.at<cv::Vec3b>(v, u)[c], rgb->data._buffer[v * 8 + u * 3 + (2 - c)]);

  const OwnedImageWithInfo msg = color_to_ros(color);
  EXPECT_EQ(std::string(msg.image->encoding), "bgr8");
  EXPECT_EQ(msg.image->step, 6u);
  const ColorImage back = color_from_ros(*msg.image, *msg.info);
  EXPECT_TRUE(same_mat(back.image, color.image));
  EXPECT_EQ(back.stamp, color.stamp);
  EXPECT_TRUE(same_intrinsics(back.intrinsics, color.intrinsics));
}

TEST(Ros2Image, BadImagesRefusedClearly) {
  const auto info = camera_info(4, 2);
  expect_refused([&] { depth_from_ros(*image_msg("mono16", 4, 2, 8), *info); },
                 "depth encoding 'mono16', expected 16UC1 (mm) or 32FC1 (m)");
  expect_refused([&] { color_from_ros(*image_msg("bgra8", 4, 2, 16), *info); },
                 "colour encoding 'bgra8', expected rgb8 or bgr8");
  expect_refused([&] { depth_from_ros(*image_msg("16UC1", 4, 2, 8, 1), *info); },
                 "is_bigendian = 1 for 16UC1");
  expect_refused([&] { depth_from_ros(*image_msg("32FC1", 4, 2, 12), *info); },
                 "step 12 is below width 4 × 4 bytes");
  {
    auto image = image_msg("16UC1", 4, 2, 8);
    image->data._length = 15;
    expect_refused([&] { depth_from_ros(*image, *info); },
                   "data holds 15 bytes, expected step 8 × height 2 = 16");
  }
  expect_refused([&] { depth_from_ros(*image_msg("16UC1", 4, 2, 8), *camera_info(640, 480)); },
                 "size 640 × 480 differs from the image's 4 × 2");
  {
    auto uncalibrated = camera_info(4, 2);
    uncalibrated->k[0] = 0;
    expect_refused([&] { depth_from_ros(*image_msg("16UC1", 4, 2, 8), *uncalibrated); },
                   "uncalibrated");
  }
  // 8-bit data has no byte order: is_bigendian does not matter for bgr8.
  EXPECT_NO_THROW(color_from_ros(*image_msg("bgr8", 4, 2, 12, 1), *info));
  ColorImage gray;
  gray.image = cv::Mat(2, 2, CV_8UC1);
  EXPECT_THROW(color_to_ros(gray), Error);
}

// ---- Imu, Odometry, JointState, PoseStamped -------------------------------------------------

TEST(Ros2Imu, OneSample) {
  OwnedImu msg;
  msg->header.stamp = ros_time(100, 5000000);
  set_string(msg->header.frame_id, "imu_link");
  msg->angular_velocity = {0.1, -0.2, 0.3};
  msg->linear_acceleration = {0.0, 0.5, 9.81};
  const ImuSamples imu = imu_from_ros(*msg);
  ASSERT_EQ(imu.samples.size(), 1u);
  EXPECT_EQ(imu.samples[0].stamp, 100.005);
  EXPECT_EQ(imu.to, 100.005);
  EXPECT_EQ(imu.frame_id, "imu_link");
  EXPECT_EQ(imu.samples[0].angular_velocity, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(imu.samples[0].linear_acceleration, Eigen::Vector3d(0.0, 0.5, 9.81));
  msg->linear_acceleration.y = std::nan("");
  expect_refused([&] { imu_from_ros(*msg); }, "linear_acceleration.y is nan");
}

TEST(Ros2Odometry, OneSampleWithTwistAndCovariances) {
  OwnedOdometry msg;
  msg->header.stamp = ros_time(50, 250000000);
  set_string(msg->header.frame_id, "odom");
  set_string(msg->child_frame_id, "base_link");
  msg->pose.pose.position = {1, 2, 3};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  msg->pose.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  for (int i = 0; i < 36; ++i) {
    msg->pose.covariance[i] = i;
    msg->twist.covariance[i] = 100 + i;
  }
  msg->twist.twist.linear = {0.5, 0, 0};
  msg->twist.twist.angular = {0, 0, 0.1};
  const Odometry odom = odometry_from_ros(*msg);
  ASSERT_EQ(odom.samples.size(), 1u);
  const OdometrySample& s = odom.samples[0];
  EXPECT_EQ(odom.frame_id, "odom");
  EXPECT_EQ(odom.child_frame_id, "base_link");
  EXPECT_EQ(s.stamp, 50.25);
  EXPECT_TRUE(s.has_pose);
  EXPECT_TRUE(s.has_twist);
  EXPECT_TRUE(s.pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(s.pose.linear().isApprox(q.toRotationMatrix(), 1e-12));
  EXPECT_EQ(s.pose_covariance(1, 2), 8);  // row-major: row 1, column 2 is element 8
  EXPECT_EQ(s.twist_covariance(5, 0), 130);
  EXPECT_EQ(s.linear, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(s.angular, Eigen::Vector3d(0, 0, 0.1));
  msg->pose.pose.orientation = {0, 0, 0, 0};
  expect_refused([&] { odometry_from_ros(*msg); }, "pose.orientation has norm 0");
  msg->pose.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  msg->twist.covariance[7] = std::numeric_limits<double>::infinity();
  expect_refused([&] { odometry_from_ros(*msg); }, "twist.covariance[7] is inf");
}

OwnedJointState joint_state(std::uint32_t names, std::uint32_t positions, std::uint32_t velocities) {
  OwnedJointState msg;
  msg->header.stamp = ros_time(7, 0);
  resize_sequence(msg->name, names);
  for (std::uint32_t i = 0; i < names; ++i) set_string(msg->name._buffer[i], "j" + std::to_string(i));
  resize_sequence(msg->position, positions);
  for (std::uint32_t i = 0; i < positions; ++i) msg->position._buffer[i] = 0.1 * i;
  resize_sequence(msg->velocity, velocities);
  return msg;
}

TEST(Ros2JointState, NamesAndPositions) {
  const JointState q = joint_state_from_ros(*joint_state(3, 3, 3));
  EXPECT_EQ(q.names, (std::vector<std::string>{"j0", "j1", "j2"}));
  EXPECT_EQ(q.positions, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(q.stamp, 7.0);
  EXPECT_NO_THROW(joint_state_from_ros(*joint_state(3, 3, 0)));  // no velocities: allowed
  expect_refused([] { joint_state_from_ros(*joint_state(3, 2, 0)); },
                 "2 positions for 3 names, expected one per name");
  expect_refused([] { joint_state_from_ros(*joint_state(3, 3, 2)); },
                 "2 velocities for 3 names, expected one per name or none");
  {
    auto msg = joint_state(2, 2, 0);
    set_string(msg->name._buffer[1], "j0");
    expect_refused([&] { joint_state_from_ros(*msg); }, "joint 'j0' appears twice");
  }
  {
    auto msg = joint_state(2, 2, 2);
    msg->velocity._buffer[1] = std::nan("");
    expect_refused([&] { joint_state_from_ros(*msg); }, "velocity of 'j1' is nan");
  }
}

TEST(Ros2PoseStamped, RoundTripsAndRefusesNonFinite) {
  Pose pose;
  pose.world_from_sensor = Eigen::Translation3d(0.5, -1, 1.75) *
                           Eigen::AngleAxisd(-0.4, Eigen::Vector3d(1, 2, 3).normalized());
  pose.frame_id = "world";
  pose.sensor_frame_id = "camera";
  pose.stamp = 1700000000.125;
  const OwnedPoseStamped msg = pose_to_ros(pose);
  EXPECT_EQ(std::string(msg->header.frame_id), "world");
  EXPECT_EQ(msg->header.stamp.nanosec, 125000000u);
  const Pose back = pose_from_ros(*msg, "camera");
  EXPECT_TRUE(back.world_from_sensor.isApprox(pose.world_from_sensor, 1e-12));
  EXPECT_EQ(back.frame_id, "world");
  EXPECT_EQ(back.sensor_frame_id, "camera");
  EXPECT_EQ(back.stamp, pose.stamp);

  OwnedPoseStamped bad = pose_to_ros(pose);
  bad->pose.position.z = std::numeric_limits<double>::infinity();
  expect_refused([&] { pose_from_ros(*bad, "camera"); }, "pose.position.z is inf");
  Pose nan_pose = pose;
  nan_pose.world_from_sensor.translation().x() = std::nan("");
  EXPECT_THROW(pose_to_ros(nan_pose), Error);
}

TEST(Ros2Owned, MoveTransfersOwnership) {
  OwnedPointCloud2 a = cloud_to_ros(organized_cloud_with_nan());
  const std::uint8_t* data = a->data._buffer;
  OwnedPointCloud2 b(std::move(a));
  EXPECT_EQ(b->data._buffer, data);
  EXPECT_EQ(a->data._buffer, nullptr);  // NOLINT(bugprone-use-after-move): the point of the test
  a = std::move(b);
  EXPECT_EQ(a->data._buffer, data);
}

}  // namespace
}  // namespace plexus::ros2
