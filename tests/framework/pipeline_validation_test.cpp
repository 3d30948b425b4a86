// Tests of validation against the contracts: each error kind, located, all reported at once.
#include "plexus/pipeline.hpp"

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace plexus {
namespace {

using test::test_registry;

struct Checked {
  ValidatedPipeline pipeline;
  Diagnostics diagnostics;
};

Checked check(const std::string& yaml, const PluginRegistry& registry = test_registry()) {
  Checked c;
  PipelineConfig config = parse_pipeline_config(yaml, "p.yaml", "/pipelines", c.diagnostics);
  c.pipeline = validate_pipeline(config, registry, {"/out/run"}, c.diagnostics);
  return c;
}

const char* kHeader = "pipeline: t\nstages:\n";

TEST(Validation, AValidPipelineComesOutInTopologicalOrder) {
  auto c = check(std::string(kHeader) +
                 "  sink: { use: text_sink, inputs: { value: acc.value } }\n"
                 "  acc: { use: accumulate, inputs: { value: src.value } }\n"
                 "  src: { use: counter_source }\n");
  ASSERT_TRUE(c.diagnostics.ok()) << c.diagnostics.text();
  ASSERT_EQ(c.pipeline.stages.size(), 3u);
  EXPECT_EQ(c.pipeline.stages[0].id, "src");
  EXPECT_EQ(c.pipeline.stages[1].id, "acc");
  EXPECT_EQ(c.pipeline.stages[2].id, "sink");
  ASSERT_TRUE(c.pipeline.stages[2].inputs[0]);
  EXPECT_EQ(c.pipeline.stages[2].inputs[0]->stage, 1u);
  // Defaults filled in; the output path lands under the run's output folder.
  EXPECT_EQ(c.pipeline.stages[0].params.integer("count"), 10);
  EXPECT_EQ(c.pipeline.stages[2].params.path("path"), "/out/run/values.txt");
}

// `clock:` must name an enabled source; each mistake at the clock's value.
TEST(Validation, TheClockNamesAnEnabledSource) {
  const std::string stages =
      "stages:\n"
      "  camera: { use: counter_source }\n"
      "  spare: { use: counter_source, enabled: false }\n"
      "  acc: { use: accumulate, inputs: { value: camera.value } }\n";
  auto ok = check("pipeline: t\nclock: camera\n" + stages);
  EXPECT_TRUE(ok.diagnostics.ok()) << ok.diagnostics.text();
  EXPECT_NE(ok.pipeline.resolved_yaml().find("\nclock: camera\n"), std::string::npos);

  auto typo = check("pipeline: t\nclock: camra\n" + stages);
  ASSERT_EQ(typo.diagnostics.items().size(), 1u) << typo.diagnostics.text();
  EXPECT_EQ(typo.diagnostics.items()[0].where.line, 2);
  EXPECT_EQ(typo.diagnostics.items()[0].where.column, 8);
  EXPECT_NE(typo.diagnostics.text().find("'clock' names stage 'camra', which the pipeline does "
                                         "not have (did you mean 'camera'?); its sources are "
                                         "camera"),
            std::string::npos) << typo.diagnostics.text();
  auto filter = check("pipeline: t\nclock: acc\n" + stages);
  EXPECT_NE(filter.diagnostics.text().find("'clock' names stage 'acc' (accumulate), a filter"),
            std::string::npos) << filter.diagnostics.text();
  auto disabled = check("pipeline: t\nclock: spare\n" + stages);
  EXPECT_NE(disabled.diagnostics.text().find("'clock' names stage 'spare', which is disabled"),
            std::string::npos) << disabled.diagnostics.text();
}

TEST(Validation, UnknownStageTypeSuggestsAndListsFailedLibraries) {
  const PluginRegistry with_bad = PluginRegistry::load(
      {test::binary_dir() / "tests" / "plugins", test::binary_dir() / "tests" / "bad_plugins"});
  auto c = check(std::string(kHeader) + "  src: { use: counter_sourse }\n", with_bad);
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  const auto& e = c.diagnostics.items()[0];
  EXPECT_EQ(e.where.line, 3);
  EXPECT_EQ(e.where.column, 15);
  EXPECT_NE(e.message.find("unknown stage type 'counter_sourse' (did you mean 'counter_source'?)"),
            std::string::npos) << e.message;
  EXPECT_NE(e.message.find("libraries that failed to load"), std::string::npos);
  EXPECT_NE(e.message.find("undefined symbol: plexus_test_function_nobody_defines"),
            std::string::npos) << e.message;
}

TEST(Validation, ParameterErrorsAreLocatedAtTheValue) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source, params: { count: -1, strat: 2, delay_ms: x } }\n"
                 "  f:\n"
                 "    use: fail_on\n"
                 "    inputs: { value: src.value }\n"
                 "    params: { frames: [1, a] }\n");
  const auto& items = c.diagnostics.items();
  ASSERT_EQ(items.size(), 4u) << c.diagnostics.text();
  EXPECT_EQ(items[0].str(),
            "p.yaml:3:52: error: stage 'src' (counter_source): unknown parameter 'strat' (did "
            "you mean 'start'?)");
  EXPECT_EQ(items[1].str(),
            "p.yaml:3:48: error: stage 'src' (counter_source): parameter 'count' = -1 is out of "
            "range [0, inf]");
  EXPECT_EQ(items[2].str(),
            "p.yaml:3:72: error: stage 'src' (counter_source): parameter 'delay_ms' must be an "
            "integer (ms), not 'x'");
  EXPECT_EQ(items[3].where.line, 7);
  EXPECT_EQ(items[3].where.column, 27);
  EXPECT_NE(items[3].message.find("list elements must be numbers, not 'a'"), std::string::npos);
}

TEST(Validation, PortErrors) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  a: { use: accumulate, inputs: { valu: src.value } }\n"
                 "  b: { use: accumulate, inputs: { value: src.vale } }\n"
                 "  c: { use: accumulate, inputs: { value: nobody.value } }\n"
                 "  d: { use: add, inputs: { b: src.value } }\n");
  const std::string t = c.diagnostics.text();
  EXPECT_NE(t.find("p.yaml:4:35: error: stage 'a' (accumulate): unknown input port 'valu' (did "
                   "you mean 'value'?)"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:4:"), std::string::npos);
  EXPECT_NE(t.find("stage 'a' (accumulate): required input 'value' (TestValue) is not connected"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:5:42: error: stage 'b' (accumulate): input 'value': stage 'src' "
                   "(counter_source) has no output 'vale' (did you mean 'value'?); its outputs: "
                   "value (TestValue)"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:6:42: error: stage 'c' (accumulate): input 'value' comes from stage "
                   "'nobody', which the pipeline does not have"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:7:26: error: stage 'd' (add): required input 'a' (TestValue) is not "
                   "connected"),
            std::string::npos) << t;
  EXPECT_EQ(c.diagnostics.items().size(), 5u) << t;
}

TEST(Validation, CyclesAreNamedStageByStage) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  x: { use: add, inputs: { a: src.value, b: z.sum } }\n"
                 "  y: { use: add, inputs: { a: x.sum } }\n"
                 "  z: { use: add, inputs: { a: y.sum } }\n"
                 "  sink: { use: text_sink, inputs: { value: z.sum } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  const std::string m = c.diagnostics.items()[0].message;
  // Located at the key of a stage on the cycle (lines 4-6, column 3).
  const auto& where = c.diagnostics.items()[0].where;
  EXPECT_GE(where.line, 4);
  EXPECT_LE(where.line, 6);
  EXPECT_EQ(where.column, 3);
  EXPECT_NE(m.find("the stages form a cycle:"), std::string::npos) << m;
  for (const char* id : {"x", "y", "z"}) EXPECT_NE(m.find(id), std::string::npos) << m;
  EXPECT_EQ(m.find("sink"), std::string::npos) << m;
}

TEST(Validation, AFeedbackEdgeClosesNoCycleAndOrdersNothing) {
  // The cycle above with its back edge read from the previous tick.
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  x: { use: add, inputs: { a: src.value, b: z.sum@previous } }\n"
                 "  y: { use: add, inputs: { a: x.sum } }\n"
                 "  z: { use: add, inputs: { a: y.sum } }\n");
  ASSERT_TRUE(c.diagnostics.ok()) << c.diagnostics.text();
  ASSERT_EQ(c.pipeline.stages.size(), 4u);
  EXPECT_EQ(c.pipeline.stages[1].id, "x");
  EXPECT_EQ(c.pipeline.stages[3].id, "z");
  ASSERT_TRUE(c.pipeline.stages[1].inputs[1]);
  EXPECT_TRUE(c.pipeline.stages[1].inputs[1]->previous_tick);
  EXPECT_EQ(c.pipeline.stages[1].inputs[1]->stage, 3u);
  EXPECT_FALSE(c.pipeline.stages[1].inputs[0]->previous_tick);
  EXPECT_NE(c.pipeline.resolved_yaml().find("b: z.sum@previous\n"), std::string::npos)
      << c.pipeline.resolved_yaml();
  // The cycle's message says how to write one.
  auto cycle = check(std::string(kHeader) +
                     "  src: { use: counter_source }\n"
                     "  x: { use: add, inputs: { a: src.value, b: x.sum } }\n");
  ASSERT_EQ(cycle.diagnostics.items().size(), 1u) << cycle.diagnostics.text();
  EXPECT_NE(cycle.diagnostics.text().find("the stages form a cycle: x -> x (a stage that should "
                                          "read an output of the previous tick reads it as "
                                          "STAGE.PORT@previous"),
            std::string::npos) << cycle.diagnostics.text();
}

TEST(Validation, FeedbackEdgesFeedOptionalInputsAndSourcesReadOnlyThem) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  x: { use: add, inputs: { a: x.sum@previous } }\n"
                 "  sim: { use: echo_source, inputs: { command: x.sum } }\n"
                 "  y: { use: add, inputs: { a: src.value, b: x.sum@prev } }\n");
  const std::string t = c.diagnostics.text();
  EXPECT_NE(t.find("p.yaml:4:31: error: stage 'x' (add): input 'a' reads 'x.sum@previous', the "
                   "previous tick's, which is empty on the first tick, but 'a' is a required "
                   "input"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:5:47: error: stage 'sim' (echo_source): input 'command' reads 'x.sum' "
                   "within the tick, but the sources run first in a tick; a source reads another "
                   "stage's output from the previous tick: write 'x.sum@previous'"),
            std::string::npos) << t;
  EXPECT_NE(t.find("p.yaml:6:45: error: stage 'y': input 'b': unknown '@prev' in 'x.sum@prev'; "
                   "the one suffix is @previous"),
            std::string::npos) << t;
  EXPECT_EQ(c.diagnostics.items().size(), 3u) << t;
}

TEST(Validation, InputsFromDisabledStagesAreErrorsAndDisabledStagesAreDropped) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  off: { use: accumulate, enabled: false, inputs: { value: src.value } }\n"
                 "  sink: { use: text_sink, inputs: { value: off.value } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  EXPECT_EQ(c.diagnostics.items()[0].where.line, 5);
  EXPECT_NE(c.diagnostics.items()[0].message.find("which is disabled"), std::string::npos);

  auto ok = check(std::string(kHeader) +
                  "  src: { use: counter_source }\n"
                  "  off: { use: no_such_type, enabled: false, params: { whatever: 1 } }\n");
  ASSERT_TRUE(ok.diagnostics.ok()) << ok.diagnostics.text();
  EXPECT_EQ(ok.pipeline.stages.size(), 1u);
}

TEST(Validation, PathsResolveByWhereTheyWereWritten) {
  test::TempDir dir;
  dir.write("data/x.txt", "x");
  Diagnostics d;
  PipelineConfig config = parse_pipeline_config(std::string(kHeader) +
                                                    "  src: { use: counter_source }\n"
                                                    "  f:\n"
                                                    "    use: fail_on\n"
                                                    "    inputs: { value: src.value }\n"
                                                    "    params: { must_exist: ../data/x.txt }\n"
                                                    "  s:\n"
                                                    "    use: text_sink\n"
                                                    "    inputs: { value: f.value }\n",
                                                "p.yaml", dir.path() / "pipelines", d);
  apply_override(config, "s.path=rel/out.txt", d);
  auto p = validate_pipeline(config, test_registry(), {"/out/run"}, d);
  ASSERT_TRUE(d.ok()) << d.text();
  EXPECT_EQ(p.stages[1].params.path("must_exist"), dir.path() / "data/x.txt");
  // A path given with --set resolves against the current directory, even an output path.
  EXPECT_EQ(p.stages[2].params.path("path"),
            (std::filesystem::current_path() / "rel/out.txt").lexically_normal());
}

TEST(Validation, ResolvedYamlHoldsEveryParameterAndReadsBack) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source, params: { count: 3 } }\n"
                 "  sink: { use: text_sink, inputs: { value: src.value } }\n"
                 "  off: { use: accumulate, enabled: false }\n");
  ASSERT_TRUE(c.diagnostics.ok()) << c.diagnostics.text();
  const std::string yaml = c.pipeline.resolved_yaml();
  EXPECT_NE(yaml.find("      count: 3\n      delay_ms: 0\n      stamp_ms: 0\n      start: 0\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("      path: \"/out/run/values.txt\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  off:\n    use: accumulate\n    enabled: false\n"), std::string::npos);
  Diagnostics again;
  auto reread = parse_pipeline_config(yaml, "resolved.yaml", "/", again);
  auto valid = validate_pipeline(reread, test_registry(), {"/elsewhere"}, again);
  ASSERT_TRUE(again.ok()) << again.text();
  EXPECT_EQ(valid.stages[1].params.path("path"), "/out/run/values.txt");
}

// --- What the contracts let validation know before any frame runs (issue: validate refuses
// what run would refuse). Each of these pipelines passed validation before, and failed at run
// time on the first frame.

TEST(ValidationConditionalOutputs, AnOutputItsStageDoesNotProduceWithTheseParamsIsRefused) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: grid_source }\n"
                 "  sink: { use: needs_grid, inputs: { value: src.extra } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  EXPECT_EQ(c.diagnostics.items()[0].str(),
            "p.yaml:4:45: error: stage 'sink' (needs_grid): input 'value' reads 'src.extra', "
            "which stage 'src' (grid_source) does not produce with its parameters: it has "
            "'extra' only when `extra` is set");
  auto ok = check(std::string(kHeader) +
                  "  src: { use: grid_source, params: { extra: 4 } }\n"
                  "  sink: { use: text_sink, inputs: { value: src.extra } }\n");
  EXPECT_TRUE(ok.diagnostics.ok()) << ok.diagnostics.text();
}

TEST(ValidationConditionalOutputs, AnyAlternativeSwitchesTheOutputOn) {
  const std::string sink = "  sink: { use: text_sink, inputs: { value: src.pose_value } }\n";
  auto off = check(std::string(kHeader) + "  src: { use: grid_source }\n" + sink);
  ASSERT_EQ(off.diagnostics.items().size(), 1u) << off.diagnostics.text();
  EXPECT_NE(off.diagnostics.items()[0].message.find(
                "it has 'pose_value' only when `mode` is posed or `pose_file` is set"),
            std::string::npos) << off.diagnostics.text();
  for (const char* params : {"{ mode: posed }", "{ pose_file: p.txt }"}) {
    auto on = check(std::string(kHeader) + "  src: { use: grid_source, params: " + params +
                    " }\n" + sink);
    EXPECT_TRUE(on.diagnostics.ok()) << params << ": " << on.diagnostics.text();
  }
}

TEST(ValidationPortProperties, AnUnorganizedValueCannotFeedAStageThatNeedsAGrid) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: grid_source }\n"
                 "  flat: { use: flatten, inputs: { value: src.value } }\n"
                 "  kept: { use: keep_grid, inputs: { value: flat.value } }\n"
                 "  sink: { use: needs_grid, inputs: { value: kept.value } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  // Followed through keep_grid back to the stage that decided it.
  EXPECT_EQ(c.diagnostics.items()[0].str(),
            "p.yaml:6:45: error: stage 'sink' (needs_grid): input 'value' needs organized = yes, "
            "but 'kept.value' has organized = no (decided by stage 'flat' (flatten))");
  auto ok = check(std::string(kHeader) +
                  "  src: { use: grid_source }\n"
                  "  kept: { use: keep_grid, inputs: { value: src.value } }\n"
                  "  sink: { use: needs_grid, inputs: { value: kept.value } }\n");
  EXPECT_TRUE(ok.diagnostics.ok()) << ok.diagnostics.text();
}

TEST(ValidationPortProperties, AnUnknownPropertyIsLeftToTheRunTimeCheck) {
  // counter_source says nothing about organization: only the stage can tell, per frame.
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  kept: { use: keep_grid, inputs: { value: src.value } }\n"
                 "  sink: { use: needs_grid, inputs: { value: kept.value } }\n");
  EXPECT_TRUE(c.diagnostics.ok()) << c.diagnostics.text();
}

TEST(ValidationPortProperties, FramesMustMatchWhatTheConsumerNeeds) {
  auto c = check(std::string(kHeader) +
                 "  cam: { use: grid_source }\n"
                 "  head: { use: grid_source, params: { frame: head, mode: posed } }\n"
                 "  wrong_sensor: { use: place, inputs: { value: cam.value, pose: head.pose_value } }\n"
                 "  not_a_pose: { use: place, inputs: { value: cam.value, pose: cam.value } }\n"
                 "  right: { use: place, inputs: { value: head.value, pose: head.pose_value } }\n"
                 "  sink: { use: needs_grid, inputs: { value: right.value } }\n");
  const auto& items = c.diagnostics.items();
  ASSERT_EQ(items.size(), 2u) << c.diagnostics.text();
  EXPECT_EQ(items[0].str(),
            "p.yaml:5:48: error: stage 'wrong_sensor' (place): input 'value' needs its frame to "
            "be the sensor_frame of input 'pose', but 'cam.value' has frame = camera (decided by "
            "stage 'cam' (grid_source)) and 'head.pose_value' has sensor_frame = head (decided by "
            "stage 'head' (grid_source))");
  EXPECT_EQ(items[1].str(),
            "p.yaml:6:63: error: stage 'not_a_pose' (place): input 'pose' needs frame = world, "
            "but 'cam.value' has frame = camera (decided by stage 'cam' (grid_source))");
}

TEST(ValidationChecks, AContradictionIsReportedAtTheParameterToChange) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  b: { use: band, params: { lo: 1.5, hi: 0.5 }, inputs: { value: src.value } }\n"
                 "  d: { use: band, params: { lo: 12 }, inputs: { value: src.value } }\n");
  const auto& items = c.diagnostics.items();
  ASSERT_EQ(items.size(), 2u) << c.diagnostics.text();
  EXPECT_EQ(items[0].str(),
            "p.yaml:4:42: error: stage 'b' (band): parameter 'hi' = 0.5: must be greater than lo "
            "(1.5)");
  // hi was left at its default: the stage is the place to point at.
  EXPECT_EQ(items[1].str(),
            "p.yaml:5:3: error: stage 'd' (band): parameter 'hi' = 10 (its default): must be "
            "greater than lo (12)");
}

TEST(ValidationChecks, ChecksRunOnlyOnWellTypedParameters) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  b: { use: band, params: { lo: x }, inputs: { value: src.value } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  EXPECT_NE(c.diagnostics.items()[0].message.find("parameter 'lo' must be a number (m)"),
            std::string::npos);
}

TEST(ValidationMessages, AnUnknownParameterWithoutACloseMatchListsTheParameters) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source, params: { leaf_size: 2 } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  EXPECT_EQ(c.diagnostics.items()[0].message,
            "stage 'src' (counter_source): unknown parameter 'leaf_size'; its parameters are "
            "count, start, delay_ms, stamp_ms");
}

TEST(ValidationMessages, AnUnknownStageTypeNamesTheSearchPathAndTheLibraryNames) {
  auto c = check(std::string(kHeader) + "  src: { use: lidar_source }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  const std::string& m = c.diagnostics.items()[0].message;
  EXPECT_NE(m.find("unknown stage type 'lidar_source'"), std::string::npos) << m;
  EXPECT_NE(m.find("; plugins are the libplexus_*.so libraries in the search path: " +
                   (test::binary_dir() / "tests" / "plugins").string()),
            std::string::npos) << m;
  EXPECT_NE(m.find("PLEXUS_PLUGIN_PATH"), std::string::npos) << m;
}

TEST(ValidationMessages, AnEmptyUseIsAnError) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: '' }\n"
                 "  sink: { use: text_sink, inputs: { value: src.value } }\n");
  ASSERT_EQ(c.diagnostics.items().size(), 1u) << c.diagnostics.text();
  EXPECT_EQ(c.diagnostics.items()[0].str(),
            "p.yaml:3:15: error: stage 'src': 'use' is empty: which stage type? (`plexus "
            "plugins` lists them)");
}

TEST(ValidationMessages, SetProblemsComeInCommandLineOrderAfterTheFilesOwn) {
  Diagnostics d;
  PipelineConfig config = parse_pipeline_config(
      std::string(kHeader) +
          "  src: { use: counter_source, params: { cuont: 1 } }\n"
          "  sink: { use: text_sink, inputs: { value: src.value } }\n",
      "p.yaml", "/pipelines", d);
  apply_override(config, "sink.delay_ms=x", d);
  apply_override(config, "src.count=-4", d);
  apply_override(config, "src.strat=1", d);
  validate_pipeline(config, test_registry(), {"/out"}, d);
  const auto& items = d.items();
  ASSERT_EQ(items.size(), 4u) << d.text();
  EXPECT_EQ(items[0].where.file, "p.yaml");
  EXPECT_EQ(items[1].str(),
            "--set 'sink.delay_ms=x':1:15: error: stage 'sink' (text_sink): parameter "
            "'delay_ms' must be an integer (ms), not 'x'");
  EXPECT_EQ(items[2].where.file, "--set 'src.count=-4'");
  EXPECT_EQ(items[3].where.file, "--set 'src.strat=1'");
  EXPECT_EQ(items[3].where.column, 5);
}

TEST(ValidationPaths, ARelativeOutputPathStaysInsideTheOutputFolder) {
  auto c = check(std::string(kHeader) +
                 "  src: { use: counter_source }\n"
                 "  a: { use: text_sink, params: { path: ../../elsewhere.txt }, inputs: { value: src.value } }\n"
                 "  b: { use: text_sink, params: { path: sub/../../x.txt }, inputs: { value: src.value } }\n"
                 "  c: { use: text_sink, params: { path: sub/../in.txt }, inputs: { value: src.value } }\n"
                 "  d: { use: text_sink, params: { path: /tmp/abs.txt }, inputs: { value: src.value } }\n");
  const auto& items = c.diagnostics.items();
  ASSERT_EQ(items.size(), 2u) << c.diagnostics.text();
  EXPECT_EQ(items[0].str(),
            "p.yaml:4:40: error: stage 'a' (text_sink): parameter 'path' = '../../elsewhere.txt' "
            "leaves the output folder /out/run: a relative output path stays inside it; write "
            "elsewhere with an absolute path");
  EXPECT_EQ(items[1].where.line, 5);
}

TEST(ValidationPaths, InputPathsMustBeWhatTheyClaimAndNeverAFifoOrADevice) {
  test::TempDir dir;
  dir.write("file.txt", "x");
  const auto fifo = dir.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto with = [&](const std::string& path) {
    Diagnostics d;
    auto config = parse_pipeline_config(
        std::string(kHeader) + "  src: { use: counter_source }\n"
                               "  f: { use: fail_on, params: { must_exist: '" + path +
            "' }, inputs: { value: src.value } }\n",
        "p.yaml", dir.path(), d);
    validate_pipeline(config, test_registry(), {"/out"}, d);
    return d.text();
  };
  EXPECT_EQ(with("file.txt"), "");
  EXPECT_NE(with("/dev/zero").find("p.yaml:4:44: error: stage 'f' (fail_on): parameter "
                                   "'must_exist': '/dev/zero' is a character device, not a "
                                   "regular file"),
            std::string::npos) << with("/dev/zero");
  EXPECT_NE(with("fifo").find("is a FIFO, not a regular file"), std::string::npos);
  EXPECT_NE(with("none.txt").find("no such file '" + (dir.path() / "none.txt").string() + "'"),
            std::string::npos);
  EXPECT_NE(with(".").find("is a folder; a file is expected"), std::string::npos);
}

// A yaml parameter keeps its nested value with every part's place; the contract's check
// reports a problem inside it at that part, not at the parameter.
TEST(ValidationYaml, ANestedValueIsKeptAndItsProblemsAreLocatedInside) {
  auto good = check(std::string(kHeader) +
                    "  src: { use: counter_source }\n"
                    "  f:\n"
                    "    use: weighted_sum\n"
                    "    inputs: { value: src.value }\n"
                    "    params:\n"
                    "      weights:\n"
                    "        - {w: 2}\n"
                    "        - {w: 0.5}\n");
  ASSERT_TRUE(good.diagnostics.ok()) << good.diagnostics.text();
  const RawValue& weights = good.pipeline.stages[1].params.yaml("weights");
  ASSERT_EQ(weights.items.size(), 2u);
  EXPECT_EQ(weights.items[1].entries[0].second.scalar, "0.5");
  EXPECT_EQ(weights.items[1].where.line, 10);
  EXPECT_NE(good.pipeline.resolved_yaml().find("weights: [{w: 2}, {w: 0.5}]"), std::string::npos)
      << good.pipeline.resolved_yaml();

  auto bad = check(std::string(kHeader) +
                   "  src: { use: counter_source }\n"
                   "  f:\n"
                   "    use: weighted_sum\n"
                   "    inputs: { value: src.value }\n"
                   "    params:\n"
                   "      weights:\n"
                   "        - {w: 2}\n"
                   "        - [0.5]\n");
  ASSERT_EQ(bad.diagnostics.items().size(), 1u) << bad.diagnostics.text();
  EXPECT_EQ(bad.diagnostics.items()[0].str(),
            "p.yaml:10:11: error: stage 'f' (weighted_sum): parameter 'weights': each item must be "
            "a mapping {w: number}, not a list");
}

}  // namespace
}  // namespace plexus
