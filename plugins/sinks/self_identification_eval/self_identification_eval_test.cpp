// Tests of self_identification_eval: point scores on hand-made frames, the detection rule at
// its edges, and the stage's warm-up and summaries.
#include <functional>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "self_identification_score.hpp"

namespace plexus::sinks {
namespace {

namespace cat = plexus::robot_category;

std::optional<CollisionPoint> at(float distance) {
  CollisionPoint p;
  p.distance = distance;
  return p;
}

TEST(SelfIdentificationScore, PointsOutsideTheRoiOrWithoutTruthDoNotCount) {
  // Original points: robot, robot, hand, hand, table (outside the ROI), no return.
  const std::vector<std::uint32_t> truth = {1, 1, 6, 6, 6, 0};
  const std::vector<std::int32_t> roi = {0, 1, 2, 3, -1, 4};
  // The hand's first point taken for the robot (the previous method's failure).
  const std::vector<std::uint32_t> categories = {cat::robot, cat::robot, cat::robot,
                                                 cat::obstacle_left, cat::other};
  const FrameScore s = score_points(categories, roi, truth);
  EXPECT_EQ(s.roi_points, 4u);
  EXPECT_EQ(s.robot_agree, 3u);
  EXPECT_EQ(s.obstacle_points, 2u);
  EXPECT_EQ(s.obstacle_kept, 1u);
}

TEST(SelfIdentificationScore, MismatchedSizesAreErrors) {
  EXPECT_THROW(score_points({1}, {0, 0}, {1}), plexus::Error);
  EXPECT_THROW(score_points({1}, {0, 3}, {1, 1}), plexus::Error);
}

TEST(SelfIdentificationScore, DetectionWithinToleranceOrNoneOnBothSides) {
  const DetectionRule rule{0.03, 0.2};
  EXPECT_TRUE(detection_correct(at(0.10f), at(0.12f), rule));
  EXPECT_FALSE(detection_correct(at(0.10f), at(0.14f), rule));
  EXPECT_FALSE(detection_correct(std::nullopt, at(0.10f), rule));   // a missed obstacle
  EXPECT_FALSE(detection_correct(at(0.10f), std::nullopt, rule));   // a false alarm
  EXPECT_TRUE(detection_correct(std::nullopt, std::nullopt, rule));
  EXPECT_TRUE(detection_correct(std::nullopt, at(0.25f), rule));    // beyond range: none
  EXPECT_TRUE(detection_correct(at(0.19f), at(0.21f), rule));       // straddling range
  EXPECT_FALSE(detection_correct(at(0.15f), std::nullopt, rule));
}

TEST(SelfIdentificationEval, ScoresAfterTheWarmupAndSummarisesAtTheEnd) {
  plexus::testing::StageHarness eval("self_identification_eval", "{warmup: 1}");
  plexus::Labels categories;
  categories.values = {cat::robot, cat::obstacle_left};
  plexus::IndexMap map;
  map.target = {0, 1};
  map.target_size = 2;
  plexus::Labels truth_labels;
  truth_labels.values = {1, 6};
  plexus::CollisionPoints predicted, truth;
  predicted.arms = {{"left", at(0.10f)}, {"right", std::nullopt}};
  truth.arms = {{"left", at(0.11f)}, {"right", std::nullopt}};
  eval.set_input("categories", categories).set_input("index_map", map);
  eval.set_input("truth_labels", truth_labels).set_input("collisions", predicted);
  eval.set_input("truth", truth);
  eval.run();  // warm-up: not scored
  eval.run();
  truth.arms[0].nearest = at(0.20f);  // off by 10 cm
  eval.set_input("truth", truth);
  eval.run();
  eval.finish();
  const auto& r = eval.results();
  EXPECT_EQ(std::get<double>(r.summaries().at("frames_scored")), 2.0);
  EXPECT_DOUBLE_EQ(std::get<double>(r.summaries().at("detection_accuracy")), 0.75);  // 3 of 4 arm-frames
  EXPECT_DOUBLE_EQ(std::get<double>(r.summaries().at("robot_accuracy")), 1.0);
  EXPECT_DOUBLE_EQ(std::get<double>(r.summaries().at("obstacle_recall")), 1.0);
  EXPECT_NEAR(std::get<double>(r.summaries().at("distance_error_median")), 0.055, 1e-6);
}

TEST(SelfIdentificationEval, AnArmMissingFromThePredictionIsAnError) {
  plexus::testing::StageHarness eval("self_identification_eval", "{warmup: 0}");
  plexus::CollisionPoints predicted, truth;
  truth.arms = {{"left", std::nullopt}};
  eval.set_input("categories", plexus::Labels{}).set_input("index_map", plexus::IndexMap{});
  eval.set_input("truth_labels", plexus::Labels{}).set_input("collisions", predicted);
  eval.set_input("truth", truth);
  EXPECT_THROW(eval.run(), plexus::Error);
}

}  // namespace
}  // namespace plexus::sinks
