// tests/pipelines/baxter_pipeline_test.cpp — pipelines/baxter.yaml and baxter_compare.yaml end
// to end on the embedded baxter_scene (seed 001): the CLI run and its collision records, the
// previous method's radius by the seed's rule, and each branch of Table 1 near its measured
// figures.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plexus/executor.hpp"
#include "plexus/pipeline.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"
#include "process.hpp"

namespace plexus {
namespace {

namespace fs = std::filesystem;

const fs::path kPipelines = fs::path(PLEXUS_TEST_SOURCE_DIR) / "pipelines";

const PluginRegistry& registry() {
  static const PluginRegistry r = PluginRegistry::load(plugin_search_path({}));
  return r;
}

ValidatedPipeline load(const fs::path& file, const std::vector<std::string>& sets,
                       const fs::path& out) {
  Diagnostics d;
  auto config = load_pipeline_config(file, d);
  for (const auto& s : sets) apply_override(config, s, d);
  auto pipeline = validate_pipeline(config, registry(), {out}, d);
  if (!d.ok()) throw PipelineError(d);
  return pipeline;
}

double summary(const RunReport& report, const std::string& stage, const std::string& name) {
  for (const auto& s : report.stages)
    if (s.id == stage) return std::get<double>(s.results.summaries().at(name));
  throw std::runtime_error("no stage " + stage);
}

// The real CLI on the real pipeline: exit 0, one complete collision record per frame, both
// arms in each, and the hand found near the left arm once it passes.
TEST(BaxterPipeline, TheCliRunWritesACollisionRecordPerFrame) {
  plexus::testing::ScratchDir out;
  const auto r = test::run_process({PLEXUS_EXE, "run", (kPipelines / "baxter.yaml").string(),
                                    "--out", out.path().string(), "--frames", "90"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* printed : {"selfid.robot_points", "spheres.left_max_radius",
                              "collision.left_distance"})
    EXPECT_NE(r.out.find(printed), std::string::npos) << printed << " not in\n" << r.out;
  std::ifstream in(out.path() / "collisions.jsonl");
  std::string line;
  int frames = 0;
  double nearest_left = std::numeric_limits<double>::infinity();
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], frames);
    ASSERT_TRUE(j["arms"].contains("left") && j["arms"].contains("right")) << line;
    if (!j["arms"]["left"].is_null()) {
      nearest_left = std::min(nearest_left, j["arms"]["left"]["distance"].get<double>());
      EXPECT_EQ(j["arms"]["left"]["velocity"].size(), 3u);
    }
    ++frames;
  }
  EXPECT_EQ(frames, 90);
  EXPECT_LT(nearest_left, 0.3) << "no obstacle ever reported near the left arm";

  // A calibration that puts the skeleton away from the robot's points is an error that says
  // so, not a run that quietly finds nothing.
  const auto wrong = test::run_process(
      {PLEXUS_EXE, "run", (kPipelines / "baxter.yaml").string(), "--out",
       (out.path() / "wrong").string(), "--frames", "3",
       "--set", "fk.camera_from_robot={xyz: [0, 0, 20], rpy: [0, 0, 0]}"});
  EXPECT_EQ(wrong.exit_code, 1) << wrong.err;
  EXPECT_NE(wrong.err.find("stage 'roi' (skeleton_roi), frame 0"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("check the transform from robot to camera"), std::string::npos)
      << wrong.err;
}

using plexus::test::file_contents;

std::vector<std::optional<double>> left_distances(const fs::path& jsonl) {
  std::vector<std::optional<double>> out;
  std::ifstream in(jsonl);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const auto& left = j["arms"]["left"];
    out.push_back(left.is_null() ? std::nullopt
                                 : std::optional<double>(left["distance"].get<double>()));
  }
  return out;
}

// A session recorded from the embedded scene — 16-bit depth PNGs in millimetres and a
// stamped joint-state table — plays through the recorded-session pipeline of
// plugins/sources/joint_states/README.md (that very text), with the same collision distances
// as the scene gives directly, to the millimetre the PNGs keep.
TEST(BaxterPipeline, ARecordedSessionPlaysThroughTheSamePipeline) {
  plexus::testing::ScratchDir dir;
  const int frames = 100;  // the hand passes the left arm around frames 60 to 100
  fs::create_directories(dir.path() / "session" / "depth");
  {
    const ValidatedPipeline live =
        load(kPipelines / "baxter.yaml", {"frames=" + std::to_string(frames)}, dir.path() / "live");
    Executor executor(live, registry());
    std::ofstream table(dir.path() / "session" / "joint_states.csv");
    table.precision(17);
    RunOptions options;
    options.on_frame = [&](std::int64_t done) {
      const auto cloud = executor.output<Cloud>("scene", "cloud");
      const auto joints = executor.output<JointState>("scene", "joints");
      cv::Mat depth(int(cloud->points.height), int(cloud->points.width), CV_16UC1);
      for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
          const float z = cloud->points.at(u, v).z;
          depth.at<std::uint16_t>(v, u) = std::isfinite(z) ? std::uint16_t(std::lround(z * 1000.0f)) : 0;
        }
      char name[32];
      std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(done - 1));
      ASSERT_TRUE(cv::imwrite((dir.path() / "session" / "depth" / name).string(), depth));
      if (done == 1) {
        table << "stamp";
        for (const auto& n : joints->names) table << "," << n;
        table << "\n";
      }
      table << joints->stamp;
      for (double q : joints->positions) table << "," << q;
      table << "\n";
    };
    const RunReport report = executor.run(options);
    ASSERT_TRUE(report.failure.empty()) << report.failure;
  }
  const std::string readme =
      file_contents(fs::path(PLEXUS_TEST_SOURCE_DIR) / "plugins" / "sources" / "joint_states" / "README.md");
  const std::string marker = "<!-- baxter-recorded:begin -->\n```yaml\n";
  const auto begin = readme.find(marker);
  const auto end = readme.find("```\n<!-- baxter-recorded:end -->");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  std::string yaml = readme.substr(begin + marker.size(), end - begin - marker.size());
  const std::string extends = "extends: baxter.yaml";
  ASSERT_NE(yaml.find(extends), std::string::npos);
  yaml.replace(yaml.find(extends), extends.size(),
               "extends: " + (kPipelines / "baxter.yaml").string());
  std::ofstream(dir.path() / "baxter_recorded.yaml") << yaml;

  const auto r = test::run_process({PLEXUS_EXE, "run", (dir.path() / "baxter_recorded.yaml").string(),
                                    "--out", (dir.path() / "recorded").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto live = left_distances(dir.path() / "live" / "collisions.jsonl");
  const auto recorded = left_distances(dir.path() / "recorded" / "collisions.jsonl");
  ASSERT_EQ(recorded.size(), std::size_t(frames)) << "the recording ends with its last image";
  ASSERT_EQ(live.size(), recorded.size());
  int compared = 0;
  for (std::size_t f = 0; f < live.size(); ++f) {
    if (!live[f] || !recorded[f]) continue;
    EXPECT_NEAR(*recorded[f], *live[f], 0.01) << "frame " << f;
    ++compared;
  }
  EXPECT_GT(compared, 0) << "no frame had an obstacle near the left arm in both runs";
}

// The seed's rule for the previous method's radius (section 5): the smallest for which no
// ground-truth robot point of the ROI that could be an obstacle (within d_obs of an arm's
// movable links) lies outside it. Recomputed over the scene's whole period; the comparison
// pipeline must carry it (rounded up to the millimetre).
TEST(BaxterCompare, ThePreviousMethodsRadiusIsTheSeedsRule) {
  plexus::testing::ScratchDir out;
  const ValidatedPipeline pipeline =
      load(kPipelines / "baxter_compare.yaml", {"frames=300"}, out.path());
  const double d_obs = 0.3;
  double radius = 0.0;
  Executor executor(pipeline, registry());
  RunOptions options;
  options.on_frame = [&](std::int64_t) {
    const auto truth = executor.output<Labels>("scene", "truth_labels");
    const auto map = executor.output<IndexMap>("roi", "index_map");
    const auto distance = executor.output<PointScalars>("roi", "distance");
    const auto roi = executor.output<Cloud>("roi", "cloud");
    const auto skeleton = executor.output<Skeleton>("fk", "skeleton");
    std::vector<Eigen::Vector3f> movable;
    for (const auto& chain : skeleton->chains)
      for (std::size_t k = 0; k < chain.points.size(); ++k)
        if (chain.movable(chain.point_link[k])) movable.push_back(chain.points[k]);
    for (std::size_t i = 0; i < truth->values.size(); ++i) {
      const std::int32_t r = map->target[i];
      if (r < 0 || truth->values[i] != robot_category::robot) continue;
      const Eigen::Vector3f p = roi->points[std::size_t(r)].getVector3fMap();
      float to_arm = std::numeric_limits<float>::infinity();
      for (const auto& x : movable) to_arm = std::min(to_arm, (p - x).norm());
      if (to_arm < d_obs) radius = std::max(radius, double(distance->values[std::size_t(r)]));
    }
  };
  const RunReport report = executor.run(options);
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  const auto index = pipeline.index_of("previous");
  ASSERT_TRUE(index);
  const double written = pipeline.stages[*index].params.real("radius");
  EXPECT_GE(written, radius) << "a robot point lies outside the previous method's radius";
  EXPECT_LT(written - radius, 0.002) << "the radius is larger than the rule needs: " << radius;
}

// Table 1 on the embedded scene, each branch held near what it measured (docs/baxter.md). The
// scene here is a held-out one: d_th and k_s were chosen on seed 1 with the hand passing at
// 8 cm; this is seed 2 with the hand at 12 cm.
TEST(BaxterCompare, EachBranchKeepsItsDetectionAccuracyOnAHeldOutScene) {
  plexus::testing::ScratchDir out;
  const ValidatedPipeline pipeline = load(
      kPipelines / "baxter_compare.yaml",
      {"frames=300", "scene.seed=2", "scene.hand_clearance=0.12"}, out.path());
  Executor executor(pipeline, registry());
  const RunReport report = executor.run({});
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  const double proposed = summary(report, "eval_proposed", "detection_accuracy");
  const double previous = summary(report, "eval_previous", "detection_accuracy");
  const double previous_large = summary(report, "eval_previous_large", "detection_accuracy");
  std::cout << "detection accuracy: proposed " << proposed << ", previous " << previous
            << ", previous with 2x ROI " << previous_large << "\n";
  // Measured: 0.965, 0.670, 0.402; robot accuracy 0.861; median clearance error 0.028 m.
  EXPECT_GE(proposed, 0.94);
  EXPECT_LE(previous, 0.75);
  EXPECT_GE(previous, 0.50);
  EXPECT_LE(previous_large, 0.50);
  EXPECT_GT(proposed, previous + 0.2) << "the proposed method is not clearly ahead";
  EXPECT_GE(summary(report, "eval_proposed", "robot_accuracy"), 0.84);
  EXPECT_LE(summary(report, "eval_proposed", "distance_error_median"), 0.04);
}

}  // namespace
}  // namespace plexus
