// ros2_stages.cpp — the plexus_ros2 plugin (issue 13): sinks that publish one port type each as
// a ROS 2 topic over Cyclone DDS, and the source ros2_topic_in that ticks on the arrival of a
// PointCloud2 and pairs a PoseStamped with it by stamp.
//
//   stages:
//     points: { use: ros2_topic_in, params: { topic: /points, pose_topic: /pose, qos: reliable } }
//     markers: { use: ros2_markers_out, params: { topic: /obstacles_markers } }
//
// One sink type per message kind (ros2_cloud_out, ros2_pose_out, ...) rather than one sink with
// an optional input per kind: a typed port and its own `topic`, `qos` and
// `wait_for_subscribers` read plainly in YAML, and the pipeline's DAG shows which output goes to
// which topic.
#include <chrono>
#include <cstdint>
#include <filesystem>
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
#include "plexus/types/navigation.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/pose.hpp"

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

// ---- source: a PointCloud2 trigger, a PoseStamped paired by stamp ------------------------------

bool same_time(const RosTime& a, const RosTime& b) {
  return a.sec == b.sec && a.nanosec == b.nanosec;
}
bool earlier(const RosTime& a, const RosTime& b) {
  return a.sec < b.sec || (a.sec == b.sec && a.nanosec < b.nanosec);
}

class Ros2TopicIn final : public Stage {
 public:
  static StageContract contract() {
    ContractBuilder b("ros2_topic_in", StageKind::source);
    b.doc("A tick per sensor_msgs/PointCloud2 arriving on `topic`; with `pose_topic`, the "
          "geometry_msgs/PoseStamped whose stamp equals the cloud's exactly is paired with it "
          "(waiting at most pair_timeout; an unpaired cloud is dropped and counted). No cloud "
          "within `timeout` ends the stream (not an error: a publisher that stopped is the end "
          "of a recording). A message the conversions refuse (big-endian, short data, a bad "
          "quaternion) is counted `dropped` with its reason, and the wait goes on.")
        .output<Cloud>("cloud", "the points, frame_id mapped by frame_map (map/odom -> world, "
                                "*_optical_frame -> camera by default), stamp from the header")
        .output<Pose>("pose", "the pose stamped as the cloud (only with pose_topic)")
        .only_when_set("pose_topic");
    add_common_params(b, "sensor_data", "map, odom -> world; *_optical_frame -> camera");
    b.param(ParamSpec::string("pose_topic").doc("PoseStamped topic to pair; unset: none"))
        .param(ParamSpec::string("pose_qos", "default").doc("QoS profile of pose_topic"))
        .param(ParamSpec::string("sensor_frame_id", "camera")
                   .doc("the child frame of the poses (PoseStamped carries none)"))
        .param(ParamSpec::real("timeout", 5.0)
                   .unit("s")
                   .range(0.001, 86400.0)
                   .doc("no cloud within this ends the stream"))
        .param(ParamSpec::real("pair_timeout", 0.5)
                   .unit("s")
                   .range(0.0, 60.0)
                   .doc("how long a cloud waits for its pose"))
        .check(check_by_throwing(&read_source_params));
    return b.build();
  }

  static CommonParams read_source_params(const Params& p) {
    CommonParams c = read_common_params(p);
    if (p.has("pose_topic")) {
      try {
        ros_topic_to_dds(p.string("pose_topic"));
      } catch (const Error& e) {
        throw ParamError("pose_topic", e.what());
      }
    }
    try {
      qos_profile_from_name(p.string("pose_qos"));
    } catch (const Error& e) {
      throw ParamError("pose_qos", e.what());
    }
    return c;
  }

  void configure(const Params& p) override {
    params_ = read_source_params(p);
    if (!params_.frame_map) params_.frame_map = default_ros_to_plexus_frames();
    sensor_frame_id_ = p.string("sensor_frame_id");
    timeout_ = to_ms(p.real("timeout"));
    pair_timeout_ = to_ms(p.real("pair_timeout"));
    participant_ = shared_participant(params_.domain, params_.config);
    clouds_ = std::make_unique<Reader<sensor_msgs_msg_dds__PointCloud2_>>(
        *participant_, params_.topic, sensor_msgs_msg_dds__PointCloud2__desc, params_.qos);
    if (p.has("pose_topic"))
      poses_ = std::make_unique<Reader<geometry_msgs_msg_dds__PoseStamped_>>(
          *participant_, p.string("pose_topic"), geometry_msgs_msg_dds__PoseStamped__desc,
          qos_profile_from_name(p.string("pose_qos")));
  }

  void process(StageContext& ctx) override {
    // Every wait is sliced (dds.hpp): Ctrl-C ends the stream within a slice, not a timeout.
    const StopRequested stop = [&ctx] { return ctx.stop_requested(); };
    for (;;) {
      auto loan = clouds_->take(timeout_, stop);
      if (!loan && ctx.stop_requested()) {
        ctx.results().set("end", "stopped while waiting on " + clouds_->dds_topic());
        return ctx.end_of_stream();
      }
      if (!loan) {
        ctx.results().set("end", "no cloud on " + clouds_->dds_topic() + " within timeout");
        return ctx.end_of_stream();
      }
      ctx.results().count("received");
      CloudWithLabels converted;
      const RosTime stamp = (*loan)->header.stamp;
      try {
        converted = cloud_from_ros(**loan);
      } catch (const RefusedMessage& e) {
        drop(ctx, e.what());
        continue;
      }
      std::optional<Pose> pose;
      if (poses_) {
        pose = pair_pose(ctx, stamp, stop);
        if (!pose && ctx.stop_requested()) {
          ctx.results().set("end", "stopped while waiting on " + poses_->dds_topic());
          return ctx.end_of_stream();
        }
        if (!pose) {
          drop(ctx, "no pose on " + poses_->dds_topic() + " stamped " + std::to_string(stamp.sec) +
                        "." + std::to_string(stamp.nanosec) + " within pair_timeout");
          continue;
        }
      }
      converted.cloud.frame_id = mapped(params_.frame_map, converted.cloud.frame_id);
      ctx.set_stamp(converted.cloud.stamp);
      ctx.output("cloud", std::move(converted.cloud));
      if (pose) ctx.output("pose", std::move(*pose));
      return;
    }
  }

 private:
  static std::chrono::milliseconds to_ms(double seconds) {
    return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000.0 + 0.5));
  }

  void drop(StageContext& ctx, const std::string& reason) {
    ctx.results().count("dropped");
    ctx.results().set("dropped_reason", reason);  // the latest one
  }

  // The pose stamped exactly `stamp`: from those that arrived before it, else taken until
  // pair_timeout. Poses older than the cloud are of clouds already gone: discarded; newer ones
  // are kept for the next clouds.
  std::optional<Pose> pair_pose(StageContext& ctx, const RosTime& stamp,
                                const StopRequested& stop) {
    const auto deadline = std::chrono::steady_clock::now() + pair_timeout_;
    for (;;) {
      while (!pending_.empty() && earlier(pending_.front().first, stamp)) pending_.erase(pending_.begin());
      if (!pending_.empty() && same_time(pending_.front().first, stamp)) {
        Pose pose = std::move(pending_.front().second);
        pending_.erase(pending_.begin());
        return pose;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return std::nullopt;
      auto loan = poses_->take(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now), stop);
      if (!loan) return std::nullopt;
      try {
        Pose pose = pose_from_ros(**loan, sensor_frame_id_);
        pose.frame_id = mapped(params_.frame_map, pose.frame_id);
        pose.sensor_frame_id = mapped(params_.frame_map, pose.sensor_frame_id);
        const RosTime t = (*loan)->header.stamp;
        auto at = pending_.begin();
        while (at != pending_.end() && !earlier(t, at->first)) ++at;
        pending_.insert(at, {t, std::move(pose)});
        if (pending_.size() > kMaxPendingPoses) pending_.erase(pending_.begin());
      } catch (const RefusedMessage& e) {
        ctx.results().count("poses_dropped");
        ctx.results().set("poses_dropped_reason", e.what());
      }
    }
  }

  static constexpr std::size_t kMaxPendingPoses = 64;
  CommonParams params_;
  std::string sensor_frame_id_;
  std::chrono::milliseconds timeout_{5000}, pair_timeout_{500};
  std::shared_ptr<Participant> participant_;  // declared before the readers: outlives them
  std::unique_ptr<Reader<sensor_msgs_msg_dds__PointCloud2_>> clouds_;
  std::unique_ptr<Reader<geometry_msgs_msg_dds__PoseStamped_>> poses_;
  std::vector<std::pair<RosTime, Pose>> pending_;  // by stamp, oldest first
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
