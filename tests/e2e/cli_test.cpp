// End-to-end tests of the `plexus` command: exit codes, outputs, files, Ctrl-C, and the
// repository's own pipelines and generated docs.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plexus/testing/gtest.hpp"
#include "plexus/version.hpp"
#include "process.hpp"

namespace plexus::test {
namespace {

namespace fs = std::filesystem;

const std::string kExe = PLEXUS_EXE;
const fs::path kSource = PLEXUS_TEST_SOURCE_DIR;
const fs::path kBinary = PLEXUS_TEST_BINARY_DIR;
const std::string kTestPlugins = (kBinary / "tests" / "plugins").string();
const std::string kBadPlugins = (kBinary / "tests" / "bad_plugins").string();
const fs::path kFourBranches = kSource / "tests" / "e2e" / "pipelines" / "four_branches.yaml";

bool ci_requires_data() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

using plexus::test::file_contents;

ProcessResult plexus(std::vector<std::string> args, const std::vector<std::string>& env = {}) {
  args.insert(args.begin(), kExe);
  return run_process(args, env);
}

// plexus with only the test plugins.
ProcessResult plexus_t(std::vector<std::string> args) {
  args.insert(args.begin(), {"--plugin-path", kTestPlugins});
  return plexus(args, {"PLEXUS_PLUGIN_PATH"});
}

class CliTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  plexus::testing::ScratchDir scratch_;
  const fs::path dir_ = scratch_.path();
};

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  auto none = plexus({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("usage: plexus"), std::string::npos);
  auto unknown = plexus({"rnu"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown command 'rnu' (did you mean 'run'?)"), std::string::npos);
  auto missing = plexus({"run"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("missing PIPELINE"), std::string::npos) << missing.err;
  auto bad_frames = plexus({"run", kFourBranches.string(), "--frames", "ten"});
  EXPECT_EQ(bad_frames.exit_code, 2);
  EXPECT_NE(bad_frames.err.find("--frames must be an integer >= 1, not 'ten'"), std::string::npos);
  auto bad_option = plexus({"validate", kFourBranches.string(), "--fast"});
  EXPECT_EQ(bad_option.exit_code, 2);
  EXPECT_NE(bad_option.err.find("unknown option '--fast'"), std::string::npos);
  for (const char* cmd : {"run", "validate", "plugins", "describe", "graph", "compare"}) {
    auto help = plexus({cmd, "--help"});
    EXPECT_EQ(help.exit_code, 0) << cmd;
    EXPECT_NE(help.out.find(std::string("usage: plexus ") + cmd), std::string::npos) << cmd;
  }
}

TEST_F(CliTest, ValidateReportsEveryErrorLocatedOnStderr) {
  const auto file = write("bad.yaml",
                          "pipeline: bad\n"
                          "stages:\n"
                          "  src: { use: counter_source, params: { cuont: 3 } }\n"
                          "  acc: { use: accumulate, inputs: { value: src.valeu } }\n"
                          "  sink: { use: text_sink, inputs: { value: acc.value }, params: { delay_ms: 1.5 } }\n");
  auto r = plexus_t({"validate", file.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string f = file.string();
  EXPECT_NE(r.err.find(f + ":3:41: error: stage 'src' (counter_source): unknown parameter 'cuont' "
                           "(did you mean 'count'?)"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find(f + ":4:44: error: stage 'acc' (accumulate): input 'value': stage 'src' "
                           "(counter_source) has no output 'valeu' (did you mean 'value'?)"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find(f + ":5:77: error: stage 'sink' (text_sink): parameter 'delay_ms' must be "
                           "an integer (ms), not '1.5'"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 errors in " + f), std::string::npos) << r.err;

  auto ok = plexus_t({"validate", kFourBranches.string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("valid, 11 stages"), std::string::npos);
}

TEST_F(CliTest, SetValuesAreCheckedAndLocatedInTheArgument) {
  auto r = plexus_t({"validate", kFourBranches.string(), "--set", "a.gain=high", "--set",
                     "e.gain=1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--set 'a.gain=high':1:8: error: stage 'a' (accumulate): parameter 'gain' "
                       "must be an integer, not 'high'"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--set 'e.gain=1':1:1: error: the pipeline has no stage 'e'"),
            std::string::npos) << r.err;
}

TEST_F(CliTest, RunPrintsTheTableAndWritesStatsAndTheResolvedPipeline) {
  const fs::path out = dir_ / "out";
  const fs::path stats = dir_ / "stats.json";
  auto r = plexus_t({"run", kFourBranches.string(), "--out", out.string(), "--stats",
                     stats.string(), "--set", "source.count=12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("12 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stage       type             calls    median       p95    max ms"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sink_total.lines = 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("output: " + out.string()), std::string::npos) << r.out;

  const auto j = nlohmann::json::parse(file_contents(stats));
  EXPECT_EQ(j["frames"], 12);
  for (const char* k : {"median", "p95", "max"}) {
    EXPECT_TRUE(j["frame_ms"][k].is_number()) << k;
    EXPECT_TRUE(j["processing_ms"][k].is_number()) << k;
  }
  ASSERT_TRUE(j["stages"].contains("total"));
  EXPECT_EQ(j["stages"]["total"]["type"], "add");
  EXPECT_EQ(j["stages"]["total"]["calls"], 12);
  EXPECT_TRUE(j["stages"]["total"]["ms"]["p95"].is_number());
  EXPECT_EQ(j["stages"]["sink_total"]["results"]["lines"], 12);
  EXPECT_EQ(j["stages"]["sink_total"]["results"]["value"]["n"], 12);
  EXPECT_EQ(j["stages"]["sink_total"]["results"]["finished"], "yes");

  const std::string resolved = file_contents(out / "pipeline.resolved.yaml");
  EXPECT_NE(resolved.find("      count: 12\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("path: \"" + (out / "total.txt").string() + "\""), std::string::npos);
  const auto versions = nlohmann::json::parse(file_contents(out / "versions.json"));
  EXPECT_FALSE(versions["plexus"]["version"].get<std::string>().empty());
  EXPECT_EQ(versions["plugins"][0]["name"], "test_stages");
  EXPECT_EQ(versions["plugins"][0]["version"], versions["plexus"]["version"]);
  EXPECT_EQ(versions["stages"]["a"]["plugin"], "test_stages");
  // The resolved pipeline runs again as it is, writing the same sink output (its paths are
  // absolute: into `out` again).
  const std::string total = file_contents(out / "total.txt");
  ASSERT_FALSE(total.empty());
  fs::remove(out / "total.txt");
  auto again = plexus_t({"run", (out / "pipeline.resolved.yaml").string(), "--out",
                         (dir_ / "again").string(), "--quiet"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(file_contents(out / "total.txt"), total);
  EXPECT_TRUE(again.out.empty());
}

TEST_F(CliTest, SinkOutputIsByteIdenticalAtOneTwoAndEightThreads) {
  std::vector<std::string> outputs;
  for (const char* threads : {"1", "2", "8"}) {
    const fs::path out = dir_ / (std::string("t") + threads);
    auto r = plexus_t({"run", kFourBranches.string(), "--threads", threads, "--out", out.string(),
                       "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    outputs.push_back(file_contents(out / "a.txt") + "|" + file_contents(out / "d.txt") + "|" +
                      file_contents(out / "total.txt"));
    EXPECT_NE(file_contents(out / "pipeline.resolved.yaml").find(std::string("threads: ") + threads),
              std::string::npos);
  }
  EXPECT_GT(outputs[0].size(), 100u);
  EXPECT_EQ(outputs[0], outputs[1]);
  EXPECT_EQ(outputs[0], outputs[2]);
}

TEST_F(CliTest, CtrlCStopsAfterTheCurrentFrameAndStillWritesEverything) {
  const fs::path out = dir_ / "out";
  const fs::path stats = dir_ / "stats.json";
  const auto file = write("slow.yaml",
                          "pipeline: slow\n"
                          "stages:\n"
                          "  src: { use: counter_source, params: { count: 100000, delay_ms: 10 } }\n"
                          "  sink: { use: text_sink, inputs: { value: src.value } }\n");
  Process p = start_process({kExe, "--plugin-path", kTestPlugins, "run", file.string(), "--out",
                             out.string(), "--stats", stats.string()},
                            {"PLEXUS_PLUGIN_PATH"});
  // Wait until frames flow, then interrupt.
  for (int i = 0; i < 500 && !fs::exists(out / "versions.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(p.pid, SIGINT);
  auto r = wait_process(p);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 130) << "128 + SIGINT, so scripts can tell\n" << r.err;
  EXPECT_NE(r.err.find("stopped by Ctrl-C after"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(file_contents(stats));
  const int frames = j["frames"];
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 100000);
  EXPECT_EQ(j["interrupted"], true);
  const std::string lines = file_contents(out / "values.txt");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), frames);  // every frame, whole
  EXPECT_EQ(j["stages"]["sink"]["results"]["finished"], "yes");
}

TEST_F(CliTest, ARunTimeErrorExitsWithOneNamingPipelineStageTypeAndFrame) {
  const auto file = write("fail.yaml",
                          "pipeline: failing\n"
                          "stages:\n"
                          "  src: { use: counter_source }\n"
                          "  f: { use: fail_on, params: { frames: [2] }, inputs: { value: src.value } }\n");
  auto r = plexus_t({"run", file.string(), "--out", (dir_ / "o").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("pipeline 'failing', stage 'f' (fail_on), frame 2: planned failure"),
            std::string::npos) << r.err;
}

// A stage whose factory throws and one whose configure() refuses a parameter are both reported,
// at their places in the file, and the run does not start.
TEST_F(CliTest, AFailingFactoryAndAFailingConfigureAreReportedTogether) {
  const auto file = write("broken.yaml",
                          "pipeline: broken\n"
                          "stages:\n"
                          "  cam: { use: throws_when_made }\n"
                          "  f: { use: accumulate, inputs: { value: cam.value } }\n"
                          "  sink: { use: text_sink, params: { path: no/folder/v.txt }, inputs: { value: f.value } }\n");
  auto r = plexus_t({"run", file.string(), "--out", (dir_ / "o").string(), "--stats",
                     (dir_ / "stats.json").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.signal, 0);
  EXPECT_NE(r.err.find(file.string() + ":3:3: error: stage 'cam' (throws_when_made): no sensor "
                       "on this bus"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":5:43: error: stage 'sink' (text_sink): parameter "
                       "'path': cannot open"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "stats.json")) << "no frame ran";
}

TEST_F(CliTest, AMissingTypeNamesTheLibrariesThatFailedToLoad) {
  auto r = plexus({"--plugin-path", kBadPlugins, "validate", kFourBranches.string()},
                  {"PLEXUS_PLUGIN_PATH"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown stage type 'counter_source'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("libplexus_bad_abi.so: built against plexus ABI version 999"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("undefined symbol: plexus_test_function_nobody_defines"),
            std::string::npos) << r.err;
}

TEST_F(CliTest, PluginsListsLibrariesAndWarnsAboutFailures) {
  auto r = plexus({"--plugin-path", kTestPlugins, "--plugin-path", kBadPlugins, "plugins",
                   "--json"},
                  {"PLEXUS_PLUGIN_PATH"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The search path: the two folders given, then the one beside the executable.
  ASSERT_EQ(j["search_path"].size(), 3u);
  EXPECT_EQ(j["search_path"][0], kTestPlugins);
  const nlohmann::json* test_stages = nullptr;
  for (const auto& p : j["plugins"])
    if (p["name"] == "test_stages") test_stages = &p;
  ASSERT_NE(test_stages, nullptr) << r.out;
  EXPECT_EQ((*test_stages)["version"], plexus::project_version());
  EXPECT_EQ((*test_stages)["port_types"][0], "TestValue");
  EXPECT_EQ((*test_stages)["stages"].size(), 17u);
  EXPECT_EQ(j["failures"].size(), 4u);
  EXPECT_NE(r.err.find("warning: "), std::string::npos);
  EXPECT_NE(r.err.find("refused: stage type 'accumulate' is already provided by"),
            std::string::npos) << r.err;
}

TEST_F(CliTest, DescribeInThreeFormats) {
  auto text = plexus_t({"describe", "counter_source"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("counter_source (source)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("delay_ms : int = 0 [ms]  range [0, 10000]"), std::string::npos)
      << text.out;
  auto json = plexus_t({"describe", "fail_on", "--json"});
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["kind"], "filter");
  EXPECT_EQ(j["inputs"][0]["type"], "TestValue");
  EXPECT_EQ(j["params"][1]["role"], "input");
  auto md = plexus_t({"describe", "text_sink", "--markdown"});
  EXPECT_NE(md.out.find("## `text_sink` (sink)"), std::string::npos);
  EXPECT_NE(md.out.find("| `path` | path (output) | `values.txt` |"), std::string::npos) << md.out;
  auto missing = plexus_t({"describe", "acumulate"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("(did you mean 'accumulate'?)"), std::string::npos);
}

TEST_F(CliTest, GraphPrintsDotWithTypedPortLabels) {
  auto r = plexus_t({"graph", kFourBranches.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("digraph \"four_branches\" {", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"a\" [label=\"a\naccumulate (filter)\"];"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"source\" -> \"a\" [label=\"value → value\nTestValue\"];"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"b\" -> \"ab\" [label=\"value → b\nTestValue\", style=dotted];"),
            std::string::npos) << r.out;
}

TEST_F(CliTest, GraphDrawsAFeedbackEdgeDashedAndRunFollowsIt) {
  const fs::path loop = write("loop.yaml",
                              "pipeline: loop\n"
                              "stages:\n"
                              "  sim: { use: echo_source, params: { count: 4 },\n"
                              "         inputs: { command: ctrl.value@previous } }\n"
                              "  ctrl: { use: accumulate, inputs: { value: sim.value } }\n"
                              "  out: { use: text_sink, params: { path: sim.txt }, inputs: { value: sim.value } }\n");
  auto r = plexus_t({"graph", loop.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"ctrl\" -> \"sim\" [label=\"value → command\nTestValue\n(previous "
                       "tick)\", style=dashed, constraint=false];"),
            std::string::npos) << r.out;
  const fs::path out = dir_ / "loop";
  auto run = plexus_t({"run", loop.string(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // sim_k = ctrl_{k-1} + 1, ctrl_k = ctrl_{k-1} + sim_k: 1, 2, 4, 8.
  EXPECT_EQ(file_contents(out / "sim.txt"),
            "frame 0: 1\nframe 1: 2\nframe 2: 4\nframe 3: 8\n");
  EXPECT_NE(file_contents(out / "pipeline.resolved.yaml")
                .find("command: ctrl.value@previous"),
            std::string::npos);
}

TEST_F(CliTest, CompareScoresAndTimesEachBranch) {
  const fs::path out = dir_ / "report";
  auto r = plexus({"compare",
                   (kSource / "tests" / "e2e" / "pipelines" / "compare_two_tolerances.yaml").string(),
                   "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("branch   segmenter         mean F1  pooled F1  precision  recall  over  "
                       "under  median ms  p95 ms"),
            std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(file_contents(out / "report.json"));
  EXPECT_EQ(j["frames"], 6);
  ASSERT_EQ(j["branches"].size(), 2u);
  const auto& wide = j["branches"][0];
  const auto& narrow = j["branches"][1];
  EXPECT_EQ(wide["branch"], "tol_3cm");
  EXPECT_EQ(wide["segmenter"], "ransac_euclidean");
  EXPECT_EQ(wide["evaluator"], "eval_3cm");
  // The branch is what it alone computes: its voxel grid and segmenter, not the shared source
  // and world stages, nor its evaluator.
  EXPECT_EQ(wide["stages"], nlohmann::json::array({"voxel_a", "tol_3cm"}));
  EXPECT_EQ(narrow["stages"], nlohmann::json::array({"voxel_b", "tol_1cm"}));
  // 3 cm joins each synthetic object's voxels; 1 cm (the voxel size) shatters them.
  EXPECT_GE(wide["mean_f1"].get<double>(), 0.9);
  EXPECT_LT(narrow["mean_f1"].get<double>(), wide["mean_f1"].get<double>());
  EXPECT_GT(narrow["over"].get<double>(), 0);
  EXPECT_GT(wide["median_ms"].get<double>(), 0);
  EXPECT_GE(wide["p95_ms"].get<double>(), wide["median_ms"].get<double>());
  const std::string csv = file_contents(out / "report.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "branch,segmenter,mean F1,pooled F1,precision,recall,over,under,median ms,p95 ms");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(file_contents(out / "report.md").find("| tol_3cm | ransac_euclidean |"), std::string::npos);
  EXPECT_EQ(file_contents(out / "chart.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  auto no_out = plexus({"compare", kFourBranches.string()});
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.err.find("--out DIR is required"), std::string::npos);
  auto no_eval = plexus_t({"compare", kFourBranches.string(), "--out", (dir_ / "x").string(),
                           "--quiet"});
  EXPECT_EQ(no_eval.exit_code, 1);
  EXPECT_NE(no_eval.err.find("the pipeline has no segmentation_eval or self_identification_eval "
                             "stage"),
            std::string::npos)
      << no_eval.err;
}

// Ctrl-C during a comparison still writes the report, of the frames done, says so, and exits
// with 130 like an interrupted run.
TEST_F(CliTest, CtrlCDuringCompareReportsTheFramesDone) {
  const fs::path out = dir_ / "report";
  Process p = start_process(
      {kExe, "compare",
       (kSource / "tests" / "e2e" / "pipelines" / "compare_two_tolerances.yaml").string(),
       "--out", out.string(), "--quiet", "--set", "frames=100000", "--set",
       "source.frames=100000"},
      {});
  for (int i = 0; i < 1000 && !fs::exists(out / "versions.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(p.pid, SIGINT);
  auto r = wait_process(p);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const auto j = nlohmann::json::parse(file_contents(out / "report.json"));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_GT(j["frames"].get<int>(), 0);
  EXPECT_LT(j["frames"].get<int>(), 100000);
  EXPECT_EQ(j["branches"].size(), 2u);
  EXPECT_NE(file_contents(out / "report.md").find("stopped by Ctrl-C"), std::string::npos);
}

// The same four segmenters on 20 frames of the synthetic walk, objects 0.8–3.5 m ahead: all
// find the objects. depth_map and normal_region split them at 2–3 m (mean F1 0.52 and 0.61)
// while their neighbour rule grew only linearly with range (plexus/depth_jump.hpp).
TEST_F(CliTest, AbSegmentersOnTheSyntheticWalkFindTheObjectsFarAway) {
  const fs::path out = dir_ / "abs";
  auto r = plexus({"compare", (kSource / "pipelines" / "ab_segmenters_synthetic.yaml").string(),
                   "--out", out.string(), "--frames", "20", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(file_contents(out / "report.json"));
  EXPECT_EQ(j["frames"], 20);
  const std::map<std::string, double> floors = {
      {"ransac", 0.98}, {"global_plane", 0.98}, {"depth_map", 0.98}, {"normal_region", 0.90}};
  for (const auto& b : j["branches"]) {
    const std::string name = b["branch"];
    ASSERT_TRUE(floors.count(name)) << "no floor for branch " << name;
    EXPECT_GE(b["mean_f1"].get<double>(), floors.at(name)) << name;
  }
  EXPECT_EQ(j["branches"].size(), floors.size());
}

// The .oni recording end to end: 12 frames, then the stream ends; every frame's cloud and
// picture written, and the run says where the pictures went.
TEST_F(CliTest, KinectOniPipelinePlaysTheRecordingOnceAndDrawsIt) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "kinect_oni");
  const fs::path out = dir_ / "oni";
  auto r = plexus({"run", (kSource / "pipelines" / "kinect_oni.yaml").string(), "--out",
                   out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("12 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pictures.path = " + (out / "pictures").string()), std::string::npos)
      << r.out;
  auto count = [](const fs::path& dir, const char* ext) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
    return n;
  };
  EXPECT_EQ(count(out / "pictures", ".png"), 12);
  EXPECT_EQ(count(out / "clouds", ".pcd"), 12);
  EXPECT_EQ(file_contents(out / "pictures" / "frame_000011.png").substr(1, 3), "PNG");
}

// The repository's pipelines validate with the real plugins.
TEST_F(CliTest, EveryPipelineInTheRepositoryValidates) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "pipelines")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    auto r = plexus({"validate", entry.path().string()});
    // Validation checks that input files exist: a pipeline on the recordings needs them.
    if (r.exit_code != 0 && plexus::testing::shared_data().empty() &&
        r.err.find("/shared/data") != std::string::npos && !ci_requires_data()) {
      std::cout << "[ SKIPPED  ] " << entry.path() << ": ../shared/data is absent\n";
      continue;
    }
    // Plugins CMake skips when their libraries are missing (OpenCV contrib's rgbd_odometry,
    // Cyclone DDS's ros2 bridge): a pipeline using them is only checked where they are built.
    const std::string unknown = "unknown stage type '";
    if (const auto at = r.err.find(unknown); r.exit_code != 0 && at != std::string::npos) {
      const std::string type = r.err.substr(at + unknown.size(),
                                            r.err.find('\'', at + unknown.size()) - at - unknown.size());
      if ((type == "rgbd_odometry" || type.rfind("ros2_", 0) == 0) &&
          plexus({"describe", type}).exit_code != 0) {
        std::cout << "[ SKIPPED  ] " << entry.path() << ": its plugin for '" << type
                  << "' was not built (an optional dependency is missing)\n";
        continue;
      }
    }
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
  }
  EXPECT_GT(count, 0);
}

// The benchmark baselines validate too (with the baseline plugins).
TEST_F(CliTest, EveryBenchmarkPipelineValidates) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "bench")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    auto r = plexus({"--plugin-path", (kBinary / "bench" / "plugins").string(), "validate",
                     entry.path().string()});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
  }
  EXPECT_GT(count, 0);
}

// docs/stages.md is generated from the contracts; it must match what they say now.
TEST_F(CliTest, StageReferenceIsUpToDate) {
  auto r = plexus({"describe", "--all", "--markdown"}, {"PLEXUS_PLUGIN_PATH"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("## `voxel_grid` (filter)"), std::string::npos);
  EXPECT_EQ(r.out, file_contents(kSource / "docs" / "stages.md"))
      << "docs/stages.md is stale: regenerate it with\n"
         "  build/bin/plexus describe --all --markdown > docs/stages.md";
}

// --- validate refuses what run would refuse at frame 0, with the real plugins.

TEST_F(CliTest, ValidateRefusesAPoseOutputThatTheSourceDoesNotProduce) {
  const auto file = write("p.yaml",
                          "pipeline: p\n"
                          "stages:\n"
                          "  source: { use: pcd_sequence, params: { path: . } }\n"
                          "  world: { use: to_world, inputs: { cloud: source.cloud, pose: source.pose } }\n");
  auto r = plexus({"validate", file.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(file.string() + ":4:64: error: stage 'world' (to_world): input 'pose' "
                                        "reads 'source.pose', which stage 'source' (pcd_sequence) "
                                        "does not produce with its parameters: it has 'pose' only "
                                        "when `poses` is set or `format` is lepp3"),
            std::string::npos) << r.err;
}

TEST_F(CliTest, ValidateRefusesAnUnorganizedCloudForTheDepthMapSegmenter) {
  const std::string head =
      "pipeline: p\nstages:\n"
      "  source: { use: synthetic }\n"
      "  world: { use: to_world, inputs: { cloud: source.cloud, pose: source.pose } }\n"
      "  voxel: { use: voxel_grid, inputs: { cloud: world.cloud } }\n";
  const auto bad = write("bad.yaml", head + "  seg: { use: depth_map, inputs: { cloud: voxel.cloud } }\n");
  auto r = plexus({"validate", bad.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad.string() + ":6:43: error: stage 'seg' (depth_map): input 'cloud' needs "
                                       "organized = yes, but 'voxel.cloud' has organized = no "
                                       "(decided by stage 'voxel' (voxel_grid))"),
            std::string::npos) << r.err;
  // to_world keeps the camera's grid: that is what depth_map needs.
  const auto good = write("good.yaml", head + "  seg: { use: depth_map, inputs: { cloud: world.cloud } }\n");
  auto ok = plexus({"validate", good.string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST_F(CliTest, ValidateRefusesParametersThatContradictEachOther) {
  const auto lola = (kSource / "pipelines" / "lola.yaml").string();
  auto r = plexus({"validate", lola, "--set", "tracker.eps_max=0", "--set",
                   "segmenter.axis=[0,0,0]"});
  EXPECT_EQ(r.exit_code, 1);
  const auto eps = r.err.find("--set 'tracker.eps_max=0':1:17: error: stage 'tracker' "
                              "(obstacle_pool): parameter 'eps_max' = 0: obstacle_pool: eps_max "
                              "must be > 0 m");
  const auto axis = r.err.find("--set 'segmenter.axis=[0,0,0]':1:16: error: stage 'segmenter' "
                               "(ransac_euclidean): parameter 'axis' = [0, 0, 0]: axis must be a "
                               "non-zero vector");
  EXPECT_NE(eps, std::string::npos) << r.err;
  EXPECT_NE(axis, std::string::npos) << r.err;
  EXPECT_LT(eps, axis) << "in command-line order:\n" << r.err;

  const auto crop = write("crop.yaml",
                          "pipeline: p\nstages:\n"
                          "  source: { use: synthetic }\n"
                          "  crop: { use: crop_box, inputs: { cloud: source.cloud },\n"
                          "          params: { min: [0, 0, 1], max: [1, 1, 0.5] } }\n");
  auto c = plexus({"validate", crop.string()});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find(crop.string() + ":5:42: error: stage 'crop' (crop_box): parameter 'max' = "
                                        "[1, 1, 0.5]: crop_box: min must be below max on every "
                                        "axis, but on z min is 1 m and max is 0.5 m"),
            std::string::npos) << c.err;

  // Checks of parameters that depend on each other (lccp) or on their values' kind
  // (segmentation_eval's labels), both reported in one validation.
  const auto seg = write("seg.yaml",
                         "pipeline: p\nstages:\n"
                         "  source: { use: synthetic }\n"
                         "  seg: { use: lccp, inputs: { cloud: source.cloud },\n"
                         "         params: { voxel_resolution: 0.05, seed_resolution: 0.01 } }\n"
                         "  eval: { use: segmentation_eval,\n"
                         "          inputs: { clusters: seg.clusters, labels: source.labels },\n"
                         "          params: { invalid_labels: [1.5] } }\n");
  auto s = plexus({"validate", seg.string()});
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_NE(s.err.find(seg.string() + ":5:61: error: stage 'seg' (lccp): parameter "
                                       "'seed_resolution' = 0.01: seed_resolution is below "
                                       "voxel_resolution"),
            std::string::npos) << s.err;
  EXPECT_NE(s.err.find(seg.string() + ":8:37: error: stage 'eval' (segmentation_eval): parameter "
                                       "'invalid_labels' = [1.5]: 'invalid_labels' holds 1.5, "
                                       "which is not a label"),
            std::string::npos) << s.err;
}

TEST_F(CliTest, HostileInputsFoundByFuzzingAreClearErrors) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "");
  const fs::path cases = (data / "..").lexically_normal() / "fuzz-cases";
  if (!fs::is_directory(cases)) GTEST_SKIP() << "no " << cases;
  for (const char* name : {"yaml_manual_selfalias/selfalias.yaml",
                           "yaml_manual_laughs/laughs.yaml", "min_use_empty/p.yaml"}) {
    const fs::path file = cases / name;
    if (!fs::exists(file)) continue;
    auto r = plexus({"validate", file.string()});
    EXPECT_EQ(r.exit_code, 1) << name << "\n" << r.err;  // not a signal, not 0
    EXPECT_NE(r.err.find(file.string() + ":"), std::string::npos) << name << "\n" << r.err;
    EXPECT_NE(r.err.find(": error: "), std::string::npos) << name << "\n" << r.err;
  }
}

TEST_F(CliTest, AnUnknownStageTypeTellsWherePluginsAreLookedFor) {
  const auto file = write("p.yaml", "pipeline: p\nstages:\n  s: { use: lidar_source }\n");
  auto r = plexus_t({"validate", file.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown stage type 'lidar_source'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; plugins are the libplexus_*.so libraries in the search path: " +
                       kTestPlugins),
            std::string::npos) << r.err;
  auto d = plexus_t({"describe", "lidar_source"});
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(d.err.find("plugins are the libplexus_*.so libraries in the search path:\n    " +
                       kTestPlugins),
            std::string::npos) << d.err;
}

TEST_F(CliTest, ARunInWhichEveryFrameFailedExitsWithOne) {
  const auto file = write("p.yaml",
                          "pipeline: p\non_error: skip_frame\nstages:\n"
                          "  src: { use: counter_source, params: { count: 3 } }\n"
                          "  f: { use: fail_on, params: { frames: [0, 1, 2] }, inputs: { value: src.value } }\n");
  auto r = plexus_t({"run", file.string(), "--out", (dir_ / "out").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("every one of its 3 frames failed"), std::string::npos) << r.err;
}

TEST_F(CliTest, DescribeMarksRequiredParametersAndPortFacts) {
  auto r = plexus({"describe", "crop_box"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  min : list of numbers [3] (required) [m]\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("= required"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(organized = no; frame = the frame of input 'cloud')"),
            std::string::npos) << r.out;
  auto dm = plexus({"describe", "depth_map"});
  EXPECT_NE(dm.out.find("(needs organized = yes)"), std::string::npos) << dm.out;
}

}  // namespace
}  // namespace plexus::test
