// plexus/testing/gtest.hpp — GoogleTest helpers: tests that read ../shared/data, and a
// scratch folder per test.
//
//   TEST(PcdSequence, ReadsLolaRecording) {
//     PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
//     ...use dir (a std::filesystem::path)...
//   }
//
// PLEXUS_REQUIRE_SHARED_DATA skips the test with a message when the folder is absent, and fails
// it instead when the environment variable CI is "true", so a wrong path cannot turn tests into
// green skips.
//
//   TEST(CloudPcd, WritesOneFilePerFrame) {
//     plexus::testing::ScratchDir out;       // a fresh folder, gone when the test ends
//     ...write into out / "clouds"...
//     EXPECT_EQ(plexus::testing::file_names(out / "clouds").size(), 3u);
//   }
//
//   class RoiPaths : public plexus::testing::SimdPaths {};   // both vector paths of a loop
//   INSTANTIATE_TEST_SUITE_P(Lanes, RoiPaths, plexus::testing::kSimdPaths);
//   TEST_P(RoiPaths, EqualsTheReference) { ... }
//
//   TEST(VoxelGrid, RefusesANegativeLeaf) {
//     EXPECT_NE(plexus::testing::params_error("voxel_grid", "{leaf: -1}").find("leaf"),
//               std::string::npos);
//   }
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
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

namespace plexus::testing {

// A fresh, empty folder under the system's temporary folder, named after the running test and
// the process, removed with its contents when the object goes. Tests running in parallel never
// share one; a test wanting two folders makes subfolders of one.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "plexus_";
    name += test != nullptr ? std::string(test->test_suite_name()) + "." + test->name() : "test";
    name += "_" + std::to_string(::getpid());
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& child) const {
    return path_ / child;
  }

 private:
  std::filesystem::path path_;
};

// The names of the entries of `dir`, sorted.
// A parameterized fixture that runs its tests on the AVX2 path of plexus::use_avx2() (where the
// CPU has it) and on the baseline path (PLEXUS_NO_AVX2=1), the variable restored after.
class SimdPaths : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { ::setenv("PLEXUS_NO_AVX2", GetParam(), 1); }
  void TearDown() override { ::unsetenv("PLEXUS_NO_AVX2"); }
};
inline const auto kSimdPaths = ::testing::Values("0", "1");

// What `f` throws (any std::exception's message), or "" when it throws nothing.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

inline std::vector<std::string> file_names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The message of the plexus::Error that making a `stage_type` stage with these parameters
// throws (what `plexus validate` would print for them), or "" when they are accepted.
inline std::string params_error(const std::string& stage_type, const std::string& params_yaml) {
  try {
    StageHarness stage(stage_type, params_yaml);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace plexus::testing
