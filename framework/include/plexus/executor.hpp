// plexus/executor.hpp — running a validated pipeline frame by frame (docs/architecture.md §5).
//
//   plexus::Executor executor(pipeline, registry);   // creates and configures every stage
//   plexus::RunOptions options;
//   options.max_frames = 100;
//   options.stop_requested = &g_sigint;               // Ctrl-C: stop after the current frame
//   plexus::RunReport report = executor.run(options);
//
// One tick per frame: the sources first (the pipeline's `clock:` before the others), then every
// other stage once its inputs are ready, on a pool of `threads` workers (1 = all on the
// calling thread). A feedback edge (STAGE.PORT@previous) reads what that port produced on the
// previous tick, fixed before the tick starts, so it orders nothing within the tick. Without
// a clock the run ends when any source ends its stream; with one, when the clock does, and a
// source that ends before it is empty from then on (its results count `ticks_after_end`). A stage instance never runs
// twice at once and ticks never overlap, so a stage's outputs depend only on its inputs and
// its own state: results are identical at any thread count. Every stage is timed on every
// tick. A stage that throws is reported with pipeline, stage id, type and frame; with
// `on_error: stop` the run ends there, with `skip_frame` the stages downstream of it skip that
// frame and the run goes on. finish() runs for every stage at the end, however the run ended.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "plexus/pipeline.hpp"
#include "plexus/port_type.hpp"
#include "plexus/results.hpp"
#include "plexus/series.hpp"

namespace plexus {

struct StageReport {
  std::string id;
  std::string type;
  Series ms;                  // one per call
  std::int64_t errors = 0;    // frames on which it threw
  std::int64_t skipped = 0;   // frames it did not run because an upstream stage failed
  Results results;
};

struct RunReport {
  std::string pipeline;
  std::int64_t frames = 0;        // ticks completed (including skipped frames)
  std::int64_t skipped_frames = 0;
  Series frame_ms;                // wall time of each completed tick
  Series processing_ms;           // the same without the sources (reading, decoding)
  std::vector<StageReport> stages;
  bool interrupted = false;       // stopped by stop_requested (Ctrl-C)
  bool end_of_stream = false;     // the clock (without one: a source) ended its stream
  // Non-empty when the run failed: it stopped on an error, or (on_error: skip_frame) every
  // frame failed.
  std::string failure;
};

struct RunOptions {
  std::int64_t max_frames = -1;  // < 0: the pipeline's `frames:`, else until the sources end
  int threads = 0;                              // 0: the pipeline's `threads`
  const std::atomic<bool>* stop_requested = nullptr;
  // Called after every tick with the number of frames done so far.
  std::function<void(std::int64_t frames_done)> on_frame;
  // Where stage errors are reported as they happen (skip_frame warnings, the failure).
  std::function<void(const std::string& message)> on_error;
};

class Executor {
 public:
  // Creates and configures every stage; a ParamError from configure() becomes a PipelineError
  // at the parameter's FILE:LINE:COL, any other configure() error one at the stage's.
  Executor(const ValidatedPipeline& pipeline, const PluginRegistry& registry);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  RunReport run(const RunOptions& options);

  // What `stage.port` produced on the current tick, for observers (tests, viewers): valid
  // inside RunOptions::on_frame, null when the stage produced nothing on that port. Throws
  // std::invalid_argument for an unknown stage or port and std::logic_error for another type.
  template <class T>
  std::shared_ptr<const T> output(const std::string& stage, const std::string& port) const {
    return std::static_pointer_cast<const T>(raw_output(stage, port, PortTypeName<T>::value));
  }
  std::shared_ptr<const void> raw_output(const std::string& stage, const std::string& port,
                                         const char* type) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};


}  // namespace plexus
