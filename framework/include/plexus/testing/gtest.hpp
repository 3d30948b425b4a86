// plexus/testing/gtest.hpp — GoogleTest helpers for tests that read ../shared/data.
//
//   TEST(PcdSequence, ReadsLolaRecording) {
//     PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
//     ...use dir (a std::filesystem::path)...
//   }
//
// Skips the test with a message when the folder is absent, and fails it instead when the
// environment variable CI is "true", so a wrong path cannot turn tests into green skips.
#pragma once

#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#include "plexus/testing/stage_harness.hpp"

#define PLEXUS_REQUIRE_SHARED_DATA(VAR, SUB)                                                 \
  const std::filesystem::path VAR = ::plexus::testing::shared_data(SUB);                     \
  if (VAR.empty()) {                                                                         \
    const char* ci_ = std::getenv("CI");                                                     \
    if (ci_ != nullptr && std::strcmp(ci_, "true") == 0) {                                   \
      FAIL() << "CI=true but ../shared/data/" << (SUB) << " is missing";                     \
    }                                                                                        \
    GTEST_SKIP() << "../shared/data/" << (SUB) << " is absent; skipping";                    \
  }
