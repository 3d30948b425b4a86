// tests/pipelines/ros2_lola_test.cpp — pipelines/ros2_lola.yaml end to end across processes
// (issue 13): this program is an independent ROS 2 node written with the plain Cyclone DDS C
// API and the idlc-generated C types only (no plexus conversion, no dds.hpp), so an IDL or
// conversion mistake cannot pass on both sides. It publishes recorded Lola frames as
// sensor_msgs/PointCloud2 (x y z FLOAT32 packed by hand) + geometry_msgs/PoseStamped with equal
// stamps, the real `plexus run` consumes them in a child process, and this program receives the
// visualization_msgs/MarkerArray and checks it against the JSONL of the same run; that JSONL
// must equal the one of a one-process run of the same chain fed from the files
// (lola_recording.yaml). The child inherits PLEXUS_PLUGIN_PATH from ctest.

#include <csignal>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "dds_loopback.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "plexus/testing/gtest.hpp"
#include "pose_file.hpp"
#include "process.hpp"
#include "sensor_msgs/msg/PointCloud2.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const fs::path kSource = PLEXUS_TEST_SOURCE_DIR;
const fs::path kRecording = kSource / ".." / "shared" / "data" / "lola_recording";

// 8 frames: the 4 recorded ones twice (as lola_recording.yaml loops them), so obstacles become
// real on the 6th (noc_real 5) and the last 3 MarkerArrays carry markers.
constexpr int kFrames = 8;
constexpr int kFiles = 4;
// Stamps i / 10 s: sec 0, nanosec i * 1e8, which the file source's rate_hz 10 gives exactly.
constexpr std::uint32_t kNanosecPerFrame = 100000000u;
constexpr double kTolerance = 1e-4;  // m

constexpr std::uint8_t kFloat32 = 7;  // sensor_msgs/PointField FLOAT32
constexpr std::int32_t kSphere = 2, kCylinder = 3, kAdd = 0;
constexpr std::uint32_t kMarkerBlock = 1024, kLineSlots = 256;

struct Frame {
  std::vector<std::uint8_t> data;  // x y z float32 little endian, point_step 12
  std::uint32_t width = 0, height = 0;
  Eigen::Isometry3d world_from_camera;
};

bool wait_until(const std::function<bool()>& done, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

std::vector<nlohmann::json> read_jsonl(const fs::path& file) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

dds_qos_t* reliable_keep_all() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return qos;
}

struct ReceivedMarker {
  std::int32_t id, type, action;
  Eigen::Vector3d position, scale;
};
struct ReceivedArray {
  std::vector<ReceivedMarker> markers;
  std::int32_t sec = -1;
  std::uint32_t nanosec = 0;
};

void expect_marker(const std::map<std::int32_t, ReceivedMarker>& by_id, std::int64_t id,
                   std::int32_t type, const Eigen::Vector3d& position, double diameter,
                   const std::string& what) {
  const auto it = by_id.find(static_cast<std::int32_t>(id));
  ASSERT_NE(it, by_id.end()) << what << ": no ADD marker with id " << id;
  EXPECT_EQ(it->second.type, type) << what;
  EXPECT_LT((it->second.position - position).norm(), kTolerance)
      << what << ": marker at " << it->second.position.transpose() << ", JSONL "
      << position.transpose();
  EXPECT_NEAR(it->second.scale.x(), diameter, kTolerance) << what;
  EXPECT_NEAR(it->second.scale.y(), diameter, kTolerance) << what;
}

Eigen::Vector3d vec(const nlohmann::json& a) {
  return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

TEST(Ros2Lola, IndependentPublisherToMarkerArrayMatchesTheJsonl) {
  if (!fs::exists(kRecording / "params.txt"))
    GTEST_SKIP() << "the Lola recording is absent: " << kRecording;

  // The recorded frames and their poses, read here with PCL and the lepp3 reader.
  const auto rows = plexus::sources::read_lepp3_params(kRecording / "params.txt");
  std::vector<Frame> files(kFiles);
  for (int f = 0; f < kFiles; ++f) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    char name[32];
    std::snprintf(name, sizeof name, "cloud_%04d.pcd", f);
    ASSERT_EQ(pcl::io::loadPCDFile(fs::path(kRecording / name).string(), cloud), 0) << name;
    Frame& frame = files[static_cast<std::size_t>(f)];
    frame.width = cloud.width;
    frame.height = cloud.height;
    frame.data.resize(cloud.size() * 12);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float xyz[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
      std::memcpy(&frame.data[i * 12], xyz, 12);  // little endian on this machine
    }
    bool found = false;
    for (const auto& row : rows)
      if (row.frame_num == f) {
        frame.world_from_camera = row.pose.world_from_camera;
        found = true;
      }
    ASSERT_TRUE(found) << "params.txt has no row for frame " << f;
  }

  const plexus::testing::ScratchDir scratch;
  const std::uint32_t domain = plexus::ros2::unique_test_domain();
  const std::string points_topic = plexus::ros2::unique_test_topic("points");
  const std::string pose_topic = plexus::ros2::unique_test_topic("pose");
  const std::string markers_topic = plexus::ros2::unique_test_topic("obstacles");
  const std::string tf_topic = plexus::ros2::unique_test_topic("tf");

  // This node: its own participant on the loopback configuration.
  const dds_entity_t dom = dds_create_domain(domain, plexus::ros2::loopback_config().c_str());
  ASSERT_GT(dom, 0) << dds_strretcode(dom);
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(participant, 0) << dds_strretcode(participant);
  struct Cleanup {
    dds_entity_t dom;
    ~Cleanup() { dds_delete(dom); }
  } cleanup{dom};
  dds_qos_t* qos = reliable_keep_all();
  const dds_entity_t cloud_topic = dds_create_topic(
      participant, &sensor_msgs_msg_dds__PointCloud2__desc, ("rt" + points_topic).c_str(),
      nullptr, nullptr);
  const dds_entity_t pose_dds_topic = dds_create_topic(
      participant, &geometry_msgs_msg_dds__PoseStamped__desc, ("rt" + pose_topic).c_str(),
      nullptr, nullptr);
  const dds_entity_t markers_dds_topic = dds_create_topic(
      participant, &visualization_msgs_msg_dds__MarkerArray__desc,
      ("rt" + markers_topic).c_str(), nullptr, nullptr);
  const dds_entity_t cloud_writer = dds_create_writer(participant, cloud_topic, qos, nullptr);
  const dds_entity_t pose_writer = dds_create_writer(participant, pose_dds_topic, qos, nullptr);
  const dds_entity_t markers_reader =
      dds_create_reader(participant, markers_dds_topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(cloud_writer, 0);
  ASSERT_GT(pose_writer, 0);
  ASSERT_GT(markers_reader, 0);

  const fs::path out = scratch.path() / "ros2";
  const std::string d = std::to_string(domain);
  plexus::test::ChildProcess child(plexus::test::start_process(
      {PLEXUS_EXE, "run", (kSource / "pipelines" / "ros2_lola.yaml").string(), "--out",
       out.string(), "--quiet",
       "--set", "source.topic=" + points_topic, "--set", "source.pose_topic=" + pose_topic,
       "--set", "source.qos=reliable_keep_all", "--set", "source.pose_qos=reliable_keep_all",
       "--set", "source.timeout=3", "--set", "markers.topic=" + markers_topic,
       "--set", "markers.qos=reliable_keep_all", "--set", "markers.wait_for_subscribers=1",
       "--set", "tf.topic=" + tf_topic,
       "--set", "source.domain=" + d, "--set", "markers.domain=" + d, "--set", "tf.domain=" + d,
       "--set", "source.cyclonedds_config=loopback", "--set", "markers.cyclonedds_config=loopback",
       "--set", "tf.cyclonedds_config=loopback"}));

  // Publish only once the pipeline's readers matched (nothing lost to discovery).
  auto matched = [](dds_entity_t writer) {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer, &s) == DDS_RETCODE_OK &&
           s.current_count >= 1;
  };
  ASSERT_TRUE(wait_until([&] { return matched(cloud_writer) && matched(pose_writer); },
                         std::chrono::seconds(30)))
      << "plexus run's subscriptions did not match within 30 s";

  char camera_frame[] = "camera_depth_optical_frame";
  char map_frame[] = "map";
  char field_names[3][2] = {"x", "y", "z"};
  for (int i = 0; i < kFrames; ++i) {
    const Frame& frame = files[static_cast<std::size_t>(i % kFiles)];
    const builtin_interfaces_msg_dds__Time_ stamp{
        0, static_cast<std::uint32_t>(i) * kNanosecPerFrame};

    geometry_msgs_msg_dds__PoseStamped_ pose{};
    pose.header.stamp = stamp;
    pose.header.frame_id = map_frame;
    const Eigen::Vector3d t = frame.world_from_camera.translation();
    const Eigen::Quaterniond q(frame.world_from_camera.rotation());
    pose.pose.position = {t.x(), t.y(), t.z()};
    pose.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    ASSERT_EQ(dds_write(pose_writer, &pose), DDS_RETCODE_OK) << "pose " << i;

    sensor_msgs_msg_dds__PointField_ fields[3];
    for (std::uint32_t k = 0; k < 3; ++k) fields[k] = {field_names[k], 4 * k, kFloat32, 1};
    sensor_msgs_msg_dds__PointCloud2_ cloud{};
    cloud.header.stamp = stamp;
    cloud.header.frame_id = camera_frame;
    cloud.height = frame.height;
    cloud.width = frame.width;
    cloud.fields = {3, 3, fields, false};
    cloud.is_bigendian = false;
    cloud.point_step = 12;
    cloud.row_step = 12 * frame.width;
    cloud.data = {static_cast<std::uint32_t>(frame.data.size()),
                  static_cast<std::uint32_t>(frame.data.size()),
                  const_cast<std::uint8_t*>(frame.data.data()), false};
    cloud.is_dense = false;
    ASSERT_EQ(dds_write(cloud_writer, &cloud), DDS_RETCODE_OK) << "cloud " << i;
  }

  // One MarkerArray per frame (empty ones too), bounded in count and time.
  std::vector<ReceivedArray> arrays;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (static_cast<int>(arrays.size()) < kFrames && Clock::now() < deadline) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(markers_reader, samples, info, 1, 1);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (info[0].valid_data) {
      const auto* msg = static_cast<const visualization_msgs_msg_dds__MarkerArray_*>(samples[0]);
      ReceivedArray a;
      for (std::uint32_t k = 0; k < msg->markers._length; ++k) {
        const auto& m = msg->markers._buffer[k];
        if (k == 0) {
          a.sec = m.header.stamp.sec;
          a.nanosec = m.header.stamp.nanosec;
        }
        EXPECT_STREQ(m.header.frame_id, "map");
        a.markers.push_back(
            {m.id, m.type, m.action,
             Eigen::Vector3d(m.pose.position.x, m.pose.position.y, m.pose.position.z),
             Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z)});
      }
      arrays.push_back(std::move(a));
    }
    dds_return_loan(markers_reader, samples, n);
  }
  bool killed = false;
  const auto result = child.wait_for(std::chrono::seconds(30), killed);
  ASSERT_FALSE(killed) << "plexus run did not end within 30 s: killed";
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ASSERT_EQ(static_cast<int>(arrays.size()), kFrames) << "MarkerArrays received";

  const auto lines = read_jsonl(out / "obstacles.jsonl");
  ASSERT_EQ(static_cast<int>(lines.size()), kFrames);
  int markers_checked = 0;
  for (int i = 0; i < kFrames; ++i) {
    const auto& line = lines[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(line["stamp"].get<double>(), i / 10.0);
    std::map<std::int32_t, ReceivedMarker> adds;
    for (const auto& m : arrays[static_cast<std::size_t>(i)].markers)
      if (m.action == kAdd) adds.emplace(m.id, m);
    if (!adds.empty()) {
      EXPECT_EQ(arrays[static_cast<std::size_t>(i)].sec, 0);
      EXPECT_EQ(arrays[static_cast<std::size_t>(i)].nanosec,
                static_cast<std::uint32_t>(i) * kNanosecPerFrame);
    }
    std::size_t expected = 0;
    for (const auto& o : line["obstacles"]) {
      const std::int64_t block = (o["id"].get<std::int64_t>() % (1 << 21)) * kMarkerBlock;
      std::int64_t point = 0, segment = 0;
      for (const auto& part : o["parts"]) {
        const std::string what = "frame " + std::to_string(i) + " obstacle " +
                                 std::to_string(o["id"].get<std::int64_t>());
        const double r = part["radius"];
        if (part["shape"] == "point") {
          expect_marker(adds, block + point++, kSphere, vec(part["center"]), 2 * r, what);
          expected += 1;
        } else {
          const Eigen::Vector3d p1 = vec(part["p1"]), p2 = vec(part["p2"]);
          const std::int64_t slot = block + kLineSlots + 3 * segment++;
          expect_marker(adds, slot, kCylinder, (p1 + p2) / 2, 2 * r, what + " cylinder");
          EXPECT_NEAR(adds[static_cast<std::int32_t>(slot)].scale.z(),
                      std::max((p2 - p1).norm(), 1e-4), kTolerance);
          expect_marker(adds, slot + 1, kSphere, p1, 2 * r, what + " p1");
          expect_marker(adds, slot + 2, kSphere, p2, 2 * r, what + " p2");
          expected += 3;
        }
      }
    }
    EXPECT_EQ(adds.size(), expected) << "frame " << i << ": ADD markers vs JSONL parts";
    markers_checked += static_cast<int>(expected);
  }
  EXPECT_GT(markers_checked, 0) << "no real obstacle in the run: nothing compared";

  // The same chain in one process, fed from the files (lola_recording.yaml's source with the
  // same stamps i / 10 s): the obstacles must be the same bytes.
  const fs::path reference = scratch.path() / "files";
  const auto ref = plexus::test::run_process(
      {PLEXUS_EXE, "run", (kSource / "pipelines" / "lola_recording.yaml").string(), "--out",
       reference.string(), "--quiet", "--set", "frames=" + std::to_string(kFrames), "--set",
       "source.rate_hz=10", "--set", "pictures.enabled=false"});
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  EXPECT_EQ(plexus::test::file_contents(out / "obstacles.jsonl"),
            plexus::test::file_contents(reference / "obstacles.jsonl"))
      << "the DDS run's obstacles differ from the one-process run's";
  std::cout << "ros2_lola: " << arrays.size() << " MarkerArrays, " << markers_checked
            << " markers checked against the JSONL\n";
}

// Ctrl-C while the source waits for its first cloud (timeout 600 s): the stop request reaches
// the sliced DDS wait, the stream ends, the sinks finish and the CLI exits 130 — well before the
// 20 s this test waits (it kills the child and fails past that).
TEST(Ros2Lola, CtrlCEndsTheSourcesWaitForACloud) {
  const plexus::testing::ScratchDir scratch;
  const std::uint32_t domain = plexus::ros2::unique_test_domain();
  const std::string points_topic = plexus::ros2::unique_test_topic("points_stop");
  const std::string d = std::to_string(domain);

  const dds_entity_t dom = dds_create_domain(domain, plexus::ros2::loopback_config().c_str());
  ASSERT_GT(dom, 0) << dds_strretcode(dom);
  struct Cleanup {
    dds_entity_t dom;
    ~Cleanup() { dds_delete(dom); }
  } cleanup{dom};
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(participant, 0) << dds_strretcode(participant);
  const std::string dds_topic = "rt" + points_topic;
  const dds_entity_t topic = dds_create_topic(participant, &sensor_msgs_msg_dds__PointCloud2__desc,
                                              dds_topic.c_str(), nullptr, nullptr);
  ASSERT_GT(topic, 0) << dds_strretcode(topic);
  const dds_entity_t writer = dds_create_writer(participant, topic, nullptr, nullptr);
  ASSERT_GT(writer, 0) << dds_strretcode(writer);

  plexus::test::Process started = plexus::test::start_process(
      {PLEXUS_EXE, "run", (kSource / "pipelines" / "ros2_lola.yaml").string(), "--out",
       (scratch.path() / "out").string(), "--quiet",
       "--set", "source.topic=" + points_topic, "--set", "source.timeout=600",
       "--set", "source.domain=" + d, "--set", "markers.domain=" + d, "--set", "tf.domain=" + d,
       "--set", "source.cyclonedds_config=loopback", "--set", "markers.cyclonedds_config=loopback",
       "--set", "tf.cyclonedds_config=loopback"});
  const pid_t pid = started.pid;
  plexus::test::ChildProcess child(std::move(started));
  // The source's reader exists once it matches this writer: the run is waiting for a cloud.
  ASSERT_TRUE(wait_until(
      [&] {
        dds_publication_matched_status_t st{};
        return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK &&
               st.current_count >= 1;
      },
      std::chrono::seconds(30)))
      << "plexus run's subscription did not match within 30 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGINT);
  bool killed = false;
  const auto result = child.wait_for(std::chrono::seconds(20), killed);
  ASSERT_FALSE(killed) << "Ctrl-C did not end the run within 20 s (the source's wait ignored it)";
  EXPECT_EQ(result.exit_code, 130) << result.err;
}

}  // namespace
