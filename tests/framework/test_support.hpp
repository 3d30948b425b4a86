// tests/framework/test_support.hpp — shared set-up for the framework tests: the registry of
// the test plugins, and pipelines written from YAML text into a temporary folder.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "plexus/pipeline.hpp"
#include "plexus/plugin_registry.hpp"

namespace plexus::test {

inline std::filesystem::path binary_dir() { return PLEXUS_TEST_BINARY_DIR; }

inline const PluginRegistry& test_registry() {
  static const PluginRegistry registry =
      PluginRegistry::load({binary_dir() / "tests" / "plugins"});
  return registry;
}

// A fresh folder per test, removed by the fixture.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("plexus_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace plexus::test
