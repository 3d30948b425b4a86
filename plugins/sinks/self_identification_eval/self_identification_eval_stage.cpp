// plugins/sinks/self_identification_eval — scores self-identification and collision
// prediction against the scene's ground truth: seed 001's Table 1 as results that
// `plexus compare` reads beside each branch's timing.
//
//   eval:
//     use: self_identification_eval
//     inputs: { categories: selfid.categories, index_map: roi.index_map,
//               truth_labels: scene.truth_labels, collisions: collision.collisions,
//               truth: scene.truth }
//     params: { warmup: 30 }
#include <cmath>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/series.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "self_identification_score.hpp"

namespace plexus::sinks {
namespace {

class SelfIdentificationEval final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("self_identification_eval", plexus::StageKind::sink)
        .doc("Scores a self-identification branch on ground truth after `warmup` frames (the "
             "sphere model starts at radius 0). Per frame it records robot_accuracy (ROI points "
             "labelled robot-or-not as the truth says), obstacle_recall (ROI points of obstacle "
             "objects labelled neither robot nor operated object), distance_error (|reported − "
             "true| clearance, m, per arm when both exist) and detection (the share of arms "
             "detected correctly: clearances within `tolerance`, or no obstacle within `range` "
             "on either side). At the end: detection_accuracy (over every arm-frame scored), "
             "pooled robot_accuracy and obstacle_recall, distance_error_median and "
             "frames_scored.")
        .input<plexus::Labels>("categories", "robot_category values of the ROI points")
        .input<plexus::IndexMap>("index_map", "original point -> ROI point (skeleton_roi's)")
        .input<plexus::Labels>("truth_labels",
                               "per original point: robot 1, operated object 5, other object 6, "
                               "0 no return")
        .input<plexus::CollisionPoints>("collisions", "the branch's collision points")
        .input<plexus::CollisionPoints>("truth", "the true nearest obstacle of each arm")
        .param(ParamSpec::integer("warmup", 30)
                   .at_least(0)
                   .doc("frames not scored at the start: the sphere model's radii grow from 0 "
                        "(eq. 10); 30 frames is one second at 30 fps"))
        .param(ParamSpec::real("tolerance", 0.03)
                   .unit("m")
                   .range(0.0, 1.0)
                   .doc("a reported clearance within this of the truth is a correct detection"))
        .param(ParamSpec::real("range", 0.2)
                   .unit("m")
                   .range(0.0, 10.0)
                   .doc("obstacles whose clearance is farther than this count as none, on both "
                        "sides: 0.2 m is what eq. 12 (superpixel means within d_obs = 0.3 m of "
                        "the skeleton's x_k) is sure to see next to links up to 0.09 m thick"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    warmup_ = p.integer("warmup");
    rule_.tolerance = p.real("tolerance");
    rule_.range = p.real("range");
  }

  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() < warmup_) return;
    const auto categories = ctx.input<plexus::Labels>("categories");
    const auto map = ctx.input<plexus::IndexMap>("index_map");
    const auto truth_labels = ctx.input<plexus::Labels>("truth_labels");
    const auto collisions = ctx.input<plexus::CollisionPoints>("collisions");
    const auto truth = ctx.input<plexus::CollisionPoints>("truth");
    if (map->target_size != categories->values.size())
      throw plexus::Error("self_identification_eval: the index map's ROI has " +
                          std::to_string(map->target_size) + " points but the categories " +
                          std::to_string(categories->values.size()));

    const FrameScore s = score_points(categories->values, map->target, truth_labels->values);
    pooled_.roi_points += s.roi_points;
    pooled_.robot_agree += s.robot_agree;
    pooled_.obstacle_points += s.obstacle_points;
    pooled_.obstacle_kept += s.obstacle_kept;
    auto& r = ctx.results();
    if (s.roi_points > 0) r.record("robot_accuracy", double(s.robot_agree) / double(s.roi_points));
    if (s.obstacle_points > 0)
      r.record("obstacle_recall", double(s.obstacle_kept) / double(s.obstacle_points));

    std::size_t correct = 0;
    for (const plexus::ArmCollision& true_arm : truth->arms) {
      const plexus::ArmCollision* arm = collisions->arm(true_arm.chain);
      if (!arm)
        throw plexus::Error("self_identification_eval: the truth has arm '" + true_arm.chain +
                            "' but the collision points have none of that name");
      const bool ok = detection_correct(arm->nearest, true_arm.nearest, rule_);
      correct += ok ? 1 : 0;
      ++arm_frames_;
      arm_frames_correct_ += ok ? 1 : 0;
      if (arm->nearest && true_arm.nearest) {
        const double e = std::abs(double(arm->nearest->distance) -
                                  double(true_arm.nearest->distance));
        distance_errors_.add(e);
        r.record("distance_error", e);
      }
    }
    if (!truth->arms.empty()) r.record("detection", double(correct) / double(truth->arms.size()));
    ++frames_;
  }

  void finish(plexus::Results& results) override {
    results.set("frames_scored", static_cast<double>(frames_));
    if (arm_frames_ > 0)
      results.set("detection_accuracy", double(arm_frames_correct_) / double(arm_frames_));
    if (pooled_.roi_points > 0)
      results.set("robot_accuracy", double(pooled_.robot_agree) / double(pooled_.roi_points));
    if (pooled_.obstacle_points > 0)
      results.set("obstacle_recall",
                  double(pooled_.obstacle_kept) / double(pooled_.obstacle_points));
    if (distance_errors_.count() > 0)
      results.set("distance_error_median", distance_errors_.percentile(50));
  }

 private:
  std::int64_t warmup_ = 30;
  DetectionRule rule_;
  FrameScore pooled_;
  std::int64_t frames_ = 0;
  std::int64_t arm_frames_ = 0;
  std::int64_t arm_frames_correct_ = 0;
  plexus::Series distance_errors_;  // bounded, for hours of frames
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("self_identification_eval");
  m.stage<SelfIdentificationEval>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
