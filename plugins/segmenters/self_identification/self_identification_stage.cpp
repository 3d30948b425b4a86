// self_identification_stage.cpp — the self_identification segmenter stage and the plugin's
// manifest.
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"
#include "self_identification.hpp"

namespace plexus::segmenters {
namespace {

class SelfIdentificationStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    const SelfIdentificationParams d;
    return plexus::ContractBuilder("self_identification", plexus::StageKind::segmenter)
        .doc("Finds the robot, the operated object and the obstacles of each arm among the "
             "superpixels of the ROI (seed 001, 3.3.2 and 3.4). A superpixel with one point "
             "nearer than d_th to the skeleton is robot (eq. 9, Alg. 2); of the others, one "
             "whose mean is nearer than d_pd to the end-effector of arm 'left' or 'right' is "
             "the operated object (eq. 11); of the rest, one whose mean is nearer than d_obs to "
             "an interpolation point on the movable links of an arm is that arm's obstacle "
             "(eq. 12), of both arms' when near both; the rest is other. ROI points in no "
             "superpixel are other. Needs skeleton chains 'left' and 'right' with movable links.")
        .input<plexus::Cloud>("cloud", "the ROI points (skeleton_roi's cloud)")
        .input<plexus::Clusters>("clusters", "the superpixels: index lists into the ROI cloud "
                                             "that do not overlap (superpixel_kmeans)")
            .needs_same(property::frame, "cloud", property::frame)
        .input<plexus::PointScalars>("distance",
                                     "d(p) of eq. 6 per ROI point, m (skeleton_roi's distance)")
            .needs_same(property::frame, "cloud", property::frame)
        .input<plexus::Skeleton>("skeleton", "the skeleton in the cloud's frame "
                                             "(forward_kinematics)")
            .needs_same(property::frame, "cloud", property::frame)
        .output<plexus::Labels>("categories",
                                "per ROI point, aligned with the ROI cloud: 1 robot (P_r), "
                                "2 obstacle of the left arm (P_ol), 3 of the right arm (P_or), "
                                "4 of both, 5 operated object (P_d), 6 other; 0 (outside the "
                                "ROI) does not occur here")
            .has_like(property::frame, "cloud")
        .param(ParamSpec::real("d_th", d.d_th)
                   .unit("m")
                   .range(0.0, 1.0)
                   .doc("eq. 9: a superpixel with a point nearer than this to the skeleton is "
                        "robot (the seed's 50 mm)"))
        .param(ParamSpec::real("d_pd", d.d_pd)
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("eq. 11: a superpixel whose mean is nearer than this to an arm's "
                        "end-effector is the operated object (the seed's 300 mm); 0: none"))
        .param(ParamSpec::real("d_obs", d.d_obs)
                   .unit("m")
                   .range(0.0, 5.0)
                   .doc("eq. 12: a superpixel whose mean is nearer than this to an arm's movable "
                        "links is that arm's obstacle (the seed's 300 mm)"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    SelfIdentificationParams p;
    p.d_th = params.real("d_th");
    p.d_pd = params.real("d_pd");
    p.d_obs = params.real("d_obs");
    selfid_.emplace(p);
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto clusters = ctx.input<plexus::Clusters>("clusters");
    const auto distance = ctx.input<plexus::PointScalars>("distance");
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    require_same_frame(cloud->frame_id, clusters->frame_id, "clusters");
    require_same_frame(cloud->frame_id, distance->frame_id, "distance");
    require_same_frame(cloud->frame_id, skeleton->frame_id, "skeleton");
    if (clusters->cloud && clusters->cloud->size() != cloud->size())
      throw plexus::Error("input 'clusters' segments a cloud of " +
                          std::to_string(clusters->cloud->size()) + " points but input 'cloud' "
                          "has " + std::to_string(cloud->size()) +
                          ": the superpixels must be made of the ROI cloud");

    plexus::Labels categories;
    categories.frame_id = cloud->frame_id;
    categories.stamp = cloud->stamp;
    const SelfIdentificationCounts counts = selfid_->segment(
        cloud->points, clusters->indices, distance->values, *skeleton, categories.values);

    plexus::Results& r = ctx.results();
    record_category_points(r, counts.points);
    r.record("robot_superpixels", static_cast<double>(counts.superpixels[robot_category::robot]));
    r.count("unclustered_points", static_cast<std::int64_t>(counts.unclustered));
    ctx.output("categories", std::move(categories));
  }

 private:
  std::optional<SelfIdentification> selfid_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("self_identification");
  m.stage<SelfIdentificationStage>();
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
