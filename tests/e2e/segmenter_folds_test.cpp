// segmenter_folds_test.cpp — the held-out figures of docs/segmenters.md: each fold of the
// two-fold cross-validation on the mOSD learn scenes (bench/tune_segmenters.py) is segmented by
// every branch of pipelines/ab_segmenters.yaml with the parameters tuned on the *other* fold,
// and each branch keeps its held-out mean F1; the best plexus branch stays at or above 0.90
// and ahead of both PCL anchors (lccp, multiplane).
//
// A fold is a folder of links to its six scenes, given to the pipeline with
// --set source.path=FOLDER, as the tuning script does.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace plexus::test {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = PLEXUS_TEST_SOURCE_DIR;

struct HeldOutFold {
  std::string name;
  std::vector<std::string> scenes;  // bench/tune_segmenters.py's FOLDS
  std::vector<std::string> sets;    // the parameters tuned on the other fold
  std::map<std::string, double> measured;  // held-out mean F1 per branch (docs/segmenters.md)
};

// Fold A held out: tuned on B. Fold B held out: tuned on A.
const std::vector<HeldOutFold> kFolds = {
    {"A",
     {"learn0", "learn10", "learn20", "learn25", "learn32", "learn38"},
     {"ransac.distance_threshold=0.01",
      "ransac.tolerance=0.01",
      "global_plane.distance_threshold=0.01",
      "global_plane.tolerance=0.005",
      "depth_map.depth_jump=0.01",
      "depth_map.max_angle=0.3",
      "depth_map.normal_step=6",
      "normal_region.concavity=0.04",
      "normal_region.depth_jump=0.0075",
      "normal_region.smoothness=0.1",
      "lccp.concavity_tolerance=30",
      "lccp.extended_convexity=false",
      "lccp.seed_resolution=0.03",
      "multiplane.cluster_distance=0.01",
      "multiplane.depth_dependent=true",
      "multiplane.min_plane_points=10000"},
     {{"ransac", 0.828}, {"global_plane", 0.861}, {"depth_map", 0.972},
      {"normal_region", 0.906}, {"lccp", 0.739}, {"multiplane", 0.667}}},
    {"B",
     {"learn5", "learn17", "learn24", "learn28", "learn33", "learn44"},
     {"ransac.distance_threshold=0.01",
      "ransac.tolerance=0.015",
      "global_plane.distance_threshold=0.01",
      "global_plane.tolerance=0.0075",
      "depth_map.depth_jump=0.005",
      "depth_map.max_angle=0.4",
      "depth_map.normal_step=3",
      "normal_region.concavity=0.04",
      "normal_region.depth_jump=0.01",
      "normal_region.smoothness=0.1",
      "lccp.concavity_tolerance=45",
      "lccp.extended_convexity=true",
      "lccp.seed_resolution=0.02",
      "multiplane.cluster_distance=0.01",
      "multiplane.depth_dependent=false",
      "multiplane.min_plane_points=10000"},
     {{"ransac", 0.797}, {"global_plane", 0.878}, {"depth_map", 0.911},
      {"normal_region", 0.958}, {"lccp", 0.878}, {"multiplane", 0.854}}},
};
// How gtest (and so ctest's test list) names a fold.
void PrintTo(const HeldOutFold& fold, std::ostream* os) { *os << "fold " << fold.name; }

const std::vector<std::string> kPlexusBranches = {"ransac", "global_plane", "depth_map",
                                                  "normal_region"};
const std::vector<std::string> kPclAnchors = {"lccp", "multiplane"};

using plexus::test::file_contents;

class SegmenterFolds : public ::testing::TestWithParam<HeldOutFold> {
 protected:
  plexus::testing::ScratchDir scratch_;
  const fs::path dir_ = scratch_.path();
};

TEST_P(SegmenterFolds, KeepTheirHeldOutScores) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "mosd_learn");
  const HeldOutFold& fold = GetParam();
  const fs::path scenes = dir_ / ("fold_" + fold.name);
  fs::create_directory(scenes);
  for (const auto& s : fold.scenes) fs::create_symlink(data / (s + ".pcd"), scenes / (s + ".pcd"));
  const fs::path out = dir_ / "ab";
  std::vector<std::string> args = {PLEXUS_EXE, "compare",
                                   (kSource / "pipelines" / "ab_segmenters.yaml").string(),
                                   "--set", "source.path=" + scenes.string(),
                                   "--out", out.string(), "--quiet"};
  for (const auto& s : fold.sets) args.insert(args.end(), {"--set", s});
  const auto r = run_process(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(file_contents(out / "report.json"));
  EXPECT_EQ(j["frames"], 6);

  std::map<std::string, double> f1;
  for (const auto& b : j["branches"]) f1[b["branch"].get<std::string>()] = b["mean_f1"];
  EXPECT_EQ(f1.size(), fold.measured.size());
  for (const auto& [branch, measured] : fold.measured) {
    ASSERT_TRUE(f1.count(branch)) << "no branch " << branch;
    // Every stage is deterministic (seeded RANSAC, PCL's fixed seed): the score is the
    // measured one, up to the rounding of the table.
    EXPECT_NEAR(f1.at(branch), measured, 0.0015) << branch << " on fold " << fold.name;
  }
  double best = 0, best_anchor = 0;
  for (const auto& b : kPlexusBranches) best = std::max(best, f1[b]);
  for (const auto& b : kPclAnchors) best_anchor = std::max(best_anchor, f1[b]);
  EXPECT_GE(best, 0.90) << "fold " << fold.name;
  EXPECT_GT(best, best_anchor) << "fold " << fold.name;

  // Each branch wrote its segmentation of every frame.
  for (const auto& [branch, measured] : fold.measured) {
    int files = 0;
    for (const auto& e : fs::directory_iterator(out / "segments" / branch))
      files += e.path().extension() == ".pcd";
    EXPECT_EQ(files, 6) << branch;
  }
}

INSTANTIATE_TEST_SUITE_P(HeldOut, SegmenterFolds, ::testing::ValuesIn(kFolds),
                         [](const auto& info) { return "Fold" + info.param.name; });

}  // namespace
}  // namespace plexus::test
