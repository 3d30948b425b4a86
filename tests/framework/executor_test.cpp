// Tests of the executor: values through the graph, thread-count invariance, optional inputs,
// the error policies, configure errors, stopping on request.
#include "plexus/executor.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "test_value.hpp"

namespace plexus {
namespace {

using test::read_file;
using test::TempDir;
using test::test_registry;

ValidatedPipeline build(const std::string& yaml, const std::filesystem::path& out) {
  Diagnostics d;
  auto config = parse_pipeline_config(yaml, "t.yaml", out, d);
  auto pipeline = validate_pipeline(config, test_registry(), {out}, d);
  if (!d.ok()) throw PipelineError(d);
  return pipeline;
}

RunReport run(const ValidatedPipeline& p, RunOptions options = {}) {
  Executor e(p, test_registry());
  return e.run(options);
}

const StageReport& stage(const RunReport& r, const std::string& id) {
  for (const auto& s : r.stages)
    if (s.id == id) return s;
  throw std::runtime_error("no stage " + id);
}

// Four stateful branches (running sums with different gains), joined pairwise.
const char* kFourBranches =
    "pipeline: four\n"
    "stages:\n"
    "  src: { use: counter_source, params: { count: 30, start: 1 } }\n"
    "  a: { use: accumulate, params: { gain: 1, delay_ms: 1 }, inputs: { value: src.value } }\n"
    "  b: { use: accumulate, params: { gain: 2 }, inputs: { value: src.value } }\n"
    "  c: { use: accumulate, params: { gain: 3, delay_ms: 1 }, inputs: { value: src.value } }\n"
    "  d: { use: accumulate, params: { gain: 5 }, inputs: { value: src.value } }\n"
    "  ab: { use: add, inputs: { a: a.value, b: b.value } }\n"
    "  cd: { use: add, inputs: { a: c.value, b: d.value } }\n"
    "  total: { use: add, inputs: { a: ab.sum, b: cd.sum } }\n"
    "  sink_a: { use: text_sink, params: { path: a.txt }, inputs: { value: a.value } }\n"
    "  sink_c: { use: text_sink, params: { path: c.txt, delay_ms: 1 }, inputs: { value: c.value } }\n"
    "  sink_total: { use: text_sink, params: { path: total.txt }, inputs: { value: total.sum } }\n";

TEST(Executor, ValuesFlowThroughTheGraphInTopologicalOrder) {
  TempDir dir;
  const auto report = run(build(kFourBranches, dir.path()));
  EXPECT_TRUE(report.failure.empty()) << report.failure;
  EXPECT_TRUE(report.end_of_stream);
  EXPECT_EQ(report.frames, 30);
  // After frame k (values 1..k+1): sum = (k+1)(k+2)/2, total = (1+2+3+5) * sum.
  const std::string total = read_file(dir.path() / "total.txt");
  EXPECT_NE(total.find("frame 0: 11\n"), std::string::npos);
  EXPECT_NE(total.find("frame 29: " + std::to_string(11 * 30 * 31 / 2) + "\n"), std::string::npos);
  EXPECT_EQ(stage(report, "sink_total").results.counters().at("lines"), 30);
  EXPECT_EQ(std::get<std::string>(stage(report, "sink_total").results.summaries().at("finished")),
            "yes");
  EXPECT_EQ(stage(report, "src").ms.count(), 31u);  // 30 frames + the call that ended the stream
  EXPECT_EQ(stage(report, "total").ms.count(), 30u);
  EXPECT_EQ(report.frame_ms.count(), 30u);
  ASSERT_EQ(report.processing_ms.count(), 30u);
  for (std::size_t i = 0; i < 30; ++i)
    EXPECT_LE(report.processing_ms.values()[i], report.frame_ms.values()[i]);
}

// What the sinks of `yaml` wrote into `files`, concatenated, at 1, 2 and 8 threads.
std::map<int, std::string> outputs_at_thread_counts(const std::string& yaml,
                                                    const std::vector<std::string>& files) {
  std::map<int, std::string> outputs;
  for (int threads : {1, 2, 8}) {
    TempDir dir;
    RunOptions options;
    options.threads = threads;
    const auto report = run(build(yaml, dir.path()), options);
    EXPECT_TRUE(report.failure.empty()) << report.failure;
    for (const auto& f : files) outputs[threads] += read_file(dir.path() / f);
  }
  return outputs;
}

TEST(Executor, OutputIsIdenticalAtOneTwoAndEightThreads) {
  auto outputs = outputs_at_thread_counts(kFourBranches, {"a.txt", "c.txt", "total.txt"});
  ASSERT_FALSE(outputs[1].empty());
  EXPECT_EQ(outputs[1], outputs[2]);
  EXPECT_EQ(outputs[1], outputs[8]);
}

TEST(Executor, OptionalInputsMayBeEmptyOnATick) {
  TempDir dir;
  const auto report = run(build(
      "pipeline: opt\nstages:\n"
      "  src: { use: counter_source, params: { count: 10 } }\n"
      "  half: { use: every_other, inputs: { value: src.value } }\n"
      "  add: { use: add, inputs: { a: src.value, b: half.value } }\n"
      "  sink: { use: text_sink, inputs: { value: add.sum } }\n",
      dir.path()));
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  EXPECT_EQ(stage(report, "add").results.counters().at("with_b"), 5);
  EXPECT_EQ(stage(report, "add").results.counters().at("without_b"), 5);
  const std::string out = read_file(dir.path() / "values.txt");
  EXPECT_NE(out.find("frame 2: 4\n"), std::string::npos) << out;  // 2 + 2
  EXPECT_NE(out.find("frame 3: 3\n"), std::string::npos) << out;  // 3 + nothing
}

TEST(Executor, AnEmptyRequiredInputIsAnErrorNamingTheProducer) {
  TempDir dir;
  std::vector<std::string> errors;
  RunOptions options;
  options.on_error = [&](const std::string& m) { errors.push_back(m); };
  const auto report = run(build(
      "pipeline: req\nstages:\n"
      "  src: { use: counter_source }\n"
      "  half: { use: every_other, inputs: { value: src.value } }\n"
      "  acc: { use: accumulate, inputs: { value: half.value } }\n",
      dir.path()), options);
  EXPECT_EQ(report.frames, 1);
  EXPECT_EQ(report.failure,
            "pipeline 'req', stage 'acc' (accumulate), frame 1: required input 'value' is "
            "empty: stage 'half' produced no 'value' on this frame");
  ASSERT_EQ(errors.size(), 1u);
}

TEST(Executor, OnErrorStopEndsTheRunAndStillFinishesEveryStage) {
  TempDir dir;
  const auto report = run(build(
      "pipeline: t\nstages:\n"
      "  src: { use: counter_source }\n"
      "  f: { use: fail_on, params: { frames: [3] }, inputs: { value: src.value } }\n"
      "  sink: { use: text_sink, inputs: { value: f.value } }\n",
      dir.path()));
  EXPECT_EQ(report.failure, "pipeline 't', stage 'f' (fail_on), frame 3: planned failure");
  EXPECT_EQ(report.frames, 3);
  EXPECT_EQ(read_file(dir.path() / "values.txt"), "frame 0: 0\nframe 1: 1\nframe 2: 2\n");
  EXPECT_EQ(stage(report, "f").errors, 1);
  EXPECT_EQ(stage(report, "sink").results.summaries().count("finished"), 1u);
}

TEST(Executor, OnErrorSkipFrameSkipsOnlyWhatDependsOnTheFailure) {
  TempDir dir;
  std::vector<std::string> errors;
  RunOptions options;
  options.on_error = [&](const std::string& m) { errors.push_back(m); };
  const auto report = run(build(
      "pipeline: t\non_error: skip_frame\nstages:\n"
      "  src: { use: counter_source, params: { count: 8 } }\n"
      "  f: { use: fail_on, params: { frames: [3, 5] }, inputs: { value: src.value } }\n"
      "  sink: { use: text_sink, params: { path: f.txt }, inputs: { value: f.value } }\n"
      "  other: { use: text_sink, params: { path: other.txt }, inputs: { value: src.value } }\n",
      dir.path()), options);
  EXPECT_TRUE(report.failure.empty()) << report.failure;
  EXPECT_EQ(report.frames, 8);
  EXPECT_EQ(report.skipped_frames, 2);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[1], "pipeline 't', stage 'f' (fail_on), frame 5: planned failure");
  EXPECT_EQ(read_file(dir.path() / "f.txt"),
            "frame 0: 0\nframe 1: 1\nframe 2: 2\nframe 4: 4\nframe 6: 6\nframe 7: 7\n");
  EXPECT_EQ(stage(report, "other").results.counters().at("lines"), 8);
  EXPECT_EQ(stage(report, "sink").skipped, 2);
}

TEST(Executor, AParamErrorFromConfigureIsLocatedAtTheParameter) {
  TempDir dir;
  // Validation sees the file; it is gone by the time the stage opens it.
  const auto file = dir.write("here.txt", "x");
  const auto p = build(
      "pipeline: t\nstages:\n"
      "  src: { use: counter_source }\n"
      "  f:\n"
      "    use: fail_on\n"
      "    inputs: { value: src.value }\n"
      "    params: { must_exist: here.txt }\n",
      dir.path());
  std::filesystem::remove(file);
  try {
    Executor e(p, test_registry());
    FAIL() << "configure should have failed";
  } catch (const PipelineError& e) {
    ASSERT_EQ(e.diagnostics().items().size(), 1u);
    const auto& item = e.diagnostics().items()[0];
    EXPECT_EQ(item.where.line, 7);
    EXPECT_EQ(item.where.column, 27);
    EXPECT_NE(item.message.find("stage 'f' (fail_on): parameter 'must_exist': no such file"),
              std::string::npos) << item.message;
  }
}

TEST(Executor, AProblemInsideAYamlParameterFromConfigureIsLocatedThere) {
  TempDir dir;
  const auto p = build(
      "pipeline: t\nstages:\n"
      "  src: { use: counter_source }\n"
      "  f:\n"
      "    use: weighted_sum\n"
      "    inputs: { value: src.value }\n"
      "    params: { weights: [{w: 1}, {w: -2}] }\n",
      dir.path());
  try {
    Executor e(p, test_registry());
    FAIL() << "configure should have failed";
  } catch (const PipelineError& e) {
    ASSERT_EQ(e.diagnostics().items().size(), 1u);
    EXPECT_EQ(e.diagnostics().items()[0].str(),
              "t.yaml:7:37: error: stage 'f' (weighted_sum): parameter 'weights': a weight must "
              "not be negative");
  }
}

TEST(Executor, AParameterReadAsTheWrongTypeIsAPluginBugNotAPipelineLine) {
  TempDir dir;
  const auto p = build(
      "pipeline: t\nstages:\n"
      "  src: { use: counter_source }\n"
      "  m: { use: misreads_param, inputs: { value: src.value } }\n",
      dir.path());
  try {
    Executor e(p, test_registry());
    FAIL() << "configure should have failed";
  } catch (const PipelineError& e) {
    ASSERT_EQ(e.diagnostics().items().size(), 1u);
    const auto& item = e.diagnostics().items()[0];
    EXPECT_EQ(item.where.line, 0) << item.str();  // no line of the pipeline file is at fault
    EXPECT_NE(item.where.file.find("libplexus_test_stages.so"), std::string::npos) << item.str();
    EXPECT_NE(item.message.find("stage 'm' (misreads_param): plugin bug in plugin test_stages "),
              std::string::npos) << item.message;
    EXPECT_NE(item.message.find("read parameter 'gain' as int, but its contract declares it "
                                "double"),
              std::string::npos) << item.message;
  }
}

TEST(Executor, ARunInWhichEveryFrameFailedHasFailedEvenWhenSkipping) {
  TempDir dir;
  const auto report = run(build(
      "pipeline: t\non_error: skip_frame\nstages:\n"
      "  src: { use: counter_source, params: { count: 3 } }\n"
      "  f: { use: fail_on, params: { frames: [0, 1, 2] }, inputs: { value: src.value } }\n",
      dir.path()));
  EXPECT_EQ(report.frames, 3);
  EXPECT_EQ(report.skipped_frames, 3);
  EXPECT_EQ(report.failure,
            "pipeline 't': every one of its 3 frames failed (on_error: skip_frame skipped them "
            "all)");
  const auto partly = run(build(
      "pipeline: t\non_error: skip_frame\nstages:\n"
      "  src: { use: counter_source, params: { count: 3 } }\n"
      "  f: { use: fail_on, params: { frames: [0, 2] }, inputs: { value: src.value } }\n",
      dir.path()));
  EXPECT_EQ(partly.skipped_frames, 2);
  EXPECT_TRUE(partly.failure.empty()) << partly.failure;
}

TEST(Executor, StopsAfterTheCurrentFrameWhenAsked) {
  TempDir dir;
  std::atomic<bool> stop{false};
  RunOptions options;
  options.stop_requested = &stop;
  options.threads = 2;
  options.on_frame = [&](std::int64_t done) {
    if (done == 4) stop = true;
  };
  const auto report = run(build(kFourBranches, dir.path()), options);
  EXPECT_TRUE(report.interrupted);
  EXPECT_FALSE(report.end_of_stream);
  EXPECT_EQ(report.frames, 4);
  EXPECT_EQ(stage(report, "sink_total").results.counters().at("lines"), 4);
  EXPECT_EQ(stage(report, "sink_total").results.summaries().count("finished"), 1u);
  const std::string total = read_file(dir.path() / "total.txt");
  EXPECT_EQ(std::count(total.begin(), total.end(), '\n'), 4);
}

TEST(Executor, ObserversSeeEachTicksOutputs) {
  TempDir dir;
  const auto p = build(kFourBranches, dir.path());
  Executor e(p, test_registry());
  std::vector<std::int64_t> totals;
  RunOptions options;
  options.max_frames = 3;
  options.on_frame = [&](std::int64_t) {
    totals.push_back(e.output<test::TestValue>("total", "sum")->value);
  };
  e.run(options);
  EXPECT_EQ(totals, (std::vector<std::int64_t>{11, 33, 66}));
  EXPECT_THROW(e.output<test::TestValue>("nobody", "sum"), std::invalid_argument);
  EXPECT_THROW(e.output<test::TestValue>("total", "nothing"), std::invalid_argument);
}

TEST(Executor, MaxFramesLimitsTheRun) {
  TempDir dir;
  RunOptions options;
  options.max_frames = 7;
  const auto report = run(build(kFourBranches, dir.path()), options);
  EXPECT_EQ(report.frames, 7);
  EXPECT_FALSE(report.end_of_stream);
}

TEST(Executor, ThePipelinesFramesKeyLimitsTheRunUnlessOverridden) {
  TempDir dir;
  const auto p = build(std::string("frames: 4\n") + kFourBranches, dir.path());
  EXPECT_EQ(run(p).frames, 4);
  RunOptions options;
  options.max_frames = 6;
  EXPECT_EQ(run(p, options).frames, 6);
}

// The pipeline's clock runs before the other sources; its stamp is every tick's stamp.
TEST(Executor, TheClockSourcesStampIsEveryTicksStamp) {
  const std::string stages =
      "stages:\n"
      "  camera: { use: counter_source, params: { count: 5, stamp_ms: 100 } }\n"
      "  joints: { use: tick_stamp_source }\n"
      "  out: { use: text_sink, params: { path: stamps.txt }, inputs: { value: joints.value } }\n";
  for (int threads : {1, 8}) {
    TempDir dir;
    const auto report = run(build("pipeline: clocked\nclock: camera\nthreads: " +
                                      std::to_string(threads) + "\n" + stages,
                                  dir.path()));
    EXPECT_TRUE(report.failure.empty()) << report.failure;
    EXPECT_EQ(report.frames, 5);
    EXPECT_EQ(read_file(dir.path() / "stamps.txt"),
              "frame 0: 0\nframe 1: 100\nframe 2: 200\nframe 3: 300\nframe 4: 400\n")
        << threads << " threads";
  }
  TempDir dir;
  const auto unclocked = run(build("pipeline: unclocked\n" + stages, dir.path()));
  EXPECT_NE(read_file(dir.path() / "stamps.txt").find("frame 0: -1\n"), std::string::npos);
}

TEST(Executor, AClockThatSetsNoStampIsAPluginBugAndTheOtherSourcesSkip) {
  TempDir dir;
  const auto report = run(build("pipeline: p\nclock: camera\n"
                                "stages:\n"
                                "  camera: { use: counter_source, params: { count: 5 } }\n"
                                "  joints: { use: tick_stamp_source }\n"
                                "  out: { use: text_sink, params: { path: s.txt }, "
                                "inputs: { value: joints.value } }\n",
                                dir.path()));
  EXPECT_NE(report.failure.find("stage 'camera' (counter_source), frame 0: plugin bug in"),
            std::string::npos) << report.failure;
  EXPECT_NE(report.failure.find("it is the pipeline's clock but set no stamp"),
            std::string::npos) << report.failure;
  EXPECT_EQ(stage(report, "joints").ms.count(), 0u) << "the other sources ran without a stamp";
}

// A closed loop: the plant (a source) takes the controller's command of the previous tick.
// sim_k = ctrl_{k-1} + 1 and ctrl_k = ctrl_{k-1} + 2 sim_k, so sim_k = 3^k.
const char* kClosedLoop =
    "pipeline: loop\n"
    "stages:\n"
    "  sim: { use: echo_source, params: { count: 8 }, inputs: { command: ctrl.value@previous } }\n"
    "  ctrl: { use: accumulate, params: { gain: 2, delay_ms: 1 }, inputs: { value: sim.value } }\n"
    "  self: { use: add, inputs: { a: sim.value, b: self.sum@previous } }\n"
    "  out: { use: text_sink, params: { path: sim.txt }, inputs: { value: sim.value } }\n"
    "  sum: { use: text_sink, params: { path: self.txt }, inputs: { value: self.sum } }\n";

TEST(Executor, AFeedbackEdgeReadsThePreviousTicksOutputAndIsEmptyOnTheFirst) {
  auto outputs = outputs_at_thread_counts(kClosedLoop, {"sim.txt", "self.txt"});
  EXPECT_EQ(outputs[1].substr(0, outputs[1].find("frame 4")),
            "frame 0: 1\nframe 1: 3\nframe 2: 9\nframe 3: 27\n");
  // A stage reading its own previous output: the running sum of 3^k.
  EXPECT_NE(outputs[1].find("frame 3: 40\n"), std::string::npos) << outputs[1];
  EXPECT_EQ(outputs[1], outputs[2]);
  EXPECT_EQ(outputs[1], outputs[8]);
}

// With a clock, only the clock's end ends the run; a source that runs dry is empty from then
// on, and says when it ended.
TEST(Executor, WithAClockASourceThatRunsDryIsEmptyFromThenOn) {
  TempDir dir;
  const auto report = run(build("pipeline: p\nclock: camera\n"
                                "stages:\n"
                                "  camera: { use: counter_source, params: { count: 6, stamp_ms: 10 } }\n"
                                "  short: { use: counter_source, params: { count: 2, start: 100 } }\n"
                                "  add: { use: add, inputs: { a: camera.value, b: short.value } }\n"
                                "  out: { use: text_sink, inputs: { value: add.sum } }\n",
                                dir.path()));
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  EXPECT_EQ(report.frames, 6);
  EXPECT_TRUE(report.end_of_stream);
  EXPECT_EQ(stage(report, "add").results.counters().at("with_b"), 2);
  EXPECT_EQ(stage(report, "add").results.counters().at("without_b"), 4);
  const auto& ended = stage(report, "short").results;
  EXPECT_EQ(ended.counters().at("ticks_after_end"), 4);
  EXPECT_EQ(std::get<double>(ended.summaries().at("stream_ended_at_frame")), 2.0);
  EXPECT_EQ(stage(report, "short").ms.count(), 3u) << "not run again after its end";

  // A required input from it fails, saying why.
  TempDir dir2;
  const auto failed = run(build("pipeline: p\nclock: camera\n"
                                "stages:\n"
                                "  camera: { use: counter_source, params: { count: 6, stamp_ms: 10 } }\n"
                                "  short: { use: counter_source, params: { count: 2 } }\n"
                                "  add: { use: add, inputs: { a: short.value, b: camera.value } }\n",
                                dir2.path()));
  EXPECT_NE(failed.failure.find("required input 'a' is empty: stage 'short' produced no 'value' "
                                "on this frame (its stream ended at frame 2)"),
            std::string::npos) << failed.failure;
}

TEST(Percentile, InterpolatesBetweenRanks) {
  EXPECT_EQ(percentile({}, 50), 0.0);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2}, 50), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5}, 100), 5.0);
  EXPECT_DOUBLE_EQ(percentile({0, 10}, 95), 9.5);
}

}  // namespace
}  // namespace plexus
