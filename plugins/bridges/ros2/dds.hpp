// dds.hpp — ROS 2's wire conventions over Eclipse Cyclone DDS's C API (issue 13), without ROS.
//
//   plexus::ros2::Participant participant(domain);          // ROS_DOMAIN_ID
//   plexus::ros2::Writer<geometry_msgs_msg_dds__PoseStamped_> out(
//       participant, "/pose", geometry_msgs_msg_dds__PoseStamped__desc, QosProfile::reliable);
//   out.write(msg);
//   plexus::ros2::Reader<sensor_msgs_msg_dds__PointCloud2_> in(
//       participant, "/points", sensor_msgs_msg_dds__PointCloud2__desc, QosProfile::sensor_data);
//   if (auto loan = in.take(std::chrono::milliseconds(500), stop)) use((*loan)->width);
//
// Names follow rmw_cyclonedds_cpp: the ROS topic "/foo" is the DDS topic "rt/foo"; the type
// "sensor_msgs/msg/PointCloud2" is "sensor_msgs::msg::dds_::PointCloud2_" (the generated
// descriptors in idl/ carry those names). Every wait is bounded and sliced (kWaitSlice) so a
// caller's stop request is seen within a slice. Every failure is a plexus::Error naming the
// DDS topic and what Cyclone said.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include <dds/dds.h>

namespace plexus::ros2 {

// "/foo/bar" -> "rt/foo/bar". The name must be absolute and fully expanded (rcl expands "~" and
// relative names against the node's namespace before rmw sees them; here there is no node),
// made of [A-Za-z0-9_/] tokens, no empty token, no trailing "/". Throws plexus::Error.
std::string ros_topic_to_dds(const std::string& ros_topic);

// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs::msg::dds_::PointCloud2_". Throws plexus::Error
// unless the name is <package>/msg/<Type>.
std::string ros_type_to_dds(const std::string& ros_type);

// ROS 2's QoS presets (rclcpp's rmw_qos_profile_*), by the name a pipeline's parameter gives.
//   sensor_data        best effort, volatile, keep last 5   (rmw_qos_profile_sensor_data)
//   reliable           reliable, volatile, keep last 10     (rmw_qos_profile_default)
//   map                reliable, transient local, keep last 1 (what map_server latches with)
//   reliable_keep_all  reliable, volatile, keep all: nothing is dropped, the writer blocks
//                      (up to kKeepAllMaxBlocking) while a reader is behind — a pipeline split
//                      across processes must lose no frame.
enum class QosProfile { sensor_data, reliable, map, reliable_keep_all };

// "sensor_data", "default" (= reliable), "reliable", "map", "reliable_keep_all"; anything else
// is a plexus::Error listing these.
QosProfile qos_profile_from_name(const std::string& name);
const char* qos_profile_name(QosProfile profile);

inline constexpr std::chrono::milliseconds kWaitSlice{50};
inline constexpr std::chrono::seconds kKeepAllMaxBlocking{10};

// How many samples a reader keeps until they are taken. `profile`: the profile's depth (keep
// last 5 for sensor_data: a slow taker gets the newest). `keep_all`: every sample until taken,
// for a reader whose taker wants everything that arrived since it last looked (the source's
// batched and paired topics: a 200 Hz IMU between two 30 Hz ticks, a busy /tf). History is not
// part of QoS matching: either reader matches the same writers.
enum class ReaderHistory { profile, keep_all };

// Asked between wait slices; true ends the wait early (Ctrl-C, the executor stopping).
using StopRequested = std::function<bool()>;

// A DDS entity handle deleted on destruction (deleting a participant deletes its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity();
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

class Participant {
 public:
  // `domain` is ROS_DOMAIN_ID (0..232 with Cyclone's default port mapping). With an empty
  // `config` Cyclone reads CYCLONEDDS_URI as usual; otherwise `config` (XML, e.g.
  // loopback_config()) configures this domain, which must not exist yet in this process.
  explicit Participant(std::uint32_t domain, const std::string& config = {});
  dds_entity_t get() const { return participant_.get(); }
  std::uint32_t domain() const { return domain_; }

 private:
  std::uint32_t domain_;
  Entity domain_entity_;  // only when `config` created the domain; deleted after the participant
  Entity participant_;
};

// The untyped halves; Writer<T> and Reader<T> below only add the sample type.
class WriterBase {
 public:
  WriterBase(const Participant& participant, const std::string& ros_topic,
             const dds_topic_descriptor_t& type, QosProfile qos);
  // Waits until at least `count` readers matched; false when `timeout` passed or stop asked.
  bool wait_for_readers(std::uint32_t count, std::chrono::milliseconds timeout,
                        const StopRequested& stop = {}) const;
  std::uint32_t matched_readers() const;
  // Waits until every matched reliable reader acknowledged everything written (best-effort
  // readers acknowledge nothing and are not waited for); false when `timeout` passed first.
  // A process that exits right after its last write would otherwise lose what is in flight.
  bool wait_for_acks(std::chrono::milliseconds timeout) const;
  const std::string& dds_topic() const { return dds_topic_; }

 protected:
  void write_sample(const void* sample) const;

 private:
  std::string dds_topic_;
  Entity topic_;
  Entity writer_;
};

class ReaderBase {
 public:
  ReaderBase(const Participant& participant, const std::string& ros_topic,
             const dds_topic_descriptor_t& type, QosProfile qos,
             ReaderHistory history = ReaderHistory::profile);
  bool wait_for_writers(std::uint32_t count, std::chrono::milliseconds timeout,
                        const StopRequested& stop = {}) const;
  std::uint32_t matched_writers() const;
  const std::string& dds_topic() const { return dds_topic_; }
  dds_entity_t get() const { return reader_.get(); }
  void return_loan(void* sample) const;

 protected:
  // The next valid sample on loan from Cyclone (nullptr when none arrived within `timeout` or
  // stop was asked); the caller returns it with return_loan.
  void* take_loan(std::chrono::milliseconds timeout, const StopRequested& stop) const;

 private:
  std::string dds_topic_;
  Entity topic_;
  Entity reader_;
  Entity waitset_;
  dds_entity_t data_available_ = 0;  // a read condition attached to waitset_, owned by reader_
};

template <class Msg>
class Writer : public WriterBase {
 public:
  using WriterBase::WriterBase;
  void write(const Msg& msg) const { write_sample(&msg); }
};

// A sample Cyclone lent: its strings and sequences live until the Loan is destroyed.
template <class Msg>
class Loan {
 public:
  Loan(const ReaderBase* reader, void* sample) : reader_(reader), sample_(sample) {}
  ~Loan() { if (sample_) reader_->return_loan(sample_); }
  Loan(Loan&& other) noexcept
      : reader_(other.reader_), sample_(std::exchange(other.sample_, nullptr)) {}
  Loan& operator=(Loan&&) = delete;
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;
  const Msg& operator*() const { return *static_cast<const Msg*>(sample_); }
  const Msg* operator->() const { return static_cast<const Msg*>(sample_); }

 private:
  const ReaderBase* reader_;
  void* sample_;
};

template <class Msg>
class Reader : public ReaderBase {
 public:
  using ReaderBase::ReaderBase;
  std::optional<Loan<Msg>> take(std::chrono::milliseconds timeout,
                                const StopRequested& stop = {}) const {
    void* sample = take_loan(timeout, stop);
    if (!sample) return std::nullopt;
    return std::optional<Loan<Msg>>(std::in_place, this, sample);
  }
};

}  // namespace plexus::ros2
