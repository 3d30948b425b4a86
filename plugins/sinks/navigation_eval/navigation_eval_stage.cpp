// navigation_eval_stage.cpp — the navigation_eval sink (seed 003, §5.3's evaluation) and the
// plugin's manifest: how far the localisation was from the truth, and whether the robot got
// where it was sent.
#include <cmath>
#include <string>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "trajectory_error.hpp"

namespace plexus::sinks {
namespace {

double yaw_of(const Eigen::Isometry3d& t) { return std::atan2(t(1, 0), t(0, 0)); }

struct Stamped {
  double stamp, x, y, yaw;
};

Stamped planar(double stamp, const Eigen::Isometry3d& t) {
  return {stamp, t.translation().x(), t.translation().y(), yaw_of(t)};
}

class NavigationEval final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return plexus::ContractBuilder("navigation_eval", plexus::StageKind::sink)
        .doc("Scores a navigation run against its ground truth (seed 003, §5.3). At the end: "
             "the planar RMSE and mean (m) and the yaw RMSE (deg) of the estimated pose "
             "(`pose`, every tick), of the raw odometry (aligned to the truth at its first "
             "sample: its drift) and of the raw visual localisation, each scored against the "
             "truth interpolated at its own stamp; the path length and duration of the truth; "
             "with `goal`, how many waypoints were reached and when the last was.")
        .input<plexus::Pose>("pose", "the estimate (the EKF's), world frame")
        .input<plexus::Odometry>("truth", "the true base poses, world frame")
        .optional_input<plexus::Odometry>("odometry", "the raw odometry, any frame")
        .optional_input<plexus::Odometry>("visual", "the raw visual localisation, world frame")
        .optional_input<plexus::Goal>("goal", "the waypoint list's current goal")
        .build();
  }

  void process(plexus::StageContext& ctx) override {
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto truth = ctx.input<plexus::Odometry>("truth");
    plexus::require_valid(*pose, ctx.stage_id() + ": input 'pose'");
    try {
      for (const auto& s : truth->samples) {
        const Stamped p = planar(s.stamp, s.pose);
        truth_.add(p.stamp, p.x, p.y, p.yaw);
      }
    } catch (const plexus::Error& e) {
      throw plexus::Error(ctx.stage_id() + ": input 'truth': " + e.what());
    }
    estimate_.push_back(planar(pose->stamp, pose->world_from_sensor));
    if (auto o = ctx.input<plexus::Odometry>("odometry"))
      for (const auto& s : o->samples) odometry_.push_back(planar(s.stamp, s.pose));
    if (auto v = ctx.input<plexus::Odometry>("visual"))
      for (const auto& s : v->samples) visual_.push_back(planar(s.stamp, s.pose));
    if (auto g = ctx.input<plexus::Goal>("goal")) {
      reached_ = g->all_reached ? g->count : g->index;
      if (g->all_reached && !reached_at_) reached_at_ = pose->stamp;
    }
    if (auto e = truth_.error_of(pose->stamp, estimate_.back().x, estimate_.back().y,
                                 estimate_.back().yaw))
      ctx.results().record("planar_error", e->planar);
  }

  void finish(plexus::Results& r) override {
    if (truth_.empty()) return;
    auto score = [&](const std::vector<Stamped>& stream, bool align, const std::string& name) {
      PlanarErrors errors;
      PlanarAlignment alignment;
      for (const Stamped& s : stream) {
        double x = s.x, y = s.y, yaw = s.yaw;
        if (align && !alignment.set) {
          double tx, ty, tyaw;
          if (!truth_.at(s.stamp, tx, ty, tyaw)) continue;
          alignment = align_first(x, y, yaw, tx, ty, tyaw);
        }
        if (align) alignment.apply(x, y, yaw);
        if (auto e = truth_.error_of(s.stamp, x, y, yaw)) errors.add(*e);
      }
      if (errors.count() == 0) return;
      r.set(name + "_planar_rmse_m", errors.planar_rmse());
      r.set(name + "_planar_mean_m", errors.planar_mean());
      r.set(name + "_yaw_rmse_deg", errors.yaw_rmse() * 180.0 / M_PI);
      r.set(name + "_scored", static_cast<double>(errors.count()));
    };
    score(estimate_, false, "estimate");
    score(odometry_, true, "odometry");
    score(visual_, false, "visual");
    r.set("path_length_m", truth_.length());
    if (reached_) r.set("waypoints_reached", static_cast<double>(*reached_));
    if (reached_at_) r.set("all_reached_at_s", *reached_at_);
  }

 private:
  PlanarTrajectory truth_;
  std::vector<Stamped> estimate_, odometry_, visual_;
  std::optional<int> reached_;
  std::optional<double> reached_at_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("navigation_eval");
  m.stage<NavigationEval>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
