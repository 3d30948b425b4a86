// self_identification_score.hpp — how well one frame's self-identification and collision
// prediction agree with the ground truth (seed 001, section 5 and Table 1).
//
//   plexus::sinks::FrameScore s = plexus::sinks::score_points(categories, roi_of_point, truth);
//   bool ok = plexus::sinks::detection_correct(predicted_arm, true_arm, {0.03, 0.3});
//
// Points: `categories` are robot_category values of the ROI points, `roi_of_point[i]` the ROI
// index of original point i (-1 outside the ROI: skeleton_roi's IndexMap), `truth[i]` the
// scene's label of original point i (robot 1, operated object 5, any other object 6, 0 no
// return). Detection (our rendering of Table 1's "detection accuracy"): an arm's frame is
// correct when the reported and the true clearance differ by at most `tolerance`, or when
// neither is within `range` (no obstacle reported and none there); a missing side is an
// infinitely far obstacle.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "plexus/types/robot.hpp"

namespace plexus::sinks {

struct FrameScore {
  std::size_t roi_points = 0;        // ROI points with a ground-truth label
  std::size_t robot_agree = 0;       // of those, robot-or-not as the truth says
  std::size_t obstacle_points = 0;   // ROI points of obstacle objects (truth 6)
  std::size_t obstacle_kept = 0;     // of those, labelled neither robot nor operated object
};

// Throws plexus::Error when the sizes do not fit together (categories vs the map's target
// size, the map vs the truth) or an index is out of range.
FrameScore score_points(const std::vector<std::uint32_t>& categories,
                        const std::vector<std::int32_t>& roi_of_point,
                        const std::vector<std::uint32_t>& truth);

struct DetectionRule {
  double tolerance = 0.03;  // m
  double range = 0.2;       // m: an obstacle farther than this counts as none, on both sides
};

bool detection_correct(const std::optional<CollisionPoint>& predicted,
                       const std::optional<CollisionPoint>& truth, const DetectionRule& rule);

}  // namespace plexus::sinks
