// tests/plugins/test_value.hpp — the port type of the test stages (port type "TestValue").
//
// A plugin-defined type: the test_stages plugin registers it in its manifest, which is how a
// real plugin adds a type the framework does not know.
#pragma once

#include <cstdint>

#include "plexus/port_type.hpp"

namespace plexus::test {

struct TestValue {
  std::int64_t value = 0;
};

}  // namespace plexus::test

PLEXUS_PORT_TYPE(plexus::test::TestValue, "TestValue")
