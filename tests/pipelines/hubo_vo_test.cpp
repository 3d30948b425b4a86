// tests/pipelines/hubo_vo_test.cpp — pipelines/hubo_vo.yaml end to end (seed 002, IV): the real
// CLI runs plexus's visual_odometry and OpenCV's RgbdOdometry on the 40 real frames of
// tum_fr1_rpy, each scored by trajectory_error against the motion-capture truth. The issue asks
// for ours to be lower than RgbdOdometry's relative pose error; with the dense refinement of the
// feature fit (dense_levels 3, chosen on frames 0-19, the README has the held-out halves) ours is
// lower on the translation RMSE (4.33 mm against 5.25 mm), the rotation RMSE (0.425° against
// 0.472°) and the median translation (2.58 mm against 4.14 mm). The bounds are just above the
// measured figures.
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kHuboVo = fs::path(PLEXUS_TEST_SOURCE_DIR) / "pipelines" / "hubo_vo.yaml";

using plexus::test::file_contents;

TEST(HuboVo, BothOdometriesAreScoredByTheirRelativePoseErrorOnTumFr1Rpy) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "tum_fr1_rpy");
  plexus::testing::ScratchDir out;
  const fs::path stats = out / "stats.json";
  const auto r = plexus::test::run_process({PLEXUS_EXE, "run", kHuboVo.string(), "--out",
                                            (out / "run").string(), "--quiet", "--stats",
                                            stats.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(file_contents(stats));
  const auto& ours = j["stages"]["vo_score"]["results"];
  const auto& anchor = j["stages"]["anchor_score"]["results"];
  // 40 frames, 39 steps; the poses carry the colour stamps, and the last colour image is
  // stamped after the last tick (its depth), past the truth received, so 38 are scored.
  EXPECT_EQ(ours["poses"], 40);
  EXPECT_EQ(ours["scored_pairs"], 38);
  EXPECT_EQ(anchor["scored_pairs"], 38);
  EXPECT_EQ(j["stages"]["vo"]["results"]["failures"], 0);
  EXPECT_EQ(j["stages"]["anchor"]["results"]["failures"], 0);

  const double ours_t = ours["rpe_translation_rmse_m"], ours_r = ours["rpe_rotation_rmse_deg"];
  const double anchor_t = anchor["rpe_translation_rmse_m"];
  const double anchor_r = anchor["rpe_rotation_rmse_deg"];
  std::cout << "RPE per frame, RMSE: visual_odometry " << ours_t * 1000 << " mm, " << ours_r
            << " deg; RgbdOdometry " << anchor_t * 1000 << " mm, " << anchor_r << " deg\n";
  EXPECT_LE(ours_t, 0.0046);   // measured 0.00433 m
  EXPECT_LE(ours_r, 0.44);     // measured 0.425°
  EXPECT_LT(ours_t, anchor_t);
  EXPECT_LT(ours_r, anchor_r);
  EXPECT_LE(anchor_t, 0.0056);  // measured 0.00525 m
  EXPECT_LE(anchor_r, 0.49);   // measured 0.472°
  EXPECT_LE(ours["rpe_translation_median_m"].get<double>(), 0.0027);    // measured 0.00258 m
  EXPECT_LE(anchor["rpe_translation_median_m"].get<double>(), 0.0044);  // measured 0.00414 m
}

}  // namespace
