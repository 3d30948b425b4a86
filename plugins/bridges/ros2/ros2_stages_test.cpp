// ros2_stages_test.cpp — the plexus_ros2 stages through StageHarness, against plain Cyclone
// readers and writers in the test (dds.hpp's thin layer, not the stages' code), on the loopback
// configuration and a domain of this process (dds_loopback.hpp). Every take and every match
// wait has a time-out, message counts are fixed: nothing can hang.
//
// The stages create the domain from `cyclonedds_config: loopback`; the test's participant is
// made after the harness on the same domain without a configuration, so it joins that domain,
// and is destroyed before the harness (declared after it).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "conversions_nav.hpp"
#include "conversions_sensor.hpp"
#include "dds.hpp"
#include "dds_loopback.hpp"
#include "message.hpp"
#include "plexus/diagnostics.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"
#include "ros2_stages_testing.hpp"

namespace plexus::ros2 {
namespace {

using plexus::testing::StageHarness;
using namespace std::chrono_literals;

constexpr auto kTake = std::chrono::milliseconds(3000);

std::string common(std::uint32_t domain, const std::string& topic, const std::string& qos) {
  return "topic: " + topic + ", qos: " + qos + ", domain: " + std::to_string(domain) +
         ", cyclonedds_config: loopback";
}

Cloud make_cloud(double stamp, float offset, const std::string& frame) {
  Cloud cloud;
  cloud.frame_id = frame;
  cloud.stamp = stamp;
  for (int i = 0; i < 4; ++i)
    cloud.points.push_back(pcl::PointXYZ(offset + 0.5f * i, -1.25f * i, 2.0f + i));
  cloud.points.width = 4;
  cloud.points.height = 1;
  return cloud;
}

Pose make_pose(double stamp, double x, const std::string& frame) {
  Pose pose;
  pose.frame_id = frame;
  pose.sensor_frame_id = "camera";
  pose.stamp = stamp;
  pose.world_from_sensor = Eigen::Translation3d(x, 2.0, -0.5) *
                           Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  return pose;
}

void expect_same_points(const Cloud& a, const Cloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].x, b.points[i].x) << i;
    EXPECT_EQ(a.points[i].y, b.points[i].y) << i;
    EXPECT_EQ(a.points[i].z, b.points[i].z) << i;
  }
}

TEST(Ros2Stages, SinksPublishCloudAndPoseReadByPlainReaders) {
  const std::uint32_t domain = unique_test_domain();
  const std::string cloud_topic = unique_test_topic("sink_cloud");
  const std::string pose_topic = unique_test_topic("sink_pose");
  StageHarness cloud_out("ros2_cloud_out",
                         "{" + common(domain, cloud_topic, "reliable") +
                             ", wait_for_subscribers: 1, subscriber_timeout: 5, "
                             "frame_map: ['world:map']}");
  StageHarness pose_out("ros2_pose_out", "{" + common(domain, pose_topic, "reliable") +
                                             ", wait_for_subscribers: 1, subscriber_timeout: 5}");
  Participant test_side(domain);
  Reader<sensor_msgs_msg_dds__PointCloud2_> clouds(test_side, cloud_topic,
                                                   sensor_msgs_msg_dds__PointCloud2__desc,
                                                   QosProfile::reliable);
  Reader<geometry_msgs_msg_dds__PoseStamped_> poses(test_side, pose_topic,
                                                    geometry_msgs_msg_dds__PoseStamped__desc,
                                                    QosProfile::reliable);

  const Cloud sent = make_cloud(1234.5, 0.25f, "world");
  const Pose pose = make_pose(1234.5, 1.5, "world");
  cloud_out.set_input("cloud", sent);
  cloud_out.run();
  pose_out.set_input("pose", pose);
  pose_out.run();

  auto cloud_msg = clouds.take(kTake);
  ASSERT_TRUE(cloud_msg.has_value()) << "no PointCloud2 on " << clouds.dds_topic();
  EXPECT_EQ(get_string((*cloud_msg)->header.frame_id), "map");  // frame_map applied
  EXPECT_EQ((*cloud_msg)->header.stamp.sec, 1234);
  EXPECT_EQ((*cloud_msg)->header.stamp.nanosec, 500000000u);
  expect_same_points(cloud_from_ros(**cloud_msg).cloud, sent);

  auto pose_msg = poses.take(kTake);
  ASSERT_TRUE(pose_msg.has_value()) << "no PoseStamped on " << poses.dds_topic();
  EXPECT_EQ(get_string((*pose_msg)->header.frame_id), "world");  // no frame_map: unchanged
  EXPECT_DOUBLE_EQ((*pose_msg)->pose.position.x, 1.5);
  EXPECT_DOUBLE_EQ((*pose_msg)->pose.position.y, 2.0);
  EXPECT_DOUBLE_EQ((*pose_msg)->pose.position.z, -0.5);
  EXPECT_NEAR((*pose_msg)->pose.orientation.z, std::sin(0.15), 1e-12);
  EXPECT_NEAR((*pose_msg)->pose.orientation.w, std::cos(0.15), 1e-12);
  EXPECT_EQ(cloud_out.results().counters().at("published"), 1);
  EXPECT_EQ(cloud_out.results().summaries().at("dds_topic"),
            plexus::Results::Summary("rt" + cloud_topic));
}

TEST(Ros2Stages, SinkWaitingForAbsentSubscriberIsAnError) {
  const std::uint32_t domain = unique_test_domain();
  StageHarness out("ros2_pose_out", "{" + common(domain, unique_test_topic("nobody"), "reliable") +
                                        ", wait_for_subscribers: 1, subscriber_timeout: 0.2}");
  out.set_input("pose", make_pose(1.0, 0.0, "world"));
  EXPECT_THROW(out.run(), plexus::Error);
}

// reliable_keep_all: the end of the run (finish) waits for the subscriber's acknowledgements,
// so a split pipeline's publishing process cannot exit with its last frames in flight; other
// QoS do not wait.
TEST(Ros2Stages, KeepAllSinkFinishesOnceEverythingWasAcknowledged) {
  const std::uint32_t domain = unique_test_domain();
  const std::string topic = unique_test_topic("keep_all");
  StageHarness out("ros2_pose_out", "{" + common(domain, topic, "reliable_keep_all") +
                                        ", wait_for_subscribers: 1, subscriber_timeout: 5}");
  StageHarness plain("ros2_pose_out", "{" + common(domain, unique_test_topic("plain"), "reliable") +
                                          "}");
  Participant test_side(domain);
  Reader<geometry_msgs_msg_dds__PoseStamped_> poses(
      test_side, topic, geometry_msgs_msg_dds__PoseStamped__desc, QosProfile::reliable_keep_all);
  for (int i = 0; i < 3; ++i) {
    out.set_input("pose", make_pose(10.0 + i, 0.5 * i, "world"));
    out.run();
  }
  out.finish();
  EXPECT_EQ(std::get<std::string>(out.results().summaries().at("acknowledged")), "all");
  for (int i = 0; i < 3; ++i) {
    auto msg = poses.take(kTake);
    ASSERT_TRUE(msg.has_value()) << "pose " << i << " of 3";
    EXPECT_EQ((*msg)->header.stamp.sec, 10 + i);
  }
  plain.set_input("pose", make_pose(1.0, 0.0, "world"));
  plain.run();
  plain.finish();
  EXPECT_EQ(plain.results().summaries().count("acknowledged"), 0u);
}

TEST(Ros2Stages, MarkersKeepTheirTrackerAcrossFrames) {
  const std::uint32_t domain = unique_test_domain();
  const std::string topic = unique_test_topic("markers");
  StageHarness out("ros2_markers_out", "{" + common(domain, topic, "reliable") +
                                           ", wait_for_subscribers: 1, subscriber_timeout: 5}");
  Participant test_side(domain);
  Reader<visualization_msgs_msg_dds__MarkerArray_> markers(
      test_side, topic, visualization_msgs_msg_dds__MarkerArray__desc, QosProfile::reliable);

  Obstacles two;
  two.stamp = 5.0;
  for (std::int64_t id : {3, 7}) {
    Obstacle o;
    o.id = id;
    o.state = ObstacleState::real;
    o.point_ssvs.push_back({Eigen::Vector3d(1.0 * id, 0.0, 0.5), 0.2});
    two.objects.push_back(o);
  }
  Obstacles one = two;
  one.stamp = 5.1;
  one.objects.pop_back();  // obstacle 7 died

  out.set_input("obstacles", two);
  out.run();
  out.set_input("obstacles", one);
  out.run();

  auto first = markers.take(kTake);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ((*first)->markers._length, 2u);
  auto second = markers.take(kTake);
  ASSERT_TRUE(second.has_value());
  ASSERT_EQ((*second)->markers._length, 2u);  // obstacle 3 again, DELETE for obstacle 7
  int deletes = 0;
  for (std::uint32_t i = 0; i < (*second)->markers._length; ++i) {
    const auto& m = (*second)->markers._buffer[i];
    if (m.action == visualization_msgs_msg_dds__Marker_Constants_DELETE) {
      ++deletes;
      EXPECT_EQ(m.id, marker_id(7, 0));
    } else {
      EXPECT_EQ(m.id, marker_id(3, 0));
    }
  }
  EXPECT_EQ(deletes, 1);
}

// ros2_topic_in with a cloud and a pose topic of this process, and the test's plain writers on
// both (the harness first: its configuration creates the domain the writers join).
struct SourceUnderTest {
  SourceUnderTest(const std::string& name, const std::string& pair_timeout)
      : domain(unique_test_domain()),
        cloud_topic(unique_test_topic(name + "_cloud")),
        pose_topic(unique_test_topic(name + "_pose")),
        in("ros2_topic_in", "{" + common(domain, cloud_topic, "reliable") + ", pose_topic: " +
                                pose_topic + ", pose_qos: reliable, timeout: 0.5, pair_timeout: " +
                                pair_timeout + "}"),
        test_side(domain),
        clouds(test_side, cloud_topic, sensor_msgs_msg_dds__PointCloud2__desc,
               QosProfile::reliable),
        poses(test_side, pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
              QosProfile::reliable) {}
  std::uint32_t domain;
  std::string cloud_topic, pose_topic;
  StageHarness in;
  Participant test_side;
  Writer<sensor_msgs_msg_dds__PointCloud2_> clouds;
  Writer<geometry_msgs_msg_dds__PoseStamped_> poses;
};

// The source fed by plain writers: three clouds and their poses (the poses written first, one
// extra pose for a stamp no cloud has), paired by exact stamp; then no cloud ends the stream.
TEST(Ros2Stages, SourcePairsCloudsWithPosesByStampThenTimesOut) {
  SourceUnderTest side("src", "2");
  StageHarness& in = side.in;
  auto& clouds = side.clouds;
  auto& poses = side.poses;
  ASSERT_TRUE(clouds.wait_for_readers(1, 5s));
  ASSERT_TRUE(poses.wait_for_readers(1, 5s));

  const double stamps[3] = {100.0, 100.125, 100.25};
  poses.write(*pose_to_ros(make_pose(99.875, 9.0, "map")));  // no cloud: discarded
  for (int i = 0; i < 3; ++i) poses.write(*pose_to_ros(make_pose(stamps[i], i, "map")));
  for (int i = 0; i < 3; ++i)
    clouds.write(*cloud_to_ros(make_cloud(stamps[i], 10.0f * i, "camera_depth_optical_frame")));

  for (int i = 0; i < 3; ++i) {
    in.run();
    ASSERT_FALSE(in.ended()) << "tick " << i;
    const auto cloud = in.output<Cloud>("cloud");
    const auto pose = in.output<Pose>("pose");
    EXPECT_EQ(cloud->stamp, stamps[i]);
    EXPECT_EQ(pose->stamp, stamps[i]);
    EXPECT_EQ(in.stamp(), std::optional<double>(stamps[i]));
    EXPECT_EQ(cloud->frame_id, "camera");  // *_optical_frame -> camera by default
    EXPECT_EQ(pose->frame_id, "world");    // map -> world
    EXPECT_DOUBLE_EQ(pose->world_from_sensor.translation().x(), i);
    expect_same_points(*cloud, make_cloud(stamps[i], 10.0f * i, ""));
  }
  const auto start = std::chrono::steady_clock::now();
  in.run();
  EXPECT_TRUE(in.ended());
  EXPECT_GE(std::chrono::steady_clock::now() - start, 450ms);
  EXPECT_EQ(in.results().counters().count("dropped"), 0u);
}

// Ctrl-C while the source waits: the stop request ends the stream (the wait is sliced), with
// the reason in its summary. A source that ignored it would end 30 s later by its timeout, and
// its summary would say so.
TEST(Ros2Stages, StopRequestEndsTheSourcesWait) {
  const std::uint32_t domain = unique_test_domain();
  StageHarness in("ros2_topic_in", "{" + common(domain, unique_test_topic("stop"), "reliable") +
                                       ", timeout: 30}");
  in.request_stop();
  in.run();
  EXPECT_TRUE(in.ended());
  const auto& summaries = in.results().summaries();
  ASSERT_EQ(summaries.count("end"), 1u);
  EXPECT_NE(std::get<std::string>(summaries.at("end")).find("stopped"), std::string::npos);
}

// Ctrl-C while a sink waits for its subscriber: nothing is published and it is no error (the
// run is ending), where the same wait timing out (after 30 s) is one.
TEST(Ros2Stages, StopRequestEndsTheSinksWaitForSubscribers) {
  const std::uint32_t domain = unique_test_domain();
  StageHarness out("ros2_pose_out", "{" + common(domain, unique_test_topic("stop_out"), "reliable") +
                                        ", wait_for_subscribers: 1, subscriber_timeout: 30}");
  out.set_input("pose", make_pose(1.0, 0.0, "world"));
  out.request_stop();
  EXPECT_NO_THROW(out.run());
  EXPECT_EQ(out.results().counters().count("published"), 0u);
}

TEST(Ros2Stages, SourceCountsRefusedAndUnpairedMessages) {
  SourceUnderTest side("refused", "0.2");
  StageHarness& in = side.in;
  auto& clouds = side.clouds;
  auto& poses = side.poses;
  ASSERT_TRUE(clouds.wait_for_readers(1, 5s));
  ASSERT_TRUE(poses.wait_for_readers(1, 5s));

  auto big_endian = cloud_to_ros(make_cloud(1.0, 0.0f, "camera"));
  big_endian->is_bigendian = true;
  clouds.write(*big_endian);                                     // refused
  clouds.write(*cloud_to_ros(make_cloud(2.0, 0.0f, "camera")));  // no pose for it:
  poses.write(*pose_to_ros(make_pose(2.5, 8.0, "world")));       // same sec, not its stamp
  poses.write(*pose_to_ros(make_pose(3.0, 4.0, "world")));
  clouds.write(*cloud_to_ros(make_cloud(3.0, 0.0f, "camera")));

  in.run();
  ASSERT_FALSE(in.ended());
  EXPECT_EQ(in.output<Cloud>("cloud")->stamp, 3.0);
  EXPECT_DOUBLE_EQ(in.output<Pose>("pose")->world_from_sensor.translation().x(), 4.0);
  EXPECT_EQ(in.results().counters().at("received"), 3);
  EXPECT_EQ(in.results().counters().at("dropped"), 2);
  const auto& reason = std::get<std::string>(in.results().summaries().at("dropped_reason"));
  EXPECT_NE(reason.find("within pair_timeout"), std::string::npos) << reason;

  // The refusal alone, without pairing: its reason is the conversion's.
  const std::uint32_t domain2 = unique_test_domain();
  const std::string topic2 = unique_test_topic("refused_only");
  StageHarness alone("ros2_topic_in", "{" + common(domain2, topic2, "reliable") + ", timeout: 0.3}");
  Participant side2(domain2);
  Writer<sensor_msgs_msg_dds__PointCloud2_> w2(side2, topic2,
                                               sensor_msgs_msg_dds__PointCloud2__desc,
                                               QosProfile::reliable);
  ASSERT_TRUE(w2.wait_for_readers(1, 5s));
  w2.write(*big_endian);
  alone.run();
  EXPECT_TRUE(alone.ended());
  EXPECT_EQ(alone.results().counters().at("dropped"), 1);
  const auto& why = std::get<std::string>(alone.results().summaries().at("dropped_reason"));
  EXPECT_NE(why.find("big"), std::string::npos) << why;
}

// An epoch stamp's nanoseconds do not survive double seconds (message.hpp); a sink publishing
// what the source received in this process sends the exact Time back.
TEST(Ros2Stages, ReceivedStampsArePublishedBackExactly) {
  SourceUnderTest side("exact", "2");
  ASSERT_TRUE(side.clouds.wait_for_readers(1, 5s));
  ASSERT_TRUE(side.poses.wait_for_readers(1, 5s));
  const std::string out_cloud_topic = unique_test_topic("exact_cloud_out");
  const std::string out_tf_topic = unique_test_topic("exact_tf_out");
  StageHarness cloud_out("ros2_cloud_out",
                         "{" + common(side.domain, out_cloud_topic, "reliable") +
                             ", wait_for_subscribers: 1, subscriber_timeout: 5}");
  StageHarness tf_out("ros2_tf_out", "{" + common(side.domain, out_tf_topic, "reliable") +
                                         ", wait_for_subscribers: 1, subscriber_timeout: 5}");
  Reader<sensor_msgs_msg_dds__PointCloud2_> clouds_back(
      side.test_side, out_cloud_topic, sensor_msgs_msg_dds__PointCloud2__desc,
      QosProfile::reliable);
  Reader<tf2_msgs_msg_dds__TFMessage_> tf_back(side.test_side, out_tf_topic,
                                               tf2_msgs_msg_dds__TFMessage__desc,
                                               QosProfile::reliable);

  const RosTime exact{1700000000, 123456789};
  auto pose = pose_to_ros(make_pose(1.0, 1.0, "map"));
  pose->header.stamp = exact;
  auto cloud = cloud_to_ros(make_cloud(1.0, 0.0f, "camera"));
  cloud->header.stamp = exact;
  side.poses.write(*pose);
  side.clouds.write(*cloud);
  side.in.run();
  ASSERT_FALSE(side.in.ended());
  // The stage holds the nanoseconds, which a double near 1.7e9 s cannot.
  ASSERT_EQ(side.in.output<Cloud>("cloud")->stamp.nanoseconds(), 1700000000123456789);
  ASSERT_EQ(side.in.output<Pose>("pose")->stamp, side.in.output<Cloud>("cloud")->stamp);

  cloud_out.set_input("cloud", side.in.output<Cloud>("cloud"));
  cloud_out.run();
  tf_out.set_input("pose", side.in.output<Pose>("pose"));
  tf_out.run();
  auto cloud_msg = clouds_back.take(kTake);
  ASSERT_TRUE(cloud_msg.has_value());
  EXPECT_EQ((*cloud_msg)->header.stamp.sec, exact.sec);
  EXPECT_EQ((*cloud_msg)->header.stamp.nanosec, exact.nanosec);
  auto tf_msg = tf_back.take(kTake);
  ASSERT_TRUE(tf_msg.has_value());
  ASSERT_EQ((*tf_msg)->transforms._length, 1u);
  EXPECT_EQ((*tf_msg)->transforms._buffer[0].header.stamp.nanosec, exact.nanosec);
  EXPECT_EQ(get_string((*tf_msg)->transforms._buffer[0].header.frame_id), "world");
  EXPECT_EQ(get_string((*tf_msg)->transforms._buffer[0].child_frame_id), "camera");
}

// The contract's check throws the ParamError; validation reports it at the parameter's place
// as a PipelineError "parameter '<name>' = <value>: ...", before any DDS entity exists.
TEST(Ros2Stages, BadTopicOrQosIsAParamErrorAtConfigure) {
  const auto& param_of = param_error_of;
  EXPECT_EQ(param_of("ros2_cloud_out", "{topic: relative/name, cyclonedds_config: loopback}"),
            "topic");
  EXPECT_EQ(param_of("ros2_cloud_out", "{topic: /a//b}"), "topic");
  EXPECT_EQ(param_of("ros2_pose_out", "{topic: /pose, qos: fastest}"), "qos");
  EXPECT_EQ(param_of("ros2_topic_in", "{topic: /points, pose_topic: 'pose x'}"), "pose_topic");
  EXPECT_EQ(param_of("ros2_topic_in", "{topic: /points, pose_qos: latched}"), "pose_qos");
  EXPECT_EQ(param_of("ros2_topic_in", "{topic: /points, cyclonedds_config: /no/such.xml}"),
            "cyclonedds_config");
  EXPECT_EQ(param_of("ros2_tf_out", "{topic: /tf, frame_map: ['no_colon']}"), "frame_map");
}

}  // namespace
}  // namespace plexus::ros2
