// ros2_dds_test.cpp — the C++ layer over Cyclone DDS (issue 13): ROS 2's wire names, QoS
// profiles, and a loopback round trip of a PointCloud2 and a PoseStamped between two
// participants. All traffic stays on 127.0.0.1 (dds_loopback.hpp).
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dds.hpp"
#include "dds_loopback.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"
#include "plexus/testing/gtest.hpp"

namespace plexus::ros2 {
namespace {

using std::chrono::milliseconds;

using plexus::testing::error_of;

// One domain per test program (a configured domain exists once per process).
std::uint32_t test_domain() {
  static const std::uint32_t domain = unique_test_domain();
  return domain;
}
Participant& first_participant() {
  static Participant p(test_domain(), loopback_config());
  return p;
}

TEST(Ros2Names, TopicsGetRmwCycloneddsPrefix) {
  EXPECT_EQ(ros_topic_to_dds("/foo"), "rt/foo");
  EXPECT_EQ(ros_topic_to_dds("/camera/depth/points"), "rt/camera/depth/points");
  EXPECT_NE(error_of([] { ros_topic_to_dds("foo"); }).find("absolute"), std::string::npos);
  EXPECT_NE(error_of([] { ros_topic_to_dds("/foo/"); }).find("'/foo/'"), std::string::npos);
  EXPECT_NE(error_of([] { ros_topic_to_dds("/a//b"); }).find("empty token"), std::string::npos);
  EXPECT_NE(error_of([] { ros_topic_to_dds("/a-b"); }).find("'-'"), std::string::npos);
  EXPECT_NE(error_of([] { ros_topic_to_dds("/1a"); }).find("digit"), std::string::npos);
}

TEST(Ros2Names, TypesGetDdsModuleAndTrailingUnderscore) {
  EXPECT_EQ(ros_type_to_dds("sensor_msgs/msg/PointCloud2"), "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_NE(error_of([] { ros_type_to_dds("sensor_msgs/PointCloud2"); }).find("<package>/msg/"),
            std::string::npos);
  EXPECT_NE(error_of([] { ros_type_to_dds("/msg/X"); }).find("<package>"), std::string::npos);
}

// The generated descriptors carry the names ROS 2 nodes announce, or nothing would match.
TEST(Ros2Names, GeneratedTypesAreNamedAsRos2Does) {
  EXPECT_STREQ(sensor_msgs_msg_dds__PointCloud2__desc.m_typename,
               ros_type_to_dds("sensor_msgs/msg/PointCloud2").c_str());
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename,
               ros_type_to_dds("geometry_msgs/msg/PoseStamped").c_str());
  EXPECT_STREQ(tf2_msgs_msg_dds__TFMessage__desc.m_typename,
               ros_type_to_dds("tf2_msgs/msg/TFMessage").c_str());
  EXPECT_STREQ(visualization_msgs_msg_dds__MarkerArray__desc.m_typename,
               ros_type_to_dds("visualization_msgs/msg/MarkerArray").c_str());
  EXPECT_STREQ(nav_msgs_msg_dds__OccupancyGrid__desc.m_typename,
               ros_type_to_dds("nav_msgs/msg/OccupancyGrid").c_str());
  // ROS 2's messages have no key: one instance per topic, as rmw_cyclonedds_cpp makes them.
  EXPECT_EQ(sensor_msgs_msg_dds__PointCloud2__desc.m_nkeys, 0u);
}

TEST(Ros2Qos, ProfilesByName) {
  EXPECT_EQ(qos_profile_from_name("sensor_data"), QosProfile::sensor_data);
  EXPECT_EQ(qos_profile_from_name("default"), QosProfile::reliable);
  EXPECT_EQ(qos_profile_from_name("map"), QosProfile::map);
  EXPECT_EQ(qos_profile_from_name("reliable_keep_all"), QosProfile::reliable_keep_all);
  const std::string e = error_of([] { qos_profile_from_name("best_effort"); });
  EXPECT_NE(e.find("'best_effort'"), std::string::npos);
  EXPECT_NE(e.find("sensor_data"), std::string::npos);
}

TEST(Ros2Dds, DomainOutOfRangeIsAnError) {
  EXPECT_NE(error_of([] { Participant p(233); }).find("233"), std::string::npos);
}

TEST(Ros2Dds, BadTopicNameIsAnErrorBeforeDds) {
  EXPECT_NE(error_of([] {
              Reader<geometry_msgs_msg_dds__PoseStamped_> r(
                  first_participant(), "pose", geometry_msgs_msg_dds__PoseStamped__desc,
                  QosProfile::reliable);
            }).find("'pose'"),
            std::string::npos);
}

TEST(Ros2Dds, TakeTimesOutAndHonoursStop) {
  Reader<geometry_msgs_msg_dds__PoseStamped_> reader(
      first_participant(), unique_test_topic("silent"), geometry_msgs_msg_dds__PoseStamped__desc,
      QosProfile::reliable);
  auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.take(milliseconds(120)).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(120));

  // A stop request ends a long wait within a slice or so, not at its timeout.
  int asked = 0;
  start = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.take(std::chrono::seconds(30), [&] { return ++asked >= 2; }).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(asked, 2);
}

TEST(Ros2Dds, BestEffortWriterDoesNotMatchReliableReader) {
  // ROS 2's rule too: a reliable subscription ignores a sensor_data publisher.
  const std::string topic = unique_test_topic("qos_mismatch");
  Writer<geometry_msgs_msg_dds__PoseStamped_> writer(
      first_participant(), topic, geometry_msgs_msg_dds__PoseStamped__desc,
      QosProfile::sensor_data);
  Reader<geometry_msgs_msg_dds__PoseStamped_> reader(
      first_participant(), topic, geometry_msgs_msg_dds__PoseStamped__desc, QosProfile::reliable);
  EXPECT_FALSE(writer.wait_for_readers(1, milliseconds(300)));
}

TEST(Ros2Dds, PointCloud2AndPoseStampedRoundTrip) {
  Participant& publisher_side = first_participant();
  Participant subscriber_side(test_domain());  // a second participant on the same domain
  const std::string cloud_topic = unique_test_topic("points");
  const std::string pose_topic = unique_test_topic("pose");
  Writer<sensor_msgs_msg_dds__PointCloud2_> cloud_out(
      publisher_side, cloud_topic, sensor_msgs_msg_dds__PointCloud2__desc,
      QosProfile::reliable_keep_all);
  Writer<geometry_msgs_msg_dds__PoseStamped_> pose_out(
      publisher_side, pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
      QosProfile::reliable_keep_all);
  Reader<sensor_msgs_msg_dds__PointCloud2_> cloud_in(
      subscriber_side, cloud_topic, sensor_msgs_msg_dds__PointCloud2__desc,
      QosProfile::reliable_keep_all);
  Reader<geometry_msgs_msg_dds__PoseStamped_> pose_in(
      subscriber_side, pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
      QosProfile::reliable_keep_all);
  ASSERT_TRUE(cloud_out.wait_for_readers(1, std::chrono::seconds(5)));
  ASSERT_TRUE(pose_out.wait_for_readers(1, std::chrono::seconds(5)));
  EXPECT_TRUE(cloud_in.wait_for_writers(1, std::chrono::seconds(5)));

  constexpr int kMessages = 3;
  for (int i = 0; i < kMessages; ++i) {
    sensor_msgs_msg_dds__PointField_ fields[4] = {};
    const char* names[4] = {"x", "y", "z", "intensity"};
    for (int f = 0; f < 4; ++f) {
      fields[f].name = const_cast<char*>(names[f]);
      fields[f].offset = static_cast<std::uint32_t>(4 * f);
      fields[f].datatype = 7;
      fields[f].count = 1;
    }
    std::vector<float> values = {1.f * i, 2.f, 3.f, 10.f, -1.f, -2.f, -3.f, 20.f};
    sensor_msgs_msg_dds__PointCloud2_ cloud{};
    cloud.header.stamp.sec = 100 + i;
    cloud.header.stamp.nanosec = 999999999u;
    cloud.header.frame_id = const_cast<char*>("lidar");
    cloud.height = 1;
    cloud.width = 2;
    cloud.fields._buffer = fields;
    cloud.fields._length = cloud.fields._maximum = 4;
    cloud.point_step = 16;
    cloud.row_step = 32;
    cloud.data._buffer = reinterpret_cast<std::uint8_t*>(values.data());
    cloud.data._length = cloud.data._maximum = 32;
    cloud.is_dense = true;
    cloud_out.write(cloud);

    geometry_msgs_msg_dds__PoseStamped_ pose{};
    pose.header.stamp = cloud.header.stamp;
    pose.header.frame_id = const_cast<char*>("map");
    pose.pose.position.x = 0.1 * i;
    pose.pose.position.y = -7.25;
    pose.pose.orientation.w = 1.0;
    pose_out.write(pose);
  }

  for (int i = 0; i < kMessages; ++i) {
    auto cloud = cloud_in.take(std::chrono::seconds(5));
    ASSERT_TRUE(cloud.has_value()) << "cloud " << i;
    EXPECT_EQ((*cloud)->header.stamp.sec, 100 + i);
    EXPECT_EQ((*cloud)->header.stamp.nanosec, 999999999u);
    EXPECT_STREQ((*cloud)->header.frame_id, "lidar");
    EXPECT_EQ((*cloud)->width, 2u);
    EXPECT_EQ((*cloud)->point_step, 16u);
    ASSERT_EQ((*cloud)->fields._length, 4u);
    EXPECT_STREQ((*cloud)->fields._buffer[3].name, "intensity");
    EXPECT_EQ((*cloud)->fields._buffer[3].offset, 12u);
    ASSERT_EQ((*cloud)->data._length, 32u);
    float first_x = -1.f;
    std::memcpy(&first_x, (*cloud)->data._buffer, sizeof first_x);
    EXPECT_EQ(first_x, 1.f * i);
    EXPECT_TRUE((*cloud)->is_dense);

    auto pose = pose_in.take(std::chrono::seconds(5));
    ASSERT_TRUE(pose.has_value()) << "pose " << i;
    EXPECT_EQ((*pose)->header.stamp.sec, 100 + i);
    EXPECT_STREQ((*pose)->header.frame_id, "map");
    EXPECT_EQ((*pose)->pose.position.x, 0.1 * i);
    EXPECT_EQ((*pose)->pose.position.y, -7.25);
    EXPECT_EQ((*pose)->pose.orientation.w, 1.0);
  }
  EXPECT_FALSE(cloud_in.take(milliseconds(100)).has_value()) << "no more than was written";
}

TEST(Ros2Dds, MapProfileDeliversTheLastSampleToALateReader) {
  const std::string topic = unique_test_topic("map");
  Writer<geometry_msgs_msg_dds__PoseStamped_> writer(
      first_participant(), topic, geometry_msgs_msg_dds__PoseStamped__desc, QosProfile::map);
  for (int i = 1; i <= 3; ++i) {
    geometry_msgs_msg_dds__PoseStamped_ pose{};
    pose.header.frame_id = const_cast<char*>("map");
    pose.header.stamp.sec = i;
    writer.write(pose);
  }
  Participant late(test_domain());
  Reader<geometry_msgs_msg_dds__PoseStamped_> reader(
      late, topic, geometry_msgs_msg_dds__PoseStamped__desc, QosProfile::map);
  auto pose = reader.take(std::chrono::seconds(5));
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ((*pose)->header.stamp.sec, 3) << "keep last 1: only the newest survives";
  EXPECT_FALSE(reader.take(milliseconds(100)).has_value());
}

}  // namespace
}  // namespace plexus::ros2
