// Scoring self-identification and collision prediction (self_identification_score.hpp).
#include "self_identification_score.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "plexus/error.hpp"

namespace plexus::sinks {
namespace {

constexpr std::uint32_t kTruthRobot = robot_category::robot;
constexpr std::uint32_t kTruthObstacleObject = robot_category::other;

}  // namespace

FrameScore score_points(const std::vector<std::uint32_t>& categories,
                        const std::vector<std::int32_t>& roi_of_point,
                        const std::vector<std::uint32_t>& truth) {
  if (roi_of_point.size() != truth.size())
    throw Error("the ROI's index map covers " + std::to_string(roi_of_point.size()) +
                " points but the ground truth labels " + std::to_string(truth.size()));
  FrameScore s;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::int32_t r = roi_of_point[i];
    if (r < 0 || truth[i] == robot_category::outside) continue;
    if (static_cast<std::size_t>(r) >= categories.size())
      throw Error("the index map sends point " + std::to_string(i) + " to ROI point " +
                  std::to_string(r) + ", but the categories hold " +
                  std::to_string(categories.size()));
    const std::uint32_t c = categories[std::size_t(r)];
    ++s.roi_points;
    if ((c == robot_category::robot) == (truth[i] == kTruthRobot)) ++s.robot_agree;
    if (truth[i] == kTruthObstacleObject) {
      ++s.obstacle_points;
      if (c != robot_category::robot && c != robot_category::operated) ++s.obstacle_kept;
    }
  }
  return s;
}

bool detection_correct(const std::optional<CollisionPoint>& predicted,
                       const std::optional<CollisionPoint>& truth, const DetectionRule& rule) {
  // None is an infinitely far obstacle; beyond `range` both sides count as none, so a report
  // at 0.19 m of a true 0.21 m is as right as the tolerance says, not a false alarm.
  const double inf = std::numeric_limits<double>::infinity();
  const double p = predicted ? double(predicted->distance) : inf;
  const double t = truth ? double(truth->distance) : inf;
  if (p > rule.range && t > rule.range) return true;
  return std::abs(p - t) <= rule.tolerance;
}

}  // namespace plexus::sinks
