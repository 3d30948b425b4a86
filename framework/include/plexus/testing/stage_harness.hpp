// plexus/testing/stage_harness.hpp — run one stage type outside a pipeline, for tests.
//
//   plexus::testing::StageHarness voxel("voxel_grid", "{leaf: 0.02}");
//   voxel.set_input("cloud", cloud);
//   voxel.run();
//   auto out = voxel.output<plexus::Cloud>("cloud");
//
// The stage comes from a plugin library found the way `plexus run` finds it (PLEXUS_PLUGIN_PATH,
// which CTest sets to the build tree's plugin folder), and its parameters, given as a YAML
// mapping, go through the same validation as a pipeline file: a bad value throws plexus::Error
// with the same message `plexus validate` would print. Paths resolve against the current
// directory; output paths against `output_dir` (default: the current directory).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "plexus/results.hpp"
#include "plexus/stage.hpp"

namespace plexus::testing {

class StageHarness {
 public:
  explicit StageHarness(const std::string& stage_type, const std::string& params_yaml = "{}",
                        const std::filesystem::path& output_dir = {});
  ~StageHarness();
  StageHarness(const StageHarness&) = delete;
  StageHarness& operator=(const StageHarness&) = delete;

  template <class T>
  StageHarness& set_input(const std::string& port, std::shared_ptr<const T> value) {
    set_raw_input(port, PortTypeName<T>::value, std::move(value));
    return *this;
  }
  template <class T>
  StageHarness& set_input(const std::string& port, T value) {
    return set_input<T>(port, std::make_shared<const T>(std::move(value)));
  }
  void clear_inputs();

  // One tick: process() with the inputs set so far. Outputs of the previous tick are dropped.
  void run();
  // finish(): flush and close, as at the end of a run.
  void finish();

  bool ended() const;  // the source called end_of_stream() on the last tick
  bool has_output(const std::string& port) const;
  template <class T>
  std::shared_ptr<const T> output(const std::string& port) const {
    return std::static_pointer_cast<const T>(raw_output(port, PortTypeName<T>::value));
  }
  Results& results();
  std::int64_t frame() const;  // ticks run so far
  // What StageContext::tick_stamp() returns from the next run() on (a pipeline's clock).
  void set_tick_stamp(std::optional<Stamp> stamp);
  // From the next run() on, StageContext::stop_requested() is true (Ctrl-C during a wait).
  void request_stop();
  // The stamp a source set with set_stamp() on the last tick; nullopt when it set none.
  std::optional<Stamp> stamp() const;

 private:
  void set_raw_input(const std::string& port, const char* type, std::shared_ptr<const void> v);
  std::shared_ptr<const void> raw_output(const std::string& port, const char* type) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The folder `../shared/data/<sub>` beside the project root, or an empty path when it is
// absent. See gtest.hpp for the macro that skips (or, under CI=true, fails) a test then.
std::filesystem::path shared_data(const std::string& sub = "");

}  // namespace plexus::testing
