// bench/ros2_loopback_bench.cpp — what a ROS 2 topic between two processes adds per point cloud
// (issue 13: "Measure the added latency per VGA frame over loopback (median and p95) and the
// throughput"; docs/performance.md, "ROS 2 over loopback").
//
//   build/bench/ros2_loopback_bench --qos reliable_keep_all --frames 200 --rate 30
//   build/bench/ros2_loopback_bench --qos sensor_data --width 60000 --height 1
//   build/bench/ros2_loopback_bench --config bench/cyclonedds_large_samples.xml
//
// The program forks before any DDS call: the parent publishes, the child subscribes, each with
// its own participant on the loopback Cyclone configuration (dds_loopback.hpp) and a domain of
// its own, so every sample crosses 127.0.0.1 as UDP (Cyclone delivers within one process
// without the network). The cloud is the plugin's own path: a plexus Cloud -> cloud_to_ros ->
// dds_write | dds take -> cloud_from_ros -> a plexus Cloud again, as ros2_cloud_out and
// ros2_topic_in do it. The latency of a frame is from before cloud_to_ros in the parent to
// after cloud_from_ros in the child, on CLOCK_MONOTONIC (one clock for both processes); the
// send time travels in header.stamp. Two phases: latency (frames paced at --rate, so none waits
// behind another), then throughput (--throughput-frames written back to back; frames/s from
// the first write to the last conversion). The cloud is synthetic, organized, 640 x 480 by
// default (a VGA depth camera's 307 200 points, 12 bytes each on the wire), 3 % NaN.
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "conversions_sensor.hpp"
#include "dds.hpp"
#include "dds_loopback.hpp"
#include "message.hpp"
#include "plexus/types/cloud.hpp"

namespace {

using plexus::ros2::QosProfile;

struct Options {
  QosProfile qos = QosProfile::reliable_keep_all;
  int frames = 200;             // latency phase
  int throughput_frames = 200;  // throughput phase
  double rate_hz = 30.0;
  std::uint32_t width = 640, height = 480;
  std::string config;  // a Cyclone XML file; empty: loopback_config(), Cyclone's defaults
};

// One received frame, as the child saw it.
struct Arrival {
  char phase;  // 'W' warm-up, 'L' latency, 'T' throughput
  std::int32_t index;
  std::int64_t sent_ns;       // before cloud_to_ros in the parent
  std::int64_t received_ns;   // the take returned
  std::int64_t converted_ns;  // after cloud_from_ros
  std::uint32_t points;
};

constexpr int kWarmupFrames = 5;
constexpr std::chrono::seconds kMatchLimit{30};
constexpr std::chrono::seconds kQuietEnd{3};  // the child ends after this long without a frame

std::int64_t now_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "ros2_loopback_bench: %s\nusage: ros2_loopback_bench [--qos reliable_keep_all|"
               "sensor_data|reliable] [--frames N] [--throughput-frames N] [--rate HZ] "
               "[--width W] [--height H] [--config CYCLONE_XML]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage(("no value after " + flag).c_str());
    const char* value = argv[++i];
    if (flag == "--qos") o.qos = plexus::ros2::qos_profile_from_name(value);
    else if (flag == "--frames") o.frames = std::atoi(value);
    else if (flag == "--throughput-frames") o.throughput_frames = std::atoi(value);
    else if (flag == "--rate") o.rate_hz = std::atof(value);
    else if (flag == "--width") o.width = static_cast<std::uint32_t>(std::atol(value));
    else if (flag == "--height") o.height = static_cast<std::uint32_t>(std::atol(value));
    else if (flag == "--config") o.config = value;
    else usage(("unknown option " + flag).c_str());
  }
  if (o.frames < 1 || o.throughput_frames < 1 || !(o.rate_hz > 0) || o.width < 1 || o.height < 1)
    usage("frames, rate, width and height must be positive");
  return o;
}

std::string cyclone_config(const Options& o) {
  return o.config.empty() ? plexus::ros2::loopback_config() : "file://" + o.config;
}

// A floor 1.5 m below a camera looking ahead, with NaN where a depth camera sees nothing.
plexus::Cloud synthetic_cloud(std::uint32_t width, std::uint32_t height) {
  plexus::Cloud cloud;
  cloud.frame_id = "camera";
  cloud.points.resize(static_cast<std::size_t>(width) * height);
  cloud.points.width = width;
  cloud.points.height = height;
  cloud.points.is_dense = false;
  for (std::uint32_t v = 0; v < height; ++v)
    for (std::uint32_t u = 0; u < width; ++u) {
      auto& p = cloud.points[static_cast<std::size_t>(v) * width + u];
      if ((u * 7 + v * 13) % 100 < 3) {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      p.z = 1.0f + 4.0f * static_cast<float>(v) / static_cast<float>(height);
      p.x = (static_cast<float>(u) - 0.5f * static_cast<float>(width)) / 525.0f * p.z;
      p.y = 1.5f - 0.01f * static_cast<float>(u % 17);
    }
  return cloud;
}

void write_all(int fd, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n <= 0) throw std::runtime_error("pipe write failed");
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
}

bool read_all(int fd, void* data, std::size_t size) {
  auto* bytes = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, bytes, size);
    if (n <= 0) return false;
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The child: takes every cloud until kQuietEnd passes without one or the last throughput frame
// arrived, converts each as ros2_topic_in does, and sends the arrivals to the parent.
int subscribe(const Options& o, std::uint32_t domain, const std::string& topic, int to_parent) {
  plexus::ros2::Participant participant(domain, cyclone_config(o));
  plexus::ros2::Reader<sensor_msgs_msg_dds__PointCloud2_> reader(
      participant, topic, sensor_msgs_msg_dds__PointCloud2__desc, o.qos);
  if (!reader.wait_for_writers(1, kMatchLimit)) return 1;
  const char ready = 'R';
  write_all(to_parent, &ready, 1);
  std::vector<Arrival> arrivals;
  arrivals.reserve(static_cast<std::size_t>(kWarmupFrames + o.frames + o.throughput_frames));
  for (;;) {
    auto loan = reader.take(kQuietEnd);
    if (!loan) break;
    Arrival a{};
    a.received_ns = now_ns();
    const plexus::ros2::CloudWithLabels converted = plexus::ros2::cloud_from_ros(**loan);
    a.converted_ns = now_ns();
    a.sent_ns = static_cast<std::int64_t>((*loan)->header.stamp.sec) * 1000000000 +
                (*loan)->header.stamp.nanosec;
    const std::string id = plexus::ros2::get_string((*loan)->header.frame_id);
    a.phase = id.empty() ? '?' : id[0];
    a.index = id.size() > 1 ? std::atoi(id.c_str() + 1) : -1;
    a.points = static_cast<std::uint32_t>(converted.cloud.size());
    arrivals.push_back(a);
    if (a.phase == 'T' && a.index == o.throughput_frames - 1) break;
  }
  const std::uint64_t count = arrivals.size();
  write_all(to_parent, &count, sizeof count);
  write_all(to_parent, arrivals.data(), arrivals.size() * sizeof(Arrival));
  return 0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

struct Publisher {
  const plexus::Cloud& cloud;
  plexus::ros2::Writer<sensor_msgs_msg_dds__PointCloud2_>& writer;
  std::vector<double> to_ros_ms;

  void send(char phase, int index) {
    const std::int64_t t0 = now_ns();
    auto msg = plexus::ros2::cloud_to_ros(cloud);
    const std::int64_t t1 = now_ns();
    msg->header.stamp.sec = static_cast<std::int32_t>(t0 / 1000000000);
    msg->header.stamp.nanosec = static_cast<std::uint32_t>(t0 % 1000000000);
    plexus::ros2::set_string(msg->header.frame_id, phase + std::to_string(index));
    writer.write(*msg);
    if (phase == 'L') to_ros_ms.push_back(static_cast<double>(t1 - t0) / 1e6);
  }
};

int publish(const Options& o, std::uint32_t domain, const std::string& topic, int from_child,
            pid_t child) {
  const plexus::Cloud cloud = synthetic_cloud(o.width, o.height);
  plexus::ros2::Participant participant(domain, cyclone_config(o));
  plexus::ros2::Writer<sensor_msgs_msg_dds__PointCloud2_> writer(
      participant, topic, sensor_msgs_msg_dds__PointCloud2__desc, o.qos);
  char ready = 0;
  if (!writer.wait_for_readers(1, kMatchLimit) || !read_all(from_child, &ready, 1)) {
    std::fprintf(stderr, "ros2_loopback_bench: the subscriber did not match within 30 s\n");
    return 1;
  }
  Publisher pub{cloud, writer, {}};
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / o.rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kWarmupFrames + o.frames; ++i) {
    pub.send(i < kWarmupFrames ? 'W' : 'L', i - kWarmupFrames);
    next += period;
    std::this_thread::sleep_until(next);
  }
  // Let the latency phase drain before the flood starts.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::int64_t flood_start = now_ns();
  for (int i = 0; i < o.throughput_frames; ++i) pub.send('T', i);

  std::uint64_t count = 0;
  std::vector<Arrival> arrivals;
  if (read_all(from_child, &count, sizeof count)) {
    arrivals.resize(count);
    read_all(from_child, arrivals.data(), count * sizeof(Arrival));
  }
  int status = 0;
  ::waitpid(child, &status, 0);

  std::vector<double> total_ms, transport_ms, from_ros_ms;
  std::int64_t flood_end = flood_start;
  int latency_frames = 0, flood_frames = 0, wrong_size = 0;
  for (const Arrival& a : arrivals) {
    if (a.points != cloud.size()) ++wrong_size;
    if (a.phase == 'L') {
      ++latency_frames;
      total_ms.push_back(static_cast<double>(a.converted_ns - a.sent_ns) / 1e6);
      transport_ms.push_back(static_cast<double>(a.received_ns - a.sent_ns) / 1e6);
      from_ros_ms.push_back(static_cast<double>(a.converted_ns - a.received_ns) / 1e6);
    } else if (a.phase == 'T') {
      ++flood_frames;
      flood_end = std::max(flood_end, a.converted_ns);
    }
  }
  const double bytes = static_cast<double>(cloud.size()) * 12.0;
  const double flood_s = static_cast<double>(flood_end - flood_start) / 1e9;
  std::printf("qos %s, cloud %u x %u (%zu points, %.2f MB as PointCloud2), loopback, 2 "
              "processes, Cyclone configuration %s\n",
              plexus::ros2::qos_profile_name(o.qos), o.width, o.height, cloud.size(), bytes / 1e6,
              o.config.empty() ? "loopback_config()" : o.config.c_str());
  std::printf("latency, %d frames at %.0f Hz: received %d\n", o.frames, o.rate_hz, latency_frames);
  std::printf("  Cloud -> converted Cloud in the other process: median %.2f ms, p95 %.2f ms\n",
              percentile(total_ms, 0.5), percentile(total_ms, 0.95));
  std::printf("  of which cloud_to_ros median %.2f ms, until the take returned median %.2f ms "
              "(p95 %.2f), cloud_from_ros median %.2f ms\n",
              percentile(pub.to_ros_ms, 0.5), percentile(transport_ms, 0.5),
              percentile(transport_ms, 0.95), percentile(from_ros_ms, 0.5));
  std::printf("throughput, %d frames back to back: received %d in %.3f s: %.1f frames/s, "
              "%.0f MB/s\n",
              o.throughput_frames, flood_frames, flood_s,
              flood_s > 0 ? flood_frames / flood_s : 0.0,
              flood_s > 0 ? flood_frames * bytes / 1e6 / flood_s : 0.0);
  if (wrong_size > 0) std::printf("ERROR: %d clouds arrived with another size\n", wrong_size);
  const bool child_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return wrong_size == 0 && child_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // As `plexus run` keeps freed frame memory (cli/main.cpp): otherwise every cloud_to_ros pays
  // for fresh pages, which on these machines costs more than the copy.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  const Options o = parse(argc, argv);
  // Chosen before the fork, so both processes agree; no DDS entity exists yet.
  const std::uint32_t domain = plexus::ros2::unique_test_domain();
  const std::string topic = plexus::ros2::unique_test_topic("bench_points");
  int fds[2];
  if (::pipe(fds) != 0) return 1;
  const pid_t child = ::fork();
  if (child < 0) return 1;
  try {
    if (child == 0) {
      ::close(fds[0]);
      const int rc = subscribe(o, domain, topic, fds[1]);
      ::close(fds[1]);
      return rc;
    }
    ::close(fds[1]);
    return publish(o, domain, topic, fds[0], child);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ros2_loopback_bench: %s\n", e.what());
    return 1;
  }
}
