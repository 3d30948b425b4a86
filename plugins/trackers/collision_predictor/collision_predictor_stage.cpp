// collision_predictor_stage.cpp — the collision_predictor tracker stage and the plugin's
// manifest.
#include <optional>

#include "collision_predictor.hpp"
#include "plexus/frame_check.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::trackers {
namespace {

CollisionParams read_params(const plexus::Params& p) {
  CollisionParams params;
  params.k_fo = p.real("k_fo");
  params.d_o = p.real("d_o");
  params.d_c = p.real("d_c");
  params.v_max = p.real("v_max");
  check_collision_params(params);
  return params;
}

class CollisionPredictorStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const CollisionParams d;
    return plexus::ContractBuilder("collision_predictor", plexus::StageKind::tracker)
        .doc("The collision points of each arm and the velocity that moves it away (seed 001, "
             "3.5 and 4.2). For arm 'left' (and alike 'right'): over its obstacle points "
             "(categories 2 and 4) and its spheres on movable links, the pair with the smallest "
             "clearance d = |x_k - p_co| - r*_k (the seed's p_cr in {x_k} reads centre distance; "
             "the clearance measures to the learnt surface); p_cr is the point of sphere k's "
             "surface facing p_co. p*_co = k_fo p*_co(t-1) + (1 - k_fo) p_co (eq. 13), restarted "
             "after a frame without obstacle. The velocity of eq. 16 is taken at p*_co (its "
             "clearance to the nearest movable sphere, direction from p*_co to that centre): 0 "
             "for d >= d_o, (d_o - d)/(d_o - d_c) v_max for d_c < d < d_o, v_max for d <= d_c. "
             "`distance` is the raw pair's clearance of this frame. No obstacle point: none.")
        .input<plexus::Cloud>("cloud", "the ROI points (skeleton_roi's cloud)")
        .input<plexus::Labels>("categories", "per ROI point, robot_category values "
                                             "(self_identification or fixed_radius_robot)")
            .needs_same(property::frame, "cloud", property::frame)
        .input<plexus::SphereModel>("spheres", "the sphere model (sphere_skeleton), chains "
                                               "'left' and 'right' with movable spheres")
            .needs_same(property::frame, "cloud", property::frame)
        .output<plexus::CollisionPoints>("collisions",
                                         "one entry per arm, 'left' then 'right', in the "
                                         "cloud's frame: distance (clearance, m), p_cr, p_co, "
                                         "p*_co, velocity (m/s), or none")
            .has_like(property::frame, "spheres")
        .param(ParamSpec::real("k_fo", d.k_fo)
                   .range(0.0, 0.999)
                   .doc("eq. 13's filter factor, the weight of the last p*_co (the seed leaves it "
                        "open; see the README)"))
        .param(ParamSpec::real("d_o", d.d_o)
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("eq. 16: the clearance below which the arm starts to move away"))
        .param(ParamSpec::real("d_c", d.d_c)
                   .unit("m")
                   .range(-1.0, 5.0)
                   .doc("eq. 16: the clearance at or below which it moves away at v_max; below d_o"))
        .param(ParamSpec::real("v_max", d.v_max)
                   .unit("m/s")
                   .range(0.0, 10.0)
                   .doc("eq. 16: the largest avoidance speed"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_params(p); }))
        .build();
  }

  void configure(const plexus::Params& params) override { predictor_.emplace(read_params(params)); }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto categories = ctx.input<plexus::Labels>("categories");
    const auto spheres = ctx.input<plexus::SphereModel>("spheres");
    plexus::require_same_frame(cloud->frame_id, categories->frame_id, "categories");
    plexus::require_same_frame(cloud->frame_id, spheres->frame_id, "spheres");

    plexus::CollisionPoints collisions;
    predictor_->predict(cloud->points, categories->values, *spheres, collisions);
    plexus::Results& r = ctx.results();
    for (const plexus::ArmCollision& arm : collisions.arms) {
      if (!arm.nearest) continue;
      r.count(arm.chain + "_frames_with_obstacle");
      r.record(arm.chain + "_distance", arm.nearest->distance);
      r.record(arm.chain + "_speed", arm.nearest->velocity.norm());
    }
    ctx.output("collisions", std::move(collisions));
  }

 private:
  std::optional<CollisionPredictor> predictor_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("collision_predictor");
  m.stage<CollisionPredictorStage>();
  return m;
}

}  // namespace
}  // namespace plexus::trackers

PLEXUS_PLUGIN(plexus::trackers::manifest)
