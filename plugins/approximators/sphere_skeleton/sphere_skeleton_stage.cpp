// sphere_skeleton_stage.cpp — the sphere_skeleton approximator stage and the plugin's manifest.
#include <optional>

#include "plexus/frame_check.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "sphere_skeleton.hpp"

namespace plexus::approximators {
namespace {

class SphereSkeletonStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const SphereSkeletonParams d;
    return plexus::ContractBuilder("sphere_skeleton", plexus::StageKind::approximator)
        .doc("Learns the robot's simplified model online (seed 001, 3.3.1 and 3.3.3): a sphere "
             "at every interpolation point x_k of every skeleton chain, radii 0 on the first "
             "frame. Each robot point (category 1) joins the nearest centre over all chains "
             "(Alg. 3); a sphere whose set X_k holds at least min_points points takes the "
             "largest distance of them as raw radius r_k and low-passes it, r*_k = k_fr r*_k(t-1) "
             "+ (1 - k_fr) r_k (eq. 10); with fewer points it keeps r*_k. The radii are kept per "
             "chain name and sphere index: a skeleton whose chains or numbers of x_k change "
             "during a run is an error.")
        .input<plexus::Cloud>("cloud", "the ROI points (skeleton_roi's cloud)")
        .input<plexus::Labels>("categories", "per ROI point, robot_category values "
                                             "(self_identification); only 1 (robot) is used")
            .needs_same(property::frame, "cloud", property::frame)
        .input<plexus::Skeleton>("skeleton", "the skeleton in the cloud's frame "
                                             "(forward_kinematics)")
            .needs_same(property::frame, "cloud", property::frame)
        .optional_input<plexus::Labels>("nearest",
                                        "per ROI point, the index of its nearest x_k over all "
                                        "chains (skeleton_roi's nearest: eq. 6 finds it): "
                                        "connected, Alg. 3's search is not made again; the "
                                        "result is the same")
            .needs_same(property::frame, "cloud", property::frame)
        .output<plexus::SphereModel>("spheres", "per skeleton chain, in its order: a sphere at "
                                                "each x_k with its filtered radius r*_k, link, "
                                                "movable flag and |X_k| of this frame (support)")
            .has_like(property::frame, "skeleton")
        .param(ParamSpec::real("k_fr", d.k_fr)
                   .range(0.0, 0.999)
                   .doc("eq. 10's filter factor, the weight of the last radius (the seed leaves "
                        "it open; 0.8 at 30 fps is a 0.15 s time constant: see the README)"))
        .param(ParamSpec::integer("min_points", static_cast<std::int64_t>(d.min_points))
                   .unit("points")
                   .at_least(1)
                   .doc("T_k: a sphere whose X_k holds fewer points keeps its radius this frame "
                        "(the seed's 20)"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    SphereSkeletonParams p;
    p.k_fr = params.real("k_fr");
    p.min_points = static_cast<std::size_t>(params.integer("min_points"));
    model_.emplace(p);
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto categories = ctx.input<plexus::Labels>("categories");
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    const auto nearest = ctx.input<plexus::Labels>("nearest");
    plexus::require_same_frame(cloud->frame_id, categories->frame_id, "categories");
    plexus::require_same_frame(cloud->frame_id, skeleton->frame_id, "skeleton");

    plexus::SphereModel spheres;
    model_->update(cloud->points, categories->values, *skeleton, spheres,
                   nearest ? &nearest->values : nullptr);

    plexus::Results& r = ctx.results();
    r.record("robot_points", static_cast<double>(model_->robot_points()));
    r.record("updated_spheres", static_cast<double>(model_->updated()));
    for (const plexus::SphereChain& chain : spheres.chains) {
      float largest = 0.0f;
      for (const float radius : chain.radii) largest = std::max(largest, radius);
      r.record(chain.name + "_max_radius", largest);
    }
    ctx.output("spheres", std::move(spheres));
  }

 private:
  std::optional<SphereSkeleton> model_;
};

// The previous method's robot model (seed 001, section 5): every point within a fixed radius
// of the skeleton is robot, and eq. 6 measures that radius to the interpolation points x_k, so
// its neighbourhood is exactly the union of spheres of that radius at the x_k.
class FixedSpheresStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    return plexus::ContractBuilder("fixed_spheres", plexus::StageKind::approximator)
        .doc("The robot model of seed 001's previous method (section 5): a sphere of one fixed "
             "radius at every interpolation point x_k of every skeleton chain — the "
             "neighbourhood fixed_radius_robot calls robot, since d(p) of eq. 6 is the distance "
             "to the nearest x_k. Nothing is learnt; collision_predictor measures clearances "
             "to it as it does to sphere_skeleton's model.")
        .input<plexus::Skeleton>("skeleton", "the skeleton (forward_kinematics)")
        .output<plexus::SphereModel>("spheres", "per skeleton chain, in its order: a sphere of "
                                                "`radius` at each x_k, its link and movable flag")
            .has_like(property::frame, "skeleton")
        .param(ParamSpec::real("radius")
                   .required()
                   .unit("m")
                   .range(0.0, 10.0)
                   .doc("the radius of every sphere: fixed_radius_robot's radius"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    radius_ = static_cast<float>(params.real("radius"));
  }

  void process(plexus::StageContext& ctx) override {
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    plexus::SphereModel spheres;
    spheres.frame_id = skeleton->frame_id;
    spheres.stamp = skeleton->stamp;
    for (const plexus::SkeletonChain& chain : skeleton->chains) {
      plexus::SphereChain out;
      out.name = chain.name;
      out.centres = chain.points;
      out.radii.assign(chain.points.size(), radius_);
      out.link = chain.point_link;
      for (const std::uint32_t link : chain.point_link) out.movable.push_back(chain.movable(link));
      out.support.assign(chain.points.size(), 0);
      spheres.chains.push_back(std::move(out));
    }
    ctx.output("spheres", std::move(spheres));
  }

 private:
  float radius_ = 0.0f;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("sphere_skeleton");
  m.stage<SphereSkeletonStage>();
  m.stage<FixedSpheresStage>();
  return m;
}

}  // namespace
}  // namespace plexus::approximators

PLEXUS_PLUGIN(plexus::approximators::manifest)
