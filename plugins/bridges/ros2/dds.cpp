// dds.cpp — see dds.hpp. Issue 13: ROS 2's wire conventions as rmw_cyclonedds_cpp applies them.
#include "dds.hpp"

#include <algorithm>
#include <cctype>
#include <thread>

#include "plexus/error.hpp"

namespace plexus::ros2 {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& dds_topic, dds_return_t rc) {
  throw Error("ros2: " + what + " on DDS topic '" + dds_topic + "': " + dds_strretcode(rc));
}

bool valid_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// A dds_qos_t freed on every path.
struct Qos {
  dds_qos_t* qos = dds_create_qos();
  ~Qos() { dds_delete_qos(qos); }
  Qos() = default;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
};

void apply_profile(dds_qos_t* qos, QosProfile profile) {
  switch (profile) {
    case QosProfile::sensor_data:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
      return;
    case QosProfile::reliable:
      // rmw_qos_profile_default; the writer's blocking time is Cyclone's (100 ms) since with
      // keep last it only blocks on resource limits, which are unlimited.
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
      return;
    case QosProfile::map:
      // A late subscriber (RViz started after the map was published) still gets the last map.
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      return;
    case QosProfile::reliable_keep_all:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE,
                           DDS_SECS(static_cast<int64_t>(kKeepAllMaxBlocking.count())));
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
      return;
  }
}

Entity create_topic(const Participant& participant, const std::string& dds_topic,
                    const dds_topic_descriptor_t& type) {
  const dds_entity_t topic =
      dds_create_topic(participant.get(), &type, dds_topic.c_str(), nullptr, nullptr);
  if (topic < 0) fail(std::string("cannot create the topic of type ") + type.m_typename,
                      dds_topic, topic);
  return Entity(topic);
}

// Polls `matched` every slice until it reaches `count`; bounded by `timeout`.
template <class Matched>
bool wait_for_count(Matched matched, std::uint32_t count, std::chrono::milliseconds timeout,
                    const StopRequested& stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  constexpr std::chrono::milliseconds kPoll{10};
  while (matched() < count) {
    if ((stop && stop()) || std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kPoll);
  }
  return true;
}

}  // namespace

std::string ros_topic_to_dds(const std::string& ros_topic) {
  const auto bad = [&](const std::string& why) {
    return Error("ros2: topic '" + ros_topic + "' " + why);
  };
  if (ros_topic.size() < 2 || ros_topic.front() != '/')
    throw bad("is not an absolute ROS 2 name (\"/foo\"): there is no node namespace to expand "
              "a relative one against");
  if (ros_topic.back() == '/') throw bad("ends with '/'");
  bool token_start = true;
  for (std::size_t i = 1; i < ros_topic.size(); ++i) {
    const char c = ros_topic[i];
    if (c == '/') {
      if (token_start) throw bad("has an empty token (\"//\")");
      token_start = true;
      continue;
    }
    if (!valid_name_char(c)) throw bad("holds '" + std::string(1, c) + "' (only A-Z a-z 0-9 _ /)");
    if (token_start && std::isdigit(static_cast<unsigned char>(c)))
      throw bad("has a token starting with a digit");
    token_start = false;
  }
  return "rt" + ros_topic;
}

std::string ros_type_to_dds(const std::string& ros_type) {
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  const bool shaped = first != std::string::npos && first > 0 && last == first + 4 &&
                      ros_type.compare(first, 5, "/msg/") == 0 && last + 1 < ros_type.size();
  if (!shaped)
    throw Error("ros2: type '" + ros_type + "' is not <package>/msg/<Type> "
                "(e.g. sensor_msgs/msg/PointCloud2)");
  return ros_type.substr(0, first) + "::msg::dds_::" + ros_type.substr(last + 1) + "_";
}

QosProfile qos_profile_from_name(const std::string& name) {
  if (name == "sensor_data") return QosProfile::sensor_data;
  if (name == "default" || name == "reliable") return QosProfile::reliable;
  if (name == "map") return QosProfile::map;
  if (name == "reliable_keep_all") return QosProfile::reliable_keep_all;
  throw Error("ros2: unknown QoS profile '" + name +
              "' (expected sensor_data, default, reliable, map or reliable_keep_all)");
}

const char* qos_profile_name(QosProfile profile) {
  switch (profile) {
    case QosProfile::sensor_data: return "sensor_data";
    case QosProfile::reliable: return "reliable";
    case QosProfile::map: return "map";
    case QosProfile::reliable_keep_all: return "reliable_keep_all";
  }
  return "?";
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Participant::Participant(std::uint32_t domain, const std::string& config) : domain_(domain) {
  if (domain > 232)
    throw Error("ros2: domain " + std::to_string(domain) +
                " is out of range (ROS_DOMAIN_ID 0..232 with DDS's default port mapping)");
  if (!config.empty()) {
    const dds_entity_t d = dds_create_domain(domain, config.c_str());
    if (d < 0)
      throw Error("ros2: cannot create DDS domain " + std::to_string(domain) +
                  " from the given configuration: " + dds_strretcode(d));
    domain_entity_ = Entity(d);
  }
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  if (p < 0)
    throw Error("ros2: cannot create a DDS participant on domain " + std::to_string(domain) +
                ": " + dds_strretcode(p));
  participant_ = Entity(p);
}

WriterBase::WriterBase(const Participant& participant, const std::string& ros_topic,
                       const dds_topic_descriptor_t& type, QosProfile profile)
    : dds_topic_(ros_topic_to_dds(ros_topic)),
      topic_(create_topic(participant, dds_topic_, type)) {
  Qos qos;
  apply_profile(qos.qos, profile);
  const dds_entity_t w = dds_create_writer(participant.get(), topic_.get(), qos.qos, nullptr);
  if (w < 0) fail(std::string("cannot create a writer (QoS ") + qos_profile_name(profile) + ")",
                  dds_topic_, w);
  writer_ = Entity(w);
}

void WriterBase::write_sample(const void* sample) const {
  const dds_return_t rc = dds_write(writer_.get(), sample);
  if (rc < 0) fail("write failed", dds_topic_, rc);
}

std::uint32_t WriterBase::matched_readers() const {
  dds_publication_matched_status_t status{};
  const dds_return_t rc = dds_get_publication_matched_status(writer_.get(), &status);
  if (rc < 0) fail("cannot read the matched-readers status", dds_topic_, rc);
  return status.current_count;
}

bool WriterBase::wait_for_acks(std::chrono::milliseconds timeout) const {
  const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count()));
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  if (rc < 0) fail("cannot wait for acknowledgements", dds_topic_, rc);
  return true;
}

bool WriterBase::wait_for_readers(std::uint32_t count, std::chrono::milliseconds timeout,
                                  const StopRequested& stop) const {
  return wait_for_count([this] { return matched_readers(); }, count, timeout, stop);
}

ReaderBase::ReaderBase(const Participant& participant, const std::string& ros_topic,
                       const dds_topic_descriptor_t& type, QosProfile profile,
                       ReaderHistory history)
    : dds_topic_(ros_topic_to_dds(ros_topic)),
      topic_(create_topic(participant, dds_topic_, type)) {
  Qos qos;
  apply_profile(qos.qos, profile);
  if (history == ReaderHistory::keep_all)
    dds_qset_history(qos.qos, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  const dds_entity_t r = dds_create_reader(participant.get(), topic_.get(), qos.qos, nullptr);
  if (r < 0) fail(std::string("cannot create a reader (QoS ") + qos_profile_name(profile) + ")",
                  dds_topic_, r);
  reader_ = Entity(r);
  const dds_entity_t ws = dds_create_waitset(participant.get());
  if (ws < 0) fail("cannot create a waitset", dds_topic_, ws);
  waitset_ = Entity(ws);
  data_available_ = dds_create_readcondition(reader_.get(), DDS_ANY_STATE);
  if (data_available_ < 0) fail("cannot create a read condition", dds_topic_, data_available_);
  const dds_return_t rc = dds_waitset_attach(waitset_.get(), data_available_, 0);
  if (rc < 0) fail("cannot attach the read condition to the waitset", dds_topic_, rc);
}

std::uint32_t ReaderBase::matched_writers() const {
  dds_subscription_matched_status_t status{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader_.get(), &status);
  if (rc < 0) fail("cannot read the matched-writers status", dds_topic_, rc);
  return status.current_count;
}

bool ReaderBase::wait_for_writers(std::uint32_t count, std::chrono::milliseconds timeout,
                                  const StopRequested& stop) const {
  return wait_for_count([this] { return matched_writers(); }, count, timeout, stop);
}

void* ReaderBase::take_loan(std::chrono::milliseconds timeout, const StopRequested& stop) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader_.get(), samples, info, 1, 1);
    if (n < 0) fail("take failed", dds_topic_, n);
    if (n > 0) {
      // Samples without data (a writer unregistered or disposed) carry nothing to deliver.
      if (info[0].valid_data) return samples[0];
      dds_return_loan(reader_.get(), samples, n);
      continue;
    }
    if (stop && stop()) return nullptr;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return nullptr;
    const auto slice = std::min<std::chrono::nanoseconds>(kWaitSlice, deadline - now);
    const dds_return_t rc = dds_waitset_wait(waitset_.get(), nullptr, 0, slice.count());
    if (rc < 0) fail("waiting for data failed", dds_topic_, rc);
  }
}

void ReaderBase::return_loan(void* sample) const {
  void* samples[1] = {sample};
  dds_return_loan(reader_.get(), samples, 1);
}

}  // namespace plexus::ros2
