// ros2_stages.cpp — the plexus_ros2 plugin (issue 13): sinks that publish one port type each as
// a ROS 2 topic over Cyclone DDS, and the source ros2_topic_in that ticks on the arrival of a
// PointCloud2 or a depth Image (+ CameraInfo, colour), pairs a pose (PoseStamped or /tf) with it
// by stamp, and batches IMU, odometry and joint-state topics per tick.
//
//   stages:
//     points: { use: ros2_topic_in, params: { topic: /points, pose_topic: /pose, qos: reliable } }
//     camera: { use: ros2_topic_in, params: { trigger: depth, topic: /camera/depth/image_rect_raw,
//               camera_info_topic: /camera/depth/camera_info, imu_topic: /camera/imu,
//               tf_parent: odom, tf_child: camera_depth_optical_frame } }
//     markers: { use: ros2_markers_out, params: { topic: /obstacles_markers } }
//
// One sink type per message kind (ros2_cloud_out, ros2_pose_out, ...) rather than one sink with
// an optional input per kind: a typed port and its own `topic`, `qos` and
// `wait_for_subscribers` read plainly in YAML, and the pipeline's DAG shows which output goes to
// which topic.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "conversions_nav.hpp"
#include "conversions_sensor.hpp"
#include "dds.hpp"
#include "dds_loopback.hpp"
#include "message.hpp"
#include "plexus/pipeline_config.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::ros2 {
namespace {

// ---- what every ros2 stage shares -------------------------------------------------------------

// One participant per (domain, configuration) in this process: a configuration creates its
// domain, which Cyclone allows once per process, so a source and a sink of one pipeline on the
// same domain must share it.
std::shared_ptr<Participant> shared_participant(std::uint32_t domain, const std::string& config) {
  static std::mutex mutex;
  static std::map<std::pair<std::uint32_t, std::string>, std::weak_ptr<Participant>> participants;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = participants[{domain, config}];
  if (auto existing = slot.lock()) return existing;
  auto created = std::make_shared<Participant>(domain, config);
  slot = created;
  return created;
}

void add_common_params(ContractBuilder& b, const std::string& default_qos,
                       const std::string& frame_map_default) {
  b.param(ParamSpec::string("topic").required().doc(
       "the ROS 2 topic, absolute (/points); the DDS topic is rt/<topic> as rmw_cyclonedds_cpp "
       "names it"))
      .param(ParamSpec::string("qos", default_qos)
                 .doc("QoS profile: sensor_data (best effort, keep last 5), default (reliable, "
                      "keep last 10), map (reliable, transient local), reliable_keep_all (for a "
                      "pipeline split across processes: nothing dropped)"))
      .param(ParamSpec::integer("domain", 0).range(0, 232).doc("ROS_DOMAIN_ID"))
      .param(ParamSpec::yaml("frame_map").doc(
          "frame renames as a list of \"from:to\" (\"*ending:to\" matches a suffix); unset: " +
          frame_map_default))
      .param(ParamSpec::string("cyclonedds_config", "")
                 .doc("empty: Cyclone's usual configuration (CYCLONEDDS_URI); `loopback`: "
                      "127.0.0.1 only, no multicast (tests); else a Cyclone XML file"));
}

struct CommonParams {
  std::string topic;
  QosProfile qos = QosProfile::reliable;
  std::uint32_t domain = 0;
  std::string config;
  std::optional<FrameMap> frame_map;
};

// Every check throws the ParamError naming the parameter, so a bad topic or QoS is reported at
// configure (and by `plexus check`) rather than at the first frame.
CommonParams read_common_params(const Params& p) {
  CommonParams c;
  c.topic = p.string("topic");
  try {
    ros_topic_to_dds(c.topic);
  } catch (const Error& e) {
    throw ParamError("topic", e.what());
  }
  try {
    c.qos = qos_profile_from_name(p.string("qos"));
  } catch (const Error& e) {
    throw ParamError("qos", e.what());
  }
  c.domain = static_cast<std::uint32_t>(p.integer("domain"));
  const std::string& config = p.string("cyclonedds_config");
  if (config == "loopback") {
    c.config = loopback_config();
  } else if (!config.empty()) {
    if (!std::filesystem::is_regular_file(config))
      throw ParamError("cyclonedds_config",
                       "'" + config + "' is neither `loopback` nor a Cyclone XML file");
    c.config = "file://" + std::filesystem::absolute(config).string();
  }
  if (p.has("frame_map")) {
    const RawValue& value = p.yaml("frame_map");
    if (value.kind != RawValue::Kind::sequence)
      throw ParamError("frame_map", "a list of \"from:to\" strings, got " + value.describe());
    std::vector<std::string> entries;
    for (const RawValue& item : value.items) {
      if (item.kind != RawValue::Kind::scalar)
        throw ParamValueError("frame_map", item.where, "an entry is a \"from:to\" string");
      entries.push_back(item.scalar);
    }
    c.frame_map = parse_frame_map(entries, "frame_map");
  }
  return c;
}

std::string mapped(const std::optional<FrameMap>& map, const std::string& frame) {
  return map ? map_frame_id(*map, frame) : frame;
}

void rename_frame(char*& field, const std::optional<FrameMap>& map) {
  if (map) set_string(field, map_frame_id(*map, get_string(field)));
}

// What a sink does to every header of a message it built: the frame through frame_map, the
// value's stamp as a ROS Time (exact: plexus keeps nanoseconds).
struct HeaderFix {
  const std::optional<FrameMap>& map;
  RosTime stamp;
  void operator()(std_msgs_msg_dds__Header_& header) const {
    rename_frame(header.frame_id, map);
    header.stamp = stamp;
  }
  void frame(char*& field) const { rename_frame(field, map); }
};

// ---- sinks: one per message kind ---------------------------------------------------------------

struct CloudOut {
  using Input = Cloud;
  using Msg = sensor_msgs_msg_dds__PointCloud2_;
  static constexpr const char* kType = "ros2_cloud_out";
  static constexpr const char* kPort = "cloud";
  static constexpr const char* kDefaultQos = "sensor_data";
  static constexpr const char* kDoc =
      "sensor_msgs/PointCloud2: packed x y z FLOAT32 (point_step 12), organized kept";
  Owned<Msg> convert(const Cloud& cloud, const HeaderFix& fix) {
    auto msg = cloud_to_ros(cloud);
    fix(msg->header);
    return msg;
  }
};

struct PoseOut {
  using Input = Pose;
  using Msg = geometry_msgs_msg_dds__PoseStamped_;
  static constexpr const char* kType = "ros2_pose_out";
  static constexpr const char* kPort = "pose";
  static constexpr const char* kDefaultQos = "default";
  static constexpr const char* kDoc =
      "geometry_msgs/PoseStamped: world_from_sensor in the pose's frame_id (no covariance, no "
      "child frame)";
  Owned<Msg> convert(const Pose& pose, const HeaderFix& fix) {
    auto msg = pose_to_ros(pose);
    fix(msg->header);
    return msg;
  }
};

struct TfOut {
  using Input = Pose;
  using Msg = tf2_msgs_msg_dds__TFMessage_;
  static constexpr const char* kType = "ros2_tf_out";
  static constexpr const char* kPort = "pose";
  static constexpr const char* kDefaultQos = "default";
  static constexpr const char* kDoc =
      "tf2_msgs/TFMessage (for /tf): one transform frame_id -> sensor_frame_id";
  Owned<Msg> convert(const Pose& pose, const HeaderFix& fix) {
    auto msg = to_tf_message({pose});
    for (std::uint32_t i = 0; i < msg->transforms._length; ++i) {
      fix(msg->transforms._buffer[i].header);
      fix.frame(msg->transforms._buffer[i].child_frame_id);
    }
    return msg;
  }
};

struct MarkersOut {
  using Input = Obstacles;
  using Msg = visualization_msgs_msg_dds__MarkerArray_;
  static constexpr const char* kType = "ros2_markers_out";
  static constexpr const char* kPort = "obstacles";
  static constexpr const char* kDefaultQos = "default";
  static constexpr const char* kDoc =
      "visualization_msgs/MarkerArray: spheres for point-SSVs, cylinder + end spheres for "
      "line-SSVs, red real / amber phantom, ids stable across frames, DELETE for the dead";
  MarkerTracker tracker;  // across frames: stable ids, DELETE for what vanished
  Owned<Msg> convert(const Obstacles& obstacles, const HeaderFix& fix) {
    auto msg = tracker.update(obstacles);
    for (std::uint32_t i = 0; i < msg->markers._length; ++i)
      fix(msg->markers._buffer[i].header);
    return msg;
  }
};

struct TwistOut {
  using Input = Twist;
  using Msg = geometry_msgs_msg_dds__Twist_;
  static constexpr const char* kType = "ros2_twist_out";
  static constexpr const char* kPort = "twist";
  static constexpr const char* kDefaultQos = "default";
  static constexpr const char* kDoc =
      "geometry_msgs/Twist (for /cmd_vel): no header, so frame and stamp are not sent";
  Owned<Msg> convert(const Twist& twist, const HeaderFix&) { return to_ros(twist); }
};

struct GridOut {
  using Input = OccupancyGrid;
  using Msg = nav_msgs_msg_dds__OccupancyGrid_;
  static constexpr const char* kType = "ros2_grid_out";
  static constexpr const char* kPort = "grid";
  static constexpr const char* kDefaultQos = "map";
  static constexpr const char* kDoc =
      "nav_msgs/OccupancyGrid: -1 unknown, 0..100; the cost layer is not sent";
  Owned<Msg> convert(const OccupancyGrid& grid, const HeaderFix& fix) {
    auto msg = to_ros(grid);
    fix(msg->header);
    return msg;
  }
};

struct PathOut {
  using Input = Path;
  using Msg = nav_msgs_msg_dds__Path_;
  static constexpr const char* kType = "ros2_path_out";
  static constexpr const char* kPort = "path";
  static constexpr const char* kDefaultQos = "default";
  static constexpr const char* kDoc = "nav_msgs/Path: (x, y, 0) + yaw per pose";
  Owned<Msg> convert(const Path& path, const HeaderFix& fix) {
    auto msg = to_ros(path);
    fix(msg->header);
    for (std::uint32_t i = 0; i < msg->poses._length; ++i)
      fix(msg->poses._buffer[i].header);
    return msg;
  }
};

template <class Kind>
class Ros2Out final : public Stage {
 public:
  static StageContract contract() {
    ContractBuilder b(Kind::kType, StageKind::sink);
    b.doc(std::string("Publishes its input on a ROS 2 topic as ") + Kind::kDoc +
          ". With wait_for_subscribers > 0 the first write waits until that many subscribers "
          "matched (at most subscriber_timeout, else an error), so a pipeline split across "
          "processes loses no first frame; with qos reliable_keep_all the end of the run waits "
          "(at most subscriber_timeout) until the subscribers acknowledged every message. A "
          "value ROS cannot carry (a negative stamp) is an error.")
        .template input<typename Kind::Input>(Kind::kPort, Kind::kDoc);
    add_common_params(b, Kind::kDefaultQos, "frames sent as plexus names them");
    b.param(ParamSpec::integer("wait_for_subscribers", 0)
                .range(0, 1000)
                .doc("subscribers that must match before the first write; 0: do not wait"))
        .param(ParamSpec::real("subscriber_timeout", 10.0)
                   .unit("s")
                   .range(0.0, 3600.0)
                   .doc("how long the first write waits for them; with reliable_keep_all also how "
                        "long the end of the run waits for their acknowledgements"))
        .check(check_by_throwing(&read_common_params));
    return b.build();
  }

  void configure(const Params& p) override {
    params_ = read_common_params(p);
    wait_for_ = static_cast<std::uint32_t>(p.integer("wait_for_subscribers"));
    subscriber_timeout_ = std::chrono::milliseconds(
        static_cast<std::int64_t>(p.real("subscriber_timeout") * 1000.0));
    participant_ = shared_participant(params_.domain, params_.config);
    writer_ = std::make_unique<Writer<typename Kind::Msg>>(
        *participant_, params_.topic, MessageDescriptor<typename Kind::Msg>::get(), params_.qos);
  }

  void process(StageContext& ctx) override {
    const auto value = ctx.template input<typename Kind::Input>(Kind::kPort);
    const HeaderFix fix{params_.frame_map, ros_time_from_stamp(value->stamp)};
    const auto msg = kind_.convert(*value, fix);
    if (!waited_) {
      const StopRequested stop = [&ctx] { return ctx.stop_requested(); };
      const bool matched =
          wait_for_ == 0 || writer_->wait_for_readers(wait_for_, subscriber_timeout_, stop);
      if (!matched && ctx.stop_requested()) return;  // Ctrl-C while waiting: the run is ending
      if (!matched)
        throw Error(std::string(Kind::kType) + ": " + std::to_string(writer_->matched_readers()) +
                    " of " + std::to_string(wait_for_) + " subscribers matched on " +
                    writer_->dds_topic() + " within subscriber_timeout");
      waited_ = true;
    }
    writer_->write(*msg);
    ctx.results().count("published");
    ctx.results().set("dds_topic", writer_->dds_topic());
  }

  // reliable_keep_all promises that nothing is lost: a process that exits after its last write
  // would take the samples not yet acknowledged with it (a split pipeline's last frames), so
  // the end of the run waits for the subscribers' acknowledgements, at most subscriber_timeout.
  void finish(Results& results) override {
    if (!writer_ || params_.qos != QosProfile::reliable_keep_all) return;
    if (!writer_->wait_for_acks(subscriber_timeout_))
      throw Error(std::string(Kind::kType) + ": subscribers on " + writer_->dds_topic() +
                  " did not acknowledge every message within subscriber_timeout");
    results.set("acknowledged", "all");
  }

 private:
  Kind kind_;
  CommonParams params_;
  std::uint32_t wait_for_ = 0;
  std::chrono::milliseconds subscriber_timeout_{10000};
  bool waited_ = false;
  std::shared_ptr<Participant> participant_;  // declared before the writer: outlives it
  std::unique_ptr<Writer<typename Kind::Msg>> writer_;
};

// ---- source: a trigger topic, topics paired with it by stamp, topics batched per tick ----------
//
// A tick is the arrival of the trigger: a PointCloud2 (trigger: cloud) or a depth Image with its
// CameraInfo (trigger: depth, optionally a colour Image). Paired topics (CameraInfo, colour,
// the pose from pose_topic or /tf) must carry the trigger's exact header stamp; batched topics
// (IMU, odometry, joint states) deliver what arrived since the last tick.

// "12.000000250": sec and the nanoseconds as nine digits, as the stamp is written in messages.
std::string stamp_text(Stamp t) {
  char text[32];
  std::snprintf(text, sizeof text, "%lld.%09lld",
                static_cast<long long>(t.nanoseconds() / Stamp::kPerSecond),
                static_cast<long long>(t.nanoseconds() % Stamp::kPerSecond));
  return text;
}

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxPending = 64;  // paired values waiting for their trigger, per topic

// A topic paired with the trigger by exact header stamp (plexus::Stamp: nanoseconds). Messages are taken as
// they come and their values kept by stamp, at most kMaxPending (the oldest dropped first); when
// the trigger stamped t asks, values older than t are discarded (their trigger is gone or was
// dropped) and the one stamped t is handed over, waiting for it until the trigger's deadline.
template <class Value>
class PairedTopic {
 public:
  using Arrived = std::vector<std::pair<Stamp, Value>>;

  // `convert` turns a message (a Loan<Msg>) into its values with their stamps — none or
  // several for a /tf message — and throws RefusedMessage for a bad one, which is counted
  // `<what>_dropped` with its reason and skipped.
  template <class Msg, class Convert>
  PairedTopic(std::unique_ptr<Reader<Msg>> reader, std::string what, Convert convert)
      : dds_topic_(reader->dds_topic()),
        what_(std::move(what)),
        next_([reader = std::shared_ptr<Reader<Msg>>(std::move(reader)),
               convert](std::chrono::milliseconds timeout,
                        const StopRequested& stop) -> std::optional<Arrived> {
          auto loan = reader->take(timeout, stop);
          if (!loan) return std::nullopt;
          return convert(std::move(*loan));
        }) {}

  std::optional<Value> take(StageContext& ctx, Stamp stamp, Clock::time_point deadline) {
    for (;;) {
      while (!pending_.empty() && pending_.begin()->first < stamp) pending_.erase(pending_.begin());
      if (!pending_.empty() && pending_.begin()->first == stamp) {
        std::optional<Value> value(std::move(pending_.begin()->second));
        pending_.erase(pending_.begin());
        return value;
      }
      const auto now = Clock::now();
      if (now >= deadline) return std::nullopt;
      std::optional<Arrived> arrived;
      try {
        arrived = next_(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now),
                        [&ctx] { return ctx.stop_requested(); });
      } catch (const RefusedMessage& e) {
        ctx.results().count(what_ + "_dropped");
        ctx.results().set(what_ + "_dropped_reason", e.what());
        continue;
      }
      if (!arrived) return std::nullopt;
      for (auto& [time, value] : *arrived) {
        pending_.erase(time);  // a repeated stamp: the newer message wins
        pending_.emplace(time, std::move(value));
        if (pending_.size() > kMaxPending) pending_.erase(pending_.begin());
      }
    }
  }

  const std::string& dds_topic() const { return dds_topic_; }

 private:
  std::string dds_topic_;
  std::string what_;
  // Owns the reader.
  std::function<std::optional<Arrived>(std::chrono::milliseconds, const StopRequested&)> next_;
  std::map<Stamp, Value> pending_;  // after next_: loans are returned before their reader dies
};

// A paired topic whose message is kept as Cyclone lent it (converted when its trigger comes:
// CameraInfo and colour images, whose conversion needs the trigger's pairing).
template <class Msg>
std::unique_ptr<PairedTopic<Loan<Msg>>> paired_loans(std::unique_ptr<Reader<Msg>> reader,
                                                     const std::string& what) {
  return std::make_unique<PairedTopic<Loan<Msg>>>(std::move(reader), what, [what](Loan<Msg>&& loan) {
    typename PairedTopic<Loan<Msg>>::Arrived arrived;
    const Stamp stamp = stamp_from_ros(loan->header.stamp, what + " header.stamp");
    arrived.emplace_back(stamp, std::move(loan));
    return arrived;
  });
}

constexpr std::size_t kMaxPendingSamples = 10000;  // batched samples stamped after the trigger

// A topic a tick delivers in batches (the G1 issue's rule, plexus/sample_stream.hpp): the samples
// that arrived stamped at or before the trigger and were not delivered before, in stamp order;
// those stamped after it wait for a later tick. The reader keeps every sample until taken
// (ReaderHistory::keep_all), so a 200 Hz IMU between two 30 Hz ticks loses none. A sample that
// arrives after the tick its stamp belongs to is delivered on the next tick with its own stamp
// (as SampleCursor's `delay`) and counted `<port>_late`.
template <class Value>
class BatchedTopic {
 public:
  template <class Msg>
  BatchedTopic(std::unique_ptr<Reader<Msg>> reader, std::string port, Value (*convert)(const Msg&))
      : port_(std::move(port)),
        next_([reader = std::shared_ptr<Reader<Msg>>(std::move(reader)),
               convert]() -> std::optional<std::pair<Stamp, Value>> {
          auto loan = reader->take(std::chrono::milliseconds(0));
          if (!loan) return std::nullopt;
          Value value = convert(**loan);
          return std::make_pair(stamp_from_ros((*loan)->header.stamp), std::move(value));
        }) {}

  // `previous`: the previous tick's trigger stamp, none on the first tick.
  std::vector<Value> take_until(StageContext& ctx, Stamp stamp,
                                const std::optional<Stamp>& previous) {
    for (;;) {
      std::optional<std::pair<Stamp, Value>> sample;
      try {
        sample = next_();
      } catch (const RefusedMessage& e) {
        ctx.results().count(port_ + "_dropped");
        ctx.results().set(port_ + "_dropped_reason", e.what());
        continue;
      }
      if (!sample) break;
      pending_.push_back(std::move(*sample));
    }
    std::stable_sort(pending_.begin(), pending_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Value> batch;
    std::size_t n = 0;
    while (n < pending_.size() && pending_[n].first <= stamp) {
      if (previous && pending_[n].first <= *previous) ctx.results().count(port_ + "_late");
      batch.push_back(std::move(pending_[n].second));
      ++n;
    }
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    if (pending_.size() > kMaxPendingSamples) {
      const std::size_t excess = pending_.size() - kMaxPendingSamples;
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(excess));
      ctx.results().count(port_ + "_dropped", static_cast<std::int64_t>(excess));
      ctx.results().set(port_ + "_dropped_reason",
                        "more than " + std::to_string(kMaxPendingSamples) +
                            " samples stamped after the trigger (do the clocks differ?)");
    }
    return batch;
  }

 private:
  std::string port_;
  std::function<std::optional<std::pair<Stamp, Value>>()> next_;  // owns the reader
  std::vector<std::pair<Stamp, Value>> pending_;                  // stamped after the last tick
};

// A reader of a paired or batched topic: every sample kept until taken (ReaderHistory).
template <class Msg>
std::unique_ptr<Reader<Msg>> keep_all_reader(const Participant& participant,
                                             const std::string& topic, QosProfile qos) {
  return std::make_unique<Reader<Msg>>(participant, topic, MessageDescriptor<Msg>::get(), qos,
                                       ReaderHistory::keep_all);
}

enum class Trigger { cloud, depth };

// ros2_topic_in's parameters, read and checked once (configure and `plexus validate`).
struct SourceParams {
  CommonParams common;
  Trigger trigger = Trigger::cloud;
  std::optional<std::string> camera_info_topic, color_topic;
  std::optional<std::string> pose_topic;
  std::optional<std::string> tf_parent, tf_child;  // both or neither
  std::string tf_topic;
  QosProfile pose_qos = QosProfile::reliable;
  std::optional<std::string> imu_topic, odometry_topic, joint_states_topic;
  QosProfile batch_qos = QosProfile::sensor_data;
};

std::optional<std::string> optional_topic(const Params& p, const std::string& param) {
  if (!p.has(param)) return std::nullopt;
  try {
    ros_topic_to_dds(p.string(param));
  } catch (const Error& e) {
    throw ParamError(param, e.what());
  }
  return p.string(param);
}

QosProfile qos_param(const Params& p, const std::string& param) {
  try {
    return qos_profile_from_name(p.string(param));
  } catch (const Error& e) {
    throw ParamError(param, e.what());
  }
}

SourceParams read_source_params(const Params& p) {
  SourceParams s;
  s.common = read_common_params(p);
  s.trigger = p.string("trigger") == "depth" ? Trigger::depth : Trigger::cloud;
  s.camera_info_topic = optional_topic(p, "camera_info_topic");
  s.color_topic = optional_topic(p, "color_topic");
  s.pose_topic = optional_topic(p, "pose_topic");
  s.tf_topic = *optional_topic(p, "tf_topic");
  s.pose_qos = qos_param(p, "pose_qos");
  s.imu_topic = optional_topic(p, "imu_topic");
  s.odometry_topic = optional_topic(p, "odometry_topic");
  s.joint_states_topic = optional_topic(p, "joint_states_topic");
  s.batch_qos = qos_param(p, "batch_qos");
  if (s.trigger == Trigger::depth && !s.camera_info_topic)
    throw ParamError("camera_info_topic",
                     "trigger: depth needs camera_info_topic, the sensor_msgs/CameraInfo "
                     "published with the depth image (its intrinsics)");
  if (s.trigger == Trigger::cloud) {
    for (const char* param : {"camera_info_topic", "color_topic"})
      if (p.has(param))
        throw ParamError(param, std::string(param) + " is only read with trigger: depth (a "
                                "PointCloud2 trigger has no camera image to pair)");
  }
  if (p.has("tf_parent") != p.has("tf_child"))
    throw ParamError(p.has("tf_parent") ? "tf_child" : "tf_parent",
                     "a pose from /tf needs both tf_parent and tf_child");
  if (p.has("tf_parent")) {
    s.tf_parent = p.string("tf_parent");
    s.tf_child = p.string("tf_child");
    if (s.tf_parent->empty() || s.tf_child->empty() || *s.tf_parent == *s.tf_child)
      throw ParamError("tf_child", "tf_parent and tf_child must be two frame names");
    if (s.pose_topic)
      throw ParamError("pose_topic",
                       "pose_topic and tf_parent/tf_child are two sources of the same pose: set "
                       "one of them");
  }
  return s;
}

// The ImuSamples of one tick from the one-sample messages of its batch; the frame of the latest.
ImuSamples batch_imu(std::vector<ImuSamples> arrived, double from, double to,
                     const std::optional<FrameMap>& map, std::string& frame) {
  ImuSamples out;
  for (ImuSamples& one : arrived) {
    out.samples.insert(out.samples.end(), one.samples.begin(), one.samples.end());
    frame = mapped(map, one.frame_id);
  }
  out.from = from;
  out.to = to;
  out.frame_id = frame;
  return out;
}

Odometry batch_odometry(std::vector<Odometry> arrived, double from, double to,
                        const std::optional<FrameMap>& map, Odometry& frames) {
  Odometry out;
  for (Odometry& one : arrived) {
    out.samples.insert(out.samples.end(), one.samples.begin(), one.samples.end());
    frames.frame_id = mapped(map, one.frame_id);
    frames.child_frame_id = mapped(map, one.child_frame_id);
  }
  out.from = from;
  out.to = to;
  out.frame_id = frames.frame_id;
  out.child_frame_id = frames.child_frame_id;
  return out;
}

class Ros2TopicIn final : public Stage {
 public:
  static StageContract contract() {
    ContractBuilder b("ros2_topic_in", StageKind::source);
    b.doc("A tick per trigger message on `topic`: a sensor_msgs/PointCloud2 (trigger: cloud) or "
          "a depth sensor_msgs/Image, 16UC1 mm or 32FC1 m, with the sensor_msgs/CameraInfo of "
          "the same stamp on camera_info_topic (trigger: depth; optionally an rgb8/bgr8 colour "
          "Image of the same stamp on color_topic, registered to the depth: same size, the "
          "depth's intrinsics). With `pose_topic`, the geometry_msgs/PoseStamped of the "
          "trigger's exact stamp; with tf_parent and tf_child, the transform parent -> child of "
          "that stamp from tf_topic. Everything paired waits at most pair_timeout; a trigger "
          "left unpaired is dropped and counted. IMU, odometry and joint-state topics deliver "
          "what arrived stamped up to the trigger since the last tick. No trigger within "
          "`timeout` ends the stream (not an error: a publisher that stopped is the end of a "
          "recording). A message the conversions refuse (big-endian, short data, an unknown "
          "encoding, a bad quaternion) is counted with its reason, and the wait goes on.")
        .output<Cloud>("cloud", "the points, frame_id mapped by frame_map (map/odom -> world, "
                                "*_optical_frame -> camera by default), stamp from the header")
        .only_when("trigger", "cloud")
        .output<DepthImage>("depth", "the depth image (16UC1: depth_scale 1000; 32FC1: metres), "
                                     "intrinsics from the CameraInfo, frame_id mapped")
        .only_when("trigger", "depth")
        .output<ColorImage>("color", "the colour image of the depth's stamp, BGR, the depth's "
                                     "intrinsics")
        .only_when_set("color_topic")
        .output<Pose>("pose", "the pose stamped as the trigger, from pose_topic or /tf")
        .only_when_set("pose_topic")
        .only_when_set("tf_child")
        .output<ImuSamples>("imu", "the IMU samples stamped up to the trigger that arrived since "
                                   "the last tick; from = the previous trigger's stamp")
        .only_when_set("imu_topic")
        .output<Odometry>("odometry", "the odometry samples stamped up to the trigger that "
                                      "arrived since the last tick (pose, twist, covariances)")
        .only_when_set("odometry_topic")
        .output<JointState>("joints", "the newest joint state stamped up to the trigger that "
                                      "arrived since the last tick; none arrived: no value")
        .only_when_set("joint_states_topic");
    add_common_params(b, "sensor_data", "map, odom -> world; *_optical_frame -> camera");
    b.param(ParamSpec::choice("trigger", "cloud", {"cloud", "depth"})
                .doc("what `topic` carries: cloud (sensor_msgs/PointCloud2) or depth "
                     "(sensor_msgs/Image 16UC1 or 32FC1, with camera_info_topic)"))
        .param(ParamSpec::string("camera_info_topic")
                   .doc("trigger: depth: the depth's sensor_msgs/CameraInfo, paired by stamp; "
                        "read with `qos`"))
        .param(ParamSpec::string("color_topic")
                   .doc("trigger: depth: an rgb8/bgr8 sensor_msgs/Image registered to the depth, "
                        "paired by stamp; read with `qos`; unset: none"))
        .param(ParamSpec::string("pose_topic").doc("PoseStamped topic to pair; unset: none"))
        .param(ParamSpec::string("tf_topic", "/tf")
                   .doc("the tf2_msgs/TFMessage topic read with tf_parent and tf_child"))
        .param(ParamSpec::string("tf_parent")
                   .doc("the pose from tf: its parent frame (as ROS names it); with tf_child"))
        .param(ParamSpec::string("tf_child")
                   .doc("the pose from tf: its child frame, e.g. camera_depth_optical_frame; a "
                        "transform child -> parent is inverted; chains are not composed"))
        .param(ParamSpec::string("pose_qos", "default")
                   .doc("QoS profile of pose_topic or tf_topic"))
        .param(ParamSpec::string("sensor_frame_id", "camera")
                   .doc("the child frame of the poses from pose_topic (PoseStamped carries none)"))
        .param(ParamSpec::string("imu_topic").doc("sensor_msgs/Imu topic to batch; unset: none"))
        .param(ParamSpec::string("odometry_topic")
                   .doc("nav_msgs/Odometry topic to batch; unset: none"))
        .param(ParamSpec::string("joint_states_topic")
                   .doc("sensor_msgs/JointState topic; unset: none"))
        .param(ParamSpec::string("batch_qos", "sensor_data")
                   .doc("QoS profile of the imu, odometry and joint-state topics (best effort "
                        "matches best-effort and reliable publishers; every sample is kept "
                        "until its tick)"))
        .param(ParamSpec::real("timeout", 5.0)
                   .unit("s")
                   .range(0.001, 86400.0)
                   .doc("no trigger within this ends the stream"))
        .param(ParamSpec::real("pair_timeout", 0.5)
                   .unit("s")
                   .range(0.0, 60.0)
                   .doc("how long a trigger waits for its CameraInfo, colour image and pose"))
        .check(check_by_throwing(&read_source_params));
    return b.build();
  }

  void configure(const Params& p) override {
    params_ = read_source_params(p);
    CommonParams& c = params_.common;
    if (!c.frame_map) c.frame_map = default_ros_to_plexus_frames();
    sensor_frame_id_ = p.string("sensor_frame_id");
    timeout_ = to_ms(p.real("timeout"));
    pair_timeout_ = to_ms(p.real("pair_timeout"));
    participant_ = shared_participant(c.domain, c.config);
    const Participant& part = *participant_;
    if (params_.trigger == Trigger::cloud) {
      clouds_ = std::make_unique<Reader<sensor_msgs_msg_dds__PointCloud2_>>(
          part, c.topic, sensor_msgs_msg_dds__PointCloud2__desc, c.qos);
    } else {
      depths_ = std::make_unique<Reader<sensor_msgs_msg_dds__Image_>>(
          part, c.topic, sensor_msgs_msg_dds__Image__desc, c.qos);
      camera_infos_ = paired_loans(keep_all_reader<sensor_msgs_msg_dds__CameraInfo_>(
                                       part, *params_.camera_info_topic, c.qos),
                                   "camera_info");
      if (params_.color_topic)
        colors_ = paired_loans(
            keep_all_reader<sensor_msgs_msg_dds__Image_>(part, *params_.color_topic, c.qos),
            "color");
    }
    if (params_.pose_topic) {
      poses_ = std::make_unique<PairedTopic<Pose>>(
          keep_all_reader<geometry_msgs_msg_dds__PoseStamped_>(part, *params_.pose_topic,
                                                               params_.pose_qos),
          "poses", [this](Loan<geometry_msgs_msg_dds__PoseStamped_>&& loan) {
            Pose pose = mapped_pose(pose_from_ros(*loan, sensor_frame_id_));
            PairedTopic<Pose>::Arrived arrived;
            arrived.emplace_back(pose.stamp, std::move(pose));
            return arrived;
          });
    } else if (params_.tf_parent) {
      poses_ = std::make_unique<PairedTopic<Pose>>(
          keep_all_reader<tf2_msgs_msg_dds__TFMessage_>(part, params_.tf_topic, params_.pose_qos),
          "poses", [this](Loan<tf2_msgs_msg_dds__TFMessage_>&& loan) {
            std::vector<Pose> found;
            try {
              found = transforms_between(*loan, *params_.tf_parent, *params_.tf_child);
            } catch (const Error& e) {  // a NaN or zero quaternion from outside: a bad message
              throw RefusedMessage(e.what());
            }
            PairedTopic<Pose>::Arrived arrived;
            for (Pose& pose : found) arrived.emplace_back(pose.stamp, mapped_pose(std::move(pose)));
            return arrived;
          });
    }
    imu_ = batched(part, params_.imu_topic, "imu", &imu_from_ros);
    odometry_ = batched(part, params_.odometry_topic, "odometry", &odometry_from_ros);
    joints_ = batched(part, params_.joint_states_topic, "joints", &joint_state_from_ros);
  }

  void process(StageContext& ctx) override {
    std::optional<Frame> frame = next_frame(ctx);
    if (!frame) {
      const char* what = params_.trigger == Trigger::cloud ? "cloud" : "depth image";
      const std::string dds_topic = ros_topic_to_dds(params_.common.topic);
      ctx.results().set("end", ctx.stop_requested()
                                   ? "stopped while waiting on " + dds_topic
                                   : std::string("no ") + what + " on " + dds_topic +
                                         " within timeout");
      return ctx.end_of_stream();
    }
    ctx.set_stamp(frame->stamp);
    if (frame->cloud) ctx.output("cloud", std::move(*frame->cloud));
    if (frame->depth) ctx.output("depth", std::move(*frame->depth));
    if (frame->color) ctx.output("color", std::move(*frame->color));
    if (frame->pose) ctx.output("pose", std::move(*frame->pose));
    deliver_batches(ctx, frame->stamp);
    previous_ = frame->stamp;
  }

 private:
  // The trigger converted, with what was paired with it.
  struct Frame {
    Stamp stamp;
    Clock::time_point deadline;  // for everything paired with it: arrival + pair_timeout
    std::optional<Cloud> cloud;
    std::optional<DepthImage> depth;
    std::optional<ColorImage> color;
    std::optional<Pose> pose;
  };

  static std::chrono::milliseconds to_ms(double seconds) {
    return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000.0 + 0.5));
  }

  void drop(StageContext& ctx, const std::string& reason) {
    ctx.results().count("dropped");
    ctx.results().set("dropped_reason", reason);  // the latest one
  }

  std::string unpaired(const std::string& what, const std::string& dds_topic, Stamp t) {
    return "no " + what + " on " + dds_topic + " stamped " + stamp_text(t) + " within pair_timeout";
  }

  Pose mapped_pose(Pose pose) const {
    pose.frame_id = mapped(params_.common.frame_map, pose.frame_id);
    pose.sensor_frame_id = mapped(params_.common.frame_map, pose.sensor_frame_id);
    return pose;
  }

  // The next trigger with everything paired with it; triggers refused or left unpaired are
  // counted `dropped` and the wait goes on. None within timeout, or a stop request (every wait
  // is sliced, dds.hpp): nullopt.
  std::optional<Frame> next_frame(StageContext& ctx) {
    const StopRequested stop = [&ctx] { return ctx.stop_requested(); };
    for (;;) {
      std::optional<Frame> frame;
      if (clouds_) {
        auto loan = clouds_->take(timeout_, stop);
        if (!loan) return std::nullopt;
        frame = cloud_frame(ctx, **loan);
      } else {
        auto loan = depths_->take(timeout_, stop);
        if (!loan) return std::nullopt;
        frame = depth_frame(ctx, **loan);
      }
      if (frame && pair_pose(ctx, *frame)) return frame;
    }
  }

  std::optional<Frame> cloud_frame(StageContext& ctx,
                                   const sensor_msgs_msg_dds__PointCloud2_& msg) {
    ctx.results().count("received");
    Frame frame;
    frame.deadline = Clock::now() + pair_timeout_;
    try {
      frame.cloud = cloud_from_ros(msg).cloud;
    } catch (const RefusedMessage& e) {
      drop(ctx, e.what());
      return std::nullopt;
    }
    frame.stamp = frame.cloud->stamp;
    frame.cloud->frame_id = mapped(params_.common.frame_map, frame.cloud->frame_id);
    return frame;
  }

  // The depth image with its CameraInfo (and colour image) of the same stamp. The CameraInfo is
  // paired by stamp rather than "the latest": a calibration that changes (a zoom, a
  // re-calibration) then never meets an image it was not published with.
  std::optional<Frame> depth_frame(StageContext& ctx, const sensor_msgs_msg_dds__Image_& msg) {
    ctx.results().count("received");
    Frame frame;
    try {
      frame.stamp = stamp_from_ros(msg.header.stamp, "sensor_msgs/Image header.stamp");
    } catch (const RefusedMessage& e) {
      drop(ctx, e.what());
      return std::nullopt;
    }
    frame.deadline = Clock::now() + pair_timeout_;
    auto info = camera_infos_->take(ctx, frame.stamp, frame.deadline);
    if (!info) {
      drop(ctx, unpaired("sensor_msgs/CameraInfo", camera_infos_->dds_topic(), frame.stamp));
      return std::nullopt;
    }
    const std::optional<Loan<sensor_msgs_msg_dds__Image_>> color =
        colors_ ? colors_->take(ctx, frame.stamp, frame.deadline) : std::nullopt;
    if (colors_ && !color) {
      drop(ctx, unpaired("colour image", colors_->dds_topic(), frame.stamp));
      return std::nullopt;
    }
    try {
      frame.depth = depth_from_ros(msg, **info);
      frame.depth->frame_id = mapped(params_.common.frame_map, frame.depth->frame_id);
      if (color) {
        frame.color = color_from_ros(**color, **info);
        frame.color->frame_id = mapped(params_.common.frame_map, frame.color->frame_id);
      }
    } catch (const RefusedMessage& e) {
      drop(ctx, e.what());
      return std::nullopt;
    }
    return frame;
  }

  // false: the frame is dropped (no pose of its stamp within pair_timeout).
  bool pair_pose(StageContext& ctx, Frame& frame) {
    if (!poses_) return true;
    frame.pose = poses_->take(ctx, frame.stamp, frame.deadline);
    if (frame.pose) return true;
    const std::string what = params_.pose_topic
                                 ? std::string("pose")
                                 : "transform " + *params_.tf_parent + " -> " + *params_.tf_child;
    drop(ctx, unpaired(what, poses_->dds_topic(), frame.stamp));
    return false;
  }

  void deliver_batches(StageContext& ctx, Stamp stamp) {
    const double from = previous_ ? previous_->seconds() : -std::numeric_limits<double>::infinity();
    const double seconds = stamp.seconds();
    const auto& map = params_.common.frame_map;
    if (imu_) {
      ImuSamples imu = batch_imu(imu_->take_until(ctx, stamp, previous_), from, seconds, map,
                                 imu_frame_);
      ctx.results().record("imu_samples", static_cast<double>(imu.samples.size()));
      ctx.output("imu", std::move(imu));
    }
    if (odometry_) {
      Odometry odometry = batch_odometry(odometry_->take_until(ctx, stamp, previous_), from,
                                         seconds, map, odometry_frames_);
      ctx.results().record("odometry_samples", static_cast<double>(odometry.samples.size()));
      ctx.output("odometry", std::move(odometry));
    }
    if (joints_) {
      std::vector<JointState> arrived = joints_->take_until(ctx, stamp, previous_);
      if (arrived.empty()) {
        ctx.results().count("ticks_without_joints");
      } else {
        ctx.output("joints", std::move(arrived.back()));
      }
    }
  }

  // The batched topic `topic` names, or none when it is unset.
  template <class Value, class Msg>
  std::unique_ptr<BatchedTopic<Value>> batched(const Participant& part,
                                               const std::optional<std::string>& topic,
                                               const char* port, Value (*convert)(const Msg&)) {
    if (!topic) return nullptr;
    return std::make_unique<BatchedTopic<Value>>(
        keep_all_reader<Msg>(part, *topic, params_.batch_qos), port, convert);
  }

  SourceParams params_;
  std::string sensor_frame_id_;
  std::chrono::milliseconds timeout_{5000}, pair_timeout_{500};
  std::shared_ptr<Participant> participant_;  // declared before the readers: outlives them
  std::unique_ptr<Reader<sensor_msgs_msg_dds__PointCloud2_>> clouds_;  // trigger: cloud
  std::unique_ptr<Reader<sensor_msgs_msg_dds__Image_>> depths_;        // trigger: depth
  std::unique_ptr<PairedTopic<Loan<sensor_msgs_msg_dds__CameraInfo_>>> camera_infos_;
  std::unique_ptr<PairedTopic<Loan<sensor_msgs_msg_dds__Image_>>> colors_;
  std::unique_ptr<PairedTopic<Pose>> poses_;  // from pose_topic or tf_topic
  std::unique_ptr<BatchedTopic<ImuSamples>> imu_;
  std::unique_ptr<BatchedTopic<Odometry>> odometry_;
  std::unique_ptr<BatchedTopic<JointState>> joints_;
  std::optional<Stamp> previous_;                // the previous tick's trigger stamp
  std::string imu_frame_ = ImuSamples{}.frame_id;  // the latest sample's, for empty batches
  Odometry odometry_frames_;                       // frame_id, child_frame_id likewise
};

PluginManifest manifest() {
  PluginManifest m("ros2");
  m.stage<Ros2TopicIn>();
  m.stage<Ros2Out<CloudOut>>();
  m.stage<Ros2Out<PoseOut>>();
  m.stage<Ros2Out<TfOut>>();
  m.stage<Ros2Out<MarkersOut>>();
  m.stage<Ros2Out<TwistOut>>();
  m.stage<Ros2Out<GridOut>>();
  m.stage<Ros2Out<PathOut>>();
  return m;
}

}  // namespace
}  // namespace plexus::ros2

PLEXUS_PLUGIN(plexus::ros2::manifest)
