// tests/pipelines/g1_pipeline_test.cpp — pipelines/g1.yaml end to end (seed 003): the real CLI
// runs the closed loop on g1_room and the robot reaches every waypoint without contact, the
// EKF beats odometry alone and the visual pose alone, and the feedback loop's output is the
// same bytes at 1, 2 and 8 threads. Seed 2 is held out: the pipeline's map parameters were
// tuned on seed 1 (bench/g1_seeds.py runs 20).
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kG1 = fs::path(PLEXUS_TEST_SOURCE_DIR) / "pipelines" / "g1.yaml";

using plexus::test::file_contents;

TEST(G1Pipeline, ReachesEveryWaypointWithoutContactAndTheEkfBeatsEachSensorAlone) {
  plexus::testing::ScratchDir out;
  const fs::path stats = out / "stats.json";
  const auto r = plexus::test::run_process({PLEXUS_EXE, "run", kG1.string(), "--out",
                                            (out / "run").string(), "--quiet", "--stats",
                                            stats.string(), "--set", "sim.seed=2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(file_contents(stats));
  const auto& sim = j["stages"]["sim"]["results"];
  const auto& score = j["stages"]["score"]["results"];
  const auto& goals = j["stages"]["goals"]["results"];
  EXPECT_EQ(goals["reached"], 4);
  EXPECT_EQ(goals["all_reached"], 1.0);
  EXPECT_EQ(sim["contacts"], 0);
  EXPECT_GT(sim["min_clearance"].get<double>(), 0.0);
  // Seed 003's targets, with the measured figures (0.027 m, 0.4°) well inside.
  const double ekf = score["estimate_planar_rmse_m"], ekf_yaw = score["estimate_yaw_rmse_deg"];
  EXPECT_LE(ekf, 0.10);
  EXPECT_LE(ekf_yaw, 2.0);
  EXPECT_GT(score["odometry_planar_rmse_m"].get<double>(), 5 * ekf) << "odometry drifts";
  EXPECT_GT(score["visual_planar_rmse_m"].get<double>(), 1.5 * ekf) << "the visual pose jumps";
  EXPECT_GT(score["odometry_yaw_rmse_deg"].get<double>(), 5 * ekf_yaw);
  // The run ended when the last waypoint was reached, not at the time limit.
  EXPECT_LT(j["frames"].get<double>(), 120 * 15);
  // Its records: a command per DWA tick, and the map saved in map_server's format.
  EXPECT_TRUE(fs::exists(out / "run" / "map.yaml"));
  EXPECT_TRUE(fs::exists(out / "run" / "map.pgm"));
  EXPECT_FALSE(file_contents(out / "run" / "cmd_vel.jsonl").empty());
}

TEST(G1Pipeline, TheClosedLoopIsTheSameBytesAtOneTwoAndEightThreads) {
  std::map<int, std::string> outputs;
  for (int threads : {1, 2, 8}) {
    plexus::testing::ScratchDir out;
    const auto r = plexus::test::run_process(
        {PLEXUS_EXE, "run", kG1.string(), "--out", out.path().string(), "--quiet", "--threads",
         std::to_string(threads), "--set", "sim.duration=12"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    outputs[threads] = file_contents(out / "estimate.txt") + file_contents(out / "cmd_vel.jsonl") +
                       file_contents(out / "map.pgm");
  }
  ASSERT_GT(outputs[1].size(), 1000u);
  EXPECT_EQ(outputs[1], outputs[2]);
  EXPECT_EQ(outputs[1], outputs[8]);
}

}  // namespace
