// fixed_radius_robot_stage.cpp — the fixed_radius_robot segmenter stage (seed 001's previous
// method) and the plugin's manifest.
#include <optional>

#include "fixed_radius_robot.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"

namespace plexus::segmenters {
namespace {

class FixedRadiusRobotStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const FixedRadiusParams d;
    return plexus::ContractBuilder("fixed_radius_robot", plexus::StageKind::segmenter)
        .doc("The previous method of seed 001 (section 5, its ref. [15]), the baseline of "
             "Table 1: every ROI point nearer than `radius` to the skeleton (d(p) of eq. 6) is "
             "robot; every other point is an obstacle of each arm whose interpolation points "
             "on movable links are nearer than d_obs to it (left, right, both), and other when "
             "it is near neither. No superpixels, no model. The seed's rule for the radius is "
             "the smallest one that leaves no ground-truth robot point outside "
             "(radius_enclosing_robot() in fixed_radius_robot.hpp computes it from a scene). "
             "Needs skeleton chains 'left' and 'right' with movable links.")
        .input<plexus::Cloud>("cloud", "the ROI points (skeleton_roi's cloud)")
        .input<plexus::PointScalars>("distance",
                                     "d(p) of eq. 6 per ROI point, m (skeleton_roi's distance)")
            .needs_same(property::frame, "cloud", property::frame)
        .input<plexus::Skeleton>("skeleton", "the skeleton in the cloud's frame "
                                             "(forward_kinematics)")
            .needs_same(property::frame, "cloud", property::frame)
        .output<plexus::Labels>("categories",
                                "per ROI point, aligned with the ROI cloud: 1 robot, 2 obstacle "
                                "of the left arm, 3 of the right arm, 4 of both, 5 operated "
                                "object (only with d_pd set), 6 other")
            .has_like(property::frame, "cloud")
        .param(ParamSpec::real("radius")
                   .required()
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("points with d(p) below it are robot; the seed's rule: the smallest "
                        "radius with no ground-truth robot point outside it"))
        .param(ParamSpec::real("d_obs", d.d_obs)
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("points nearer than this to an arm's movable links are its obstacles "
                        "(eq. 12's 300 mm); the others are other. With a larger ROI, raise it "
                        "to r_ROI to call every ROI point outside the radius an obstacle"))
        .param(ParamSpec::real("d_pd")
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("when set, points nearer than this to an arm's end-effector are the "
                        "operated object (eq. 11 per point); unset, as in the seed's previous "
                        "method, there is none"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    FixedRadiusParams p;
    p.radius = params.real("radius");
    p.d_obs = params.real("d_obs");
    if (params.has("d_pd")) p.d_pd = params.real("d_pd");
    previous_.emplace(p);
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto distance = ctx.input<plexus::PointScalars>("distance");
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    require_same_frame(cloud->frame_id, distance->frame_id, "distance");
    require_same_frame(cloud->frame_id, skeleton->frame_id, "skeleton");

    plexus::Labels categories;
    categories.frame_id = cloud->frame_id;
    categories.stamp = cloud->stamp;
    const auto counts =
        previous_->segment(cloud->points, distance->values, *skeleton, categories.values);
    record_category_points(ctx.results(), counts);
    ctx.output("categories", std::move(categories));
  }

 private:
  std::optional<FixedRadiusRobot> previous_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("fixed_radius_robot");
  m.stage<FixedRadiusRobotStage>();
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
