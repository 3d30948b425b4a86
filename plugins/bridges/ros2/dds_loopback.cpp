// dds_loopback.cpp — see dds_loopback.hpp.
#include "dds_loopback.hpp"

#include <unistd.h>

#include <atomic>

namespace plexus::ros2 {

std::string loopback_config() {
  return R"(<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>)";
}

std::uint32_t unique_test_domain() {
  static std::atomic<std::uint32_t> counter{0};
  const auto pid = static_cast<std::uint32_t>(::getpid());
  return 1 + (pid * 7 + counter++ * 31) % 230;
}

std::string unique_test_topic(const std::string& name) {
  return "/plexus_test_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace plexus::ros2
