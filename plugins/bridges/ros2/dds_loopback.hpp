// dds_loopback.hpp — Cyclone DDS confined to this machine, for tests (issue 13: "All DDS traffic
// in tests stays on this machine").
//
//   plexus::ros2::Participant p(plexus::ros2::unique_test_domain(), plexus::ros2::loopback_config());
//   setenv("CYCLONEDDS_URI", plexus::ros2::loopback_config().c_str(), 1);  // for a child process
//
// The configuration binds Cyclone to 127.0.0.1, turns multicast off (so discovery is unicast)
// and names localhost as the only peer, which Cyclone then probes on the ports of participant
// indices 0..MaxAutoParticipantIndex. Usable both as CYCLONEDDS_URI's value (inline XML) and as
// dds_create_domain's configuration.
#pragma once

#include <cstdint>
#include <string>

namespace plexus::ros2 {

std::string loopback_config();

// A domain id unlikely to be in use by another test process running at the same time: derived
// from this process's id and a per-process counter, in 1..230 (0 is ROS's default, 232 the
// last one the default port mapping allows). Not a guarantee: tests also put the process id in
// their topic names (unique_test_topic) so two that share a domain still do not cross-talk.
std::uint32_t unique_test_domain();

// "/plexus_test_<pid>_<name>".
std::string unique_test_topic(const std::string& name);

}  // namespace plexus::ros2
