// ros2_topic_in_test.cpp — ros2_topic_in's inputs beyond the PointCloud2 trigger (issue 13): the
// depth-image trigger with its CameraInfo and colour image, IMU / odometry / joint-state batches,
// the pose from /tf; each end to end through StageHarness, fed by the test's plain Cyclone
// writers (dds.hpp) on the loopback configuration, a domain and topics of this process, every
// wait bounded. Writers are reliable and the test waits for their acknowledgements before it
// ticks the stage, so what "arrived before the tick" is known, not raced.
//
// The stage creates the domain from `cyclonedds_config: loopback`; the test's participant joins
// it afterwards (declared after the harness, destroyed before it).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "conversions_nav.hpp"
#include "conversions_sensor.hpp"
#include "dds.hpp"
#include "dds_loopback.hpp"
#include "message.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "plexus/types/robot.hpp"
#include "ros2_stages_testing.hpp"

namespace plexus::ros2 {
namespace {

using plexus::testing::StageHarness;
using namespace std::chrono_literals;

constexpr auto kMatch = 5s;
constexpr auto kAcks = 5s;

RosTime ros_time(std::int32_t sec, std::uint32_t nanosec) {
  RosTime t{};
  t.sec = sec;
  t.nanosec = nanosec;
  return t;
}

// The test's writers are reliable: wait_for_acks then knows the stage's reader has the samples.
template <class Msg>
Writer<Msg> writer(const Participant& participant, const std::string& topic) {
  return Writer<Msg>(participant, topic, MessageDescriptor<Msg>::get(), QosProfile::reliable);
}

// The harness's parameters: loopback, this process's domain, reliable trigger, short time-outs.
std::string source_params(std::uint32_t domain, const std::string& topic, const std::string& more) {
  return "{topic: " + topic + ", qos: reliable, domain: " + std::to_string(domain) +
         ", cyclonedds_config: loopback, timeout: 0.5, pair_timeout: 0.3, " + more + "}";
}

// A 4 × 3 depth image in millimetres (value 1000 + 10 v + u) with its CameraInfo, `frame` and
// `stamp` on both.
OwnedImageWithInfo depth_message(const RosTime& stamp, const std::string& frame) {
  DepthImage depth;
  depth.depth = cv::Mat(3, 4, CV_16UC1);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 4; ++u)
      depth.depth.at<std::uint16_t>(v, u) = std::uint16_t(1000 + 10 * v + u);
  depth.depth_scale = 1000;
  depth.intrinsics = {500.0, 510.0, 1.5, 1.0};
  depth.frame_id = frame;
  OwnedImageWithInfo msg = depth_to_ros(depth);
  msg.image->header.stamp = msg.info->header.stamp = stamp;
  return msg;
}

// A 4 × 3 rgb8 image whose pixel (u, v) is (r, g, b) = (u, v, 200 + stamp.nanosec / 1e8).
OwnedImage rgb_message(const RosTime& stamp, const std::string& frame) {
  ColorImage color;
  color.image = cv::Mat(3, 4, CV_8UC3);
  const auto blue = std::uint8_t(200 + stamp.nanosec / 100000000u);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 4; ++u)  // stored as if bgr8, then relabelled rgb8: byte 0 is red
      color.image.at<cv::Vec3b>(v, u) = cv::Vec3b(std::uint8_t(u), std::uint8_t(v), blue);
  color.intrinsics = {500.0, 510.0, 1.5, 1.0};
  color.frame_id = frame;
  OwnedImageWithInfo msg = color_to_ros(color);
  set_string(msg.image->encoding, "rgb8");
  msg.image->header.stamp = stamp;
  return std::move(msg.image);
}

struct DepthSourceUnderTest {
  explicit DepthSourceUnderTest(const std::string& name)
      : domain(unique_test_domain()),
        depth_topic(unique_test_topic(name + "_depth")),
        info_topic(unique_test_topic(name + "_info")),
        color_topic(unique_test_topic(name + "_color")),
        in("ros2_topic_in",
           source_params(domain, depth_topic,
                         "trigger: depth, camera_info_topic: " + info_topic +
                             ", color_topic: " + color_topic)),
        test_side(domain),
        depths(writer<sensor_msgs_msg_dds__Image_>(test_side, depth_topic)),
        infos(writer<sensor_msgs_msg_dds__CameraInfo_>(test_side, info_topic)),
        colors(writer<sensor_msgs_msg_dds__Image_>(test_side, color_topic)) {}

  void matched() {
    ASSERT_TRUE(depths.wait_for_readers(1, kMatch));
    ASSERT_TRUE(infos.wait_for_readers(1, kMatch));
    ASSERT_TRUE(colors.wait_for_readers(1, kMatch));
  }
  // The frame of `stamp`: CameraInfo and colour first, the depth image (the trigger) last.
  void publish(const RosTime& stamp) {
    const OwnedImageWithInfo depth = depth_message(stamp, "camera_depth_optical_frame");
    infos.write(*depth.info);
    colors.write(*rgb_message(stamp, "camera_color_optical_frame"));
    depths.write(*depth.image);
  }
  void acked() {
    ASSERT_TRUE(infos.wait_for_acks(kAcks));
    ASSERT_TRUE(colors.wait_for_acks(kAcks));
    ASSERT_TRUE(depths.wait_for_acks(kAcks));
  }
  std::string dropped_reason() {
    return std::get<std::string>(in.results().summaries().at("dropped_reason"));
  }

  std::uint32_t domain;
  std::string depth_topic, info_topic, color_topic;
  StageHarness in;
  Participant test_side;
  Writer<sensor_msgs_msg_dds__Image_> depths;
  Writer<sensor_msgs_msg_dds__CameraInfo_> infos;
  Writer<sensor_msgs_msg_dds__Image_> colors;
};

// Depth + CameraInfo + rgb8 colour paired by exact stamp (epoch stamps one nanosecond apart
// from an unpaired CameraInfo), values, intrinsics, channel order and frames checked.
TEST(Ros2TopicIn, DepthTriggerPairsCameraInfoAndColourByStamp) {
  DepthSourceUnderTest side("depth_ok");
  ASSERT_NO_FATAL_FAILURE(side.matched());
  const RosTime first = ros_time(1700000000, 100000000);
  const RosTime second = ros_time(1700000000, 200000000);
  // A CameraInfo one nanosecond before the first frame's stamp, with another focal length:
  // never paired (matching by the double stamp would pair it: both become the same double).
  const RosTime just_before = ros_time(1700000000, 99999999);
  ASSERT_EQ(stamp_from_ros(just_before).seconds(), stamp_from_ros(first).seconds());
  OwnedImageWithInfo near = depth_message(just_before, "x");
  near.info->k[0] = 999.0;
  side.infos.write(*near.info);
  side.publish(first);
  side.publish(second);
  ASSERT_NO_FATAL_FAILURE(side.acked());

  for (const RosTime& stamp : {first, second}) {
    side.in.run();
    ASSERT_FALSE(side.in.ended());
    const auto depth = side.in.output<DepthImage>("depth");
    const auto color = side.in.output<ColorImage>("color");
    EXPECT_EQ(depth->stamp, stamp_from_ros(stamp));
    EXPECT_EQ(color->stamp, stamp_from_ros(stamp));
    ASSERT_EQ(depth->depth.type(), CV_16UC1);
    ASSERT_EQ(depth->depth.size(), cv::Size(4, 3));
    EXPECT_EQ(depth->depth.at<std::uint16_t>(2, 3), 1023);
    EXPECT_EQ(depth->depth_scale, 1000);
    EXPECT_EQ(depth->intrinsics.fx, 500.0);  // not the near CameraInfo's 999
    EXPECT_EQ(depth->intrinsics.fy, 510.0);
    EXPECT_EQ(depth->intrinsics.cx, 1.5);
    EXPECT_EQ(color->intrinsics.fy, 510.0);
    EXPECT_EQ(depth->frame_id, "camera");  // *_optical_frame -> camera
    EXPECT_EQ(color->frame_id, "camera");
    ASSERT_EQ(color->image.size(), cv::Size(4, 3));
    // rgb8 (r, g, b) = (u, v, blue) read into BGR: (blue, v, u).
    const std::uint8_t blue = std::uint8_t(200 + stamp.nanosec / 100000000u);
    EXPECT_EQ(color->image.at<cv::Vec3b>(1, 2), cv::Vec3b(blue, 1, 2));
  }
  EXPECT_EQ(side.in.results().counters().count("dropped"), 0u);
  side.in.run();
  EXPECT_TRUE(side.in.ended());
  const auto& end = std::get<std::string>(side.in.results().summaries().at("end"));
  EXPECT_NE(end.find("no depth image"), std::string::npos) << end;
}

// Each bad input is a counted drop with its reason, then the next good frame is delivered.
TEST(Ros2TopicIn, BadDepthFramesAreCountedDrops) {
  DepthSourceUnderTest side("depth_bad");
  ASSERT_NO_FATAL_FAILURE(side.matched());
  std::int32_t sec = 10;
  // Publishes one bad frame (made by `spoil` from a good one), then a good frame, ticks once.
  auto bad_then_good = [&](auto spoil) {
    OwnedImageWithInfo depth = depth_message(ros_time(sec, 0), "camera");
    OwnedImage color = rgb_message(ros_time(sec, 0), "camera");
    const bool send_info = spoil(depth, color);
    if (send_info) side.infos.write(*depth.info);
    side.colors.write(*color);
    side.depths.write(*depth.image);
    ++sec;
    side.publish(ros_time(sec, 0));
    EXPECT_NO_FATAL_FAILURE(side.acked());
    side.in.run();
    EXPECT_FALSE(side.in.ended());
    EXPECT_EQ(side.in.output<DepthImage>("depth")->stamp, double(sec)) << "the good frame";
    ++sec;
    return side.dropped_reason();
  };
  const std::string encoding = bad_then_good([](OwnedImageWithInfo& d, OwnedImage&) {
    set_string(d.image->encoding, "mono16");
    return true;
  });
  EXPECT_NE(encoding.find("depth encoding 'mono16'"), std::string::npos) << encoding;
  const std::string short_data = bad_then_good([](OwnedImageWithInfo& d, OwnedImage&) {
    d.image->data._length -= 1;  // one byte short of step × height
    return true;
  });
  EXPECT_NE(short_data.find("expected step"), std::string::npos) << short_data;
  const std::string no_info = bad_then_good([](OwnedImageWithInfo&, OwnedImage&) { return false; });
  EXPECT_NE(no_info.find("no sensor_msgs/CameraInfo"), std::string::npos) << no_info;
  EXPECT_NE(no_info.find("stamped 14.000000000 within pair_timeout"), std::string::npos) << no_info;
  const std::string bad_color = bad_then_good([](OwnedImageWithInfo&, OwnedImage& c) {
    set_string(c->encoding, "yuv422");
    return true;
  });
  EXPECT_NE(bad_color.find("colour encoding 'yuv422'"), std::string::npos) << bad_color;
  const std::string uncalibrated = bad_then_good([](OwnedImageWithInfo& d, OwnedImage&) {
    d.info->k[0] = 0.0;
    return true;
  });
  EXPECT_NE(uncalibrated.find("uncalibrated"), std::string::npos) << uncalibrated;
  EXPECT_EQ(side.in.results().counters().at("dropped"), 5);
  EXPECT_EQ(side.in.results().counters().at("received"), 10);
}

OwnedPointCloud2 cloud_message(const RosTime& stamp) {
  Cloud cloud;
  cloud.frame_id = "camera";
  cloud.points.push_back(pcl::PointXYZ(1.0f, 2.0f, 3.0f));
  cloud.points.width = 1;
  cloud.points.height = 1;
  OwnedPointCloud2 msg = cloud_to_ros(cloud);
  msg->header.stamp = stamp;
  return msg;
}

OwnedImu imu_message(const RosTime& stamp, double value) {
  OwnedImu msg;
  msg->header.stamp = stamp;
  set_string(msg->header.frame_id, "imu_link");
  msg->angular_velocity = {value, 0.0, 0.0};
  msg->linear_acceleration = {0.0, 0.0, 9.81};
  msg->orientation.w = 1.0;
  return msg;
}

OwnedOdometry odometry_message(const RosTime& stamp, double x) {
  OwnedOdometry msg;
  msg->header.stamp = stamp;
  set_string(msg->header.frame_id, "odom");
  set_string(msg->child_frame_id, "base_link");
  msg->pose.pose.position = {x, 0.0, 0.0};
  msg->pose.pose.orientation.w = 1.0;
  msg->twist.twist.linear = {0.5, 0.0, 0.0};
  return msg;
}

OwnedJointState joint_message(const RosTime& stamp, double position) {
  OwnedJointState msg;
  msg->header.stamp = stamp;
  resize_sequence(msg->name, 2);
  set_string(msg->name._buffer[0], "left_s0");
  set_string(msg->name._buffer[1], "left_s1");
  resize_sequence(msg->position, 2);
  msg->position._buffer[0] = position;
  msg->position._buffer[1] = -position;
  return msg;
}

std::vector<double> imu_values(const ImuSamples& imu) {
  std::vector<double> values;
  for (const ImuSample& s : imu.samples) values.push_back(s.angular_velocity.x());
  return values;
}

// Three ticks on a cloud trigger; IMU, odometry and joint states arrive before, between and
// after them, one late, one refused.
TEST(Ros2TopicIn, BatchesWhatArrivedSinceTheLastTick) {
  const std::uint32_t domain = unique_test_domain();
  const std::string cloud_topic = unique_test_topic("batch_cloud");
  const std::string imu_topic = unique_test_topic("batch_imu");
  const std::string odom_topic = unique_test_topic("batch_odom");
  const std::string joints_topic = unique_test_topic("batch_joints");
  StageHarness in("ros2_topic_in",
                  source_params(domain, cloud_topic,
                                "imu_topic: " + imu_topic + ", odometry_topic: " + odom_topic +
                                    ", joint_states_topic: " + joints_topic +
                                    ", batch_qos: reliable"));
  Participant test_side(domain);
  const auto clouds = writer<sensor_msgs_msg_dds__PointCloud2_>(test_side, cloud_topic);
  const auto imu = writer<sensor_msgs_msg_dds__Imu_>(test_side, imu_topic);
  const auto odom = writer<nav_msgs_msg_dds__Odometry_>(test_side, odom_topic);
  const auto joints = writer<sensor_msgs_msg_dds__JointState_>(test_side, joints_topic);
  for (const WriterBase* w : std::vector<const WriterBase*>{&clouds, &imu, &odom, &joints})
    ASSERT_TRUE(w->wait_for_readers(1, kMatch)) << w->dds_topic();
  // Ticks once everything written is in the stage's readers; the tick must not end the stream.
  auto tick = [&] {
    for (const WriterBase* w : std::vector<const WriterBase*>{&imu, &odom, &joints, &clouds})
      ASSERT_TRUE(w->wait_for_acks(kAcks)) << w->dds_topic();
    in.run();
    ASSERT_FALSE(in.ended());
  };

  // Before tick 1 (cloud at 1 s): IMU 0.8, 1.0, 0.9 (out of order), 1.1 (after the cloud);
  // odometry 0.5, 1.0; joints 0.7, 0.99, 1.2; one IMU with a NaN.
  imu.write(*imu_message(ros_time(0, 800000000), 8));
  imu.write(*imu_message(ros_time(1, 0), 10));
  imu.write(*imu_message(ros_time(0, 900000000), 9));
  imu.write(*imu_message(ros_time(1, 100000000), 11));
  auto broken = imu_message(ros_time(0, 950000000), 0);
  broken->angular_velocity.y = std::nan("");
  imu.write(*broken);
  odom.write(*odometry_message(ros_time(0, 500000000), 0.5));
  odom.write(*odometry_message(ros_time(1, 0), 1.0));
  joints.write(*joint_message(ros_time(0, 700000000), 0.7));
  joints.write(*joint_message(ros_time(0, 990000000), 0.99));
  joints.write(*joint_message(ros_time(1, 200000000), 1.2));
  clouds.write(*cloud_message(ros_time(1, 0)));
  ASSERT_NO_FATAL_FAILURE(tick());
  {
    const auto samples = in.output<ImuSamples>("imu");
    EXPECT_EQ(imu_values(*samples), (std::vector<double>{8, 9, 10}));  // stamp order, ≤ 1 s
    EXPECT_EQ(samples->to, 1.0);
    EXPECT_EQ(samples->from, -std::numeric_limits<double>::infinity());  // the first tick
    EXPECT_EQ(samples->frame_id, "imu_link");
    EXPECT_EQ(samples->samples[1].stamp, 0.9);
    const auto odometry = in.output<Odometry>("odometry");
    ASSERT_EQ(odometry->samples.size(), 2u);
    EXPECT_EQ(odometry->samples[1].pose.translation().x(), 1.0);
    EXPECT_TRUE(odometry->samples[1].has_twist);
    EXPECT_EQ(odometry->samples[1].linear.x(), 0.5);
    EXPECT_EQ(odometry->frame_id, "world");  // odom -> world by default
    EXPECT_EQ(odometry->child_frame_id, "base_link");
    const auto q = in.output<JointState>("joints");
    EXPECT_EQ(q->stamp, 0.99);  // the newest stamped up to the cloud, not 1.2
    EXPECT_EQ(q->position("left_s1"), std::optional<double>(-0.99));
    EXPECT_EQ(in.results().counters().at("imu_dropped"), 1);
  }

  // Before tick 2 (cloud at 2 s): IMU 1.5 and a late 0.97 (stamped before tick 1); no odometry.
  imu.write(*imu_message(ros_time(1, 500000000), 15));
  imu.write(*imu_message(ros_time(0, 970000000), 9.7));
  clouds.write(*cloud_message(ros_time(2, 0)));
  ASSERT_NO_FATAL_FAILURE(tick());
  {
    const auto samples = in.output<ImuSamples>("imu");
    EXPECT_EQ(imu_values(*samples), (std::vector<double>{9.7, 11, 15}));
    EXPECT_EQ(samples->from, 1.0);
    EXPECT_EQ(samples->to, 2.0);
    EXPECT_EQ(in.results().counters().at("imu_late"), 1);
    const auto odometry = in.output<Odometry>("odometry");
    EXPECT_TRUE(odometry->samples.empty());
    EXPECT_EQ(odometry->frame_id, "world");  // the frames of the last samples seen
    EXPECT_EQ(odometry->from, 1.0);
    EXPECT_EQ(in.output<JointState>("joints")->stamp, 1.2);  // held over from before tick 1
  }

  // Tick 3: nothing arrived: an empty IMU batch and no joint state.
  clouds.write(*cloud_message(ros_time(3, 0)));
  ASSERT_NO_FATAL_FAILURE(tick());
  EXPECT_TRUE(in.output<ImuSamples>("imu")->samples.empty());
  EXPECT_FALSE(in.has_output("joints"));
  EXPECT_EQ(in.results().counters().at("ticks_without_joints"), 1);
  EXPECT_EQ(in.results().counters().count("dropped"), 0u);
}

// tf2_msgs/TFMessage with the transforms of several frames; the stage takes parent -> child (or
// the inverse of child -> parent) of the cloud's exact stamp.
Owned<tf2_msgs_msg_dds__TFMessage_> tf_message(
    const std::vector<std::tuple<std::string, std::string, RosTime, double>>& transforms) {
  std::vector<Pose> poses;
  for (const auto& [parent, child, stamp, x] : transforms) {
    Pose pose;
    pose.frame_id = parent;
    pose.sensor_frame_id = child;
    pose.world_from_sensor = Eigen::Translation3d(x, 1.0, 0.0) *
                             Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
    poses.push_back(pose);
  }
  auto msg = to_tf_message(poses);
  for (std::size_t i = 0; i < transforms.size(); ++i)
    msg->transforms._buffer[i].header.stamp = std::get<2>(transforms[i]);
  return msg;
}

TEST(Ros2TopicIn, PoseFromTfByExactStamp) {
  const std::uint32_t domain = unique_test_domain();
  const std::string cloud_topic = unique_test_topic("tf_cloud");
  const std::string tf_topic = unique_test_topic("tf");
  StageHarness in("ros2_topic_in",
                  source_params(domain, cloud_topic,
                                "tf_topic: " + tf_topic + ", tf_parent: odom, " +
                                    "tf_child: camera_link, pose_qos: reliable"));
  Participant test_side(domain);
  const auto clouds = writer<sensor_msgs_msg_dds__PointCloud2_>(test_side, cloud_topic);
  const auto tf = writer<tf2_msgs_msg_dds__TFMessage_>(test_side, tf_topic);
  ASSERT_TRUE(clouds.wait_for_readers(1, kMatch));
  ASSERT_TRUE(tf.wait_for_readers(1, kMatch));

  const RosTime t1 = ros_time(1700000000, 123456789);
  const RosTime t1_before = ros_time(1700000000, 123456788);
  ASSERT_EQ(stamp_from_ros(t1_before).seconds(), stamp_from_ros(t1).seconds());  // the same double
  const RosTime t2 = ros_time(1700000001, 0);
  const RosTime t3 = ros_time(1700000002, 0);
  // Unrelated frames, the pair one nanosecond before t1 (never paired), the pair at t1.
  tf.write(*tf_message(
      {{"base_link", "camera_link", t1, 7.0}, {"odom", "camera_link", t1_before, 9.0}}));
  tf.write(*tf_message({{"odom", "camera_link", t1, 2.0}}));
  // At t2 only the inverse transform camera_link -> odom.
  tf.write(*tf_message({{"camera_link", "odom", t2, 3.0}}));
  // A NaN transform for the pair: refused, counted, not a crash.
  auto broken = tf_message({{"odom", "camera_link", t3, 0.0}});
  broken->transforms._buffer[0].transform.translation.y = std::nan("");
  tf.write(*broken);
  clouds.write(*cloud_message(t1));
  clouds.write(*cloud_message(t2));
  clouds.write(*cloud_message(t3));  // no transform of its stamp: dropped after pair_timeout
  ASSERT_TRUE(tf.wait_for_acks(kAcks));
  ASSERT_TRUE(clouds.wait_for_acks(kAcks));

  in.run();
  ASSERT_FALSE(in.ended());
  const auto first = in.output<Pose>("pose");
  EXPECT_DOUBLE_EQ(first->world_from_sensor.translation().x(), 2.0);
  EXPECT_EQ(first->frame_id, "world");  // odom -> world
  EXPECT_EQ(first->sensor_frame_id, "camera_link");
  EXPECT_EQ(first->stamp, in.output<Cloud>("cloud")->stamp);

  in.run();
  ASSERT_FALSE(in.ended());
  const auto second = in.output<Pose>("pose");
  const Eigen::Isometry3d forward =
      Eigen::Translation3d(3.0, 1.0, 0.0) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(second->world_from_sensor.isApprox(forward.inverse(Eigen::Isometry), 1e-12));
  EXPECT_EQ(second->frame_id, "world");
  EXPECT_EQ(second->sensor_frame_id, "camera_link");

  in.run();  // the cloud at t3 has no valid transform: dropped; then nothing: the end
  EXPECT_TRUE(in.ended());
  EXPECT_EQ(in.results().counters().at("dropped"), 1);
  EXPECT_EQ(in.results().counters().at("poses_dropped"), 1);
  const auto& reason = std::get<std::string>(in.results().summaries().at("dropped_reason"));
  EXPECT_NE(reason.find("no transform odom -> camera_link"), std::string::npos) << reason;
}

// Contradictions between the new parameters are ParamErrors on the right parameter, reported
// when the pipeline is validated (before any DDS entity exists).
TEST(Ros2TopicIn, InputParamsAreCheckedAtConfigure) {
  auto param_of = [](const std::string& yaml) { return param_error_of("ros2_topic_in", yaml); };
  EXPECT_EQ(param_of("{topic: /d, trigger: laser}"), "trigger");
  EXPECT_EQ(param_of("{topic: /d, trigger: depth}"), "camera_info_topic");
  EXPECT_EQ(param_of("{topic: /d, trigger: depth, camera_info_topic: 'a b'}"), "camera_info_topic");
  EXPECT_EQ(param_of("{topic: /p, color_topic: /c}"), "color_topic");
  EXPECT_EQ(param_of("{topic: /p, tf_parent: odom}"), "tf_child");
  EXPECT_EQ(param_of("{topic: /p, tf_child: camera}"), "tf_parent");
  EXPECT_EQ(param_of("{topic: /p, pose_topic: /pose, tf_parent: odom, tf_child: camera}"),
            "pose_topic");
  EXPECT_EQ(param_of("{topic: /p, tf_topic: tf, tf_parent: odom, tf_child: camera}"), "tf_topic");
  EXPECT_EQ(param_of("{topic: /p, imu_topic: /imu/}"), "imu_topic");
  EXPECT_EQ(param_of("{topic: /p, odometry_topic: odom}"), "odometry_topic");
  EXPECT_EQ(param_of("{topic: /p, joint_states_topic: '/j s'}"), "joint_states_topic");
  EXPECT_EQ(param_of("{topic: /p, batch_qos: fast}"), "batch_qos");
}

}  // namespace
}  // namespace plexus::ros2
