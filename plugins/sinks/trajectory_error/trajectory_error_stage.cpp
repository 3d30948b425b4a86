// trajectory_error_stage.cpp — the trajectory_error sink and the plugin's manifest: a 6-DoF pose
// stream (an odometry's, any frame) scored against a ground truth by the relative pose error
// per frame.
//
//   score: { use: trajectory_error, inputs: { pose: vo.pose, truth: truth.poses } }
#include <string>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "relative_pose_error.hpp"

namespace plexus::sinks {
namespace {

class TrajectoryError final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return plexus::ContractBuilder("trajectory_error", plexus::StageKind::sink)
        .doc("Scores a 6-DoF pose stream against a ground truth by the relative pose error "
             "per frame: for consecutive poses the translation (m) and rotation (deg) of "
             "(G_prev⁻¹ G)⁻¹ (P_prev⁻¹ P), the truth G interpolated at the poses' stamps "
             "(slerp), so an odometry in its own frame is scored by its frame-to-frame motion. "
             "At the end: RMSE, median and max of both, and the absolute error after aligning "
             "the stream to the truth at its first frame. Poses outside the truth's time span "
             "are not scored.")
        .input<plexus::Pose>("pose", "the estimate, any frame (an odometry's \"odom\")")
        .input<plexus::Odometry>("truth", "the true poses of the same sensor (pose_stream of a "
                                          "groundtruth.txt), world frame; may be empty on a tick")
        .build();
  }

  void process(plexus::StageContext& ctx) override {
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto truth = ctx.input<plexus::Odometry>("truth");
    plexus::require_valid(*pose, ctx.stage_id() + ": input 'pose'");
    try {
      for (const auto& s : truth->samples)
        if (s.has_pose) truth_.add(s.stamp, s.pose);
    } catch (const plexus::Error& e) {
      throw plexus::Error(ctx.stage_id() + ": input 'truth': " + e.what());
    }
    estimate_.push_back({pose->stamp, pose->world_from_sensor});
  }

  void finish(plexus::Results& r) override {
    const RpeScore s = relative_pose_error(estimate_, truth_);
    r.set("poses", static_cast<double>(estimate_.size()));
    r.set("scored_pairs", static_cast<double>(s.pairs));
    if (s.pairs == 0) return;
    r.set("rpe_translation_rmse_m", s.translation_rmse);
    r.set("rpe_translation_median_m", s.translation_median);
    r.set("rpe_translation_max_m", s.translation_max);
    r.set("rpe_rotation_rmse_deg", s.rotation_rmse);
    r.set("rpe_rotation_median_deg", s.rotation_median);
    r.set("rpe_rotation_max_deg", s.rotation_max);
    r.set("ate_translation_rmse_m", s.ate_translation_rmse);
    r.set("ate_rotation_rmse_deg", s.ate_rotation_rmse);
  }

 private:
  Trajectory3 truth_;
  StampedPoses estimate_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("trajectory_error");
  m.stage<TrajectoryError>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
