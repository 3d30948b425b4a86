// skeleton_roi_stage.cpp — the skeleton_roi stage type and the plugin's manifest.
#include <string>
#include <utility>

#include "plexus/filter_output.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/robot.hpp"
#include "plexus/types/scalars.hpp"
#include "skeleton_roi.hpp"

namespace plexus::filters {
namespace {

class SkeletonRoiStage final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    namespace property = plexus::property;
    return plexus::ContractBuilder("skeleton_roi", plexus::StageKind::filter)
        .doc("The region of interest around a robot's skeleton (seed 001, 3.1): the finite "
             "points p with d(p) < r_roi, d(p) the distance to the nearest interpolation point "
             "x_k of any chain (eqs. 6, 7), and d(p) for each. The result is exactly the brute "
             "force's (same set, bitwise the same d), computed on a coarse grid of the x_k. The "
             "output is unorganized, in input order, with the input's frame and stamp. A ROI of "
             "fewer than min_points points is an error (the camera does not see the robot where "
             "the skeleton says: a wrong camera_from_robot, or the view is blocked); so are a "
             "skeleton in another frame than the cloud and one without (or with non-finite) "
             "interpolation points.")
        .input<plexus::Cloud>("cloud", "the scene, any organization; non-finite points are skipped")
        .input<plexus::Skeleton>("skeleton", "the robot's skeleton, in the cloud's frame")
            .needs_same(property::frame, "cloud", property::frame)
        .output<plexus::Cloud>("cloud", "the ROI points P_ROI (eq. 7), in input order")
            .has(property::organized, "no")
            .has_like(property::frame, "cloud")
        .output<plexus::IndexMap>("index_map",
                                  "for every input point, its index in the ROI cloud, or -1 "
                                  "when it is outside the ROI or not finite")
        .output<plexus::PointScalars>("distance",
                                      "d(p) of eq. 6 for each ROI point, aligned with the ROI "
                                      "cloud: quantity 'distance to the skeleton', unit m")
            .has_like(property::frame, "cloud")
        .output<plexus::Labels>("nearest",
                                "for each ROI point, the index k of its nearest x_k (the one "
                                "eq. 6's minimum is of; over all chains in chain order, the "
                                "first on a tie): sphere_skeleton's assignment of Alg. 3, "
                                "given so that it is not searched again")
            .has_like(property::frame, "cloud")
        .param(ParamSpec::real("r_roi", 0.4)
                   .unit("m")
                   .range(1e-3, 100.0)
                   .doc("r_ROI of eq. 7: points nearer than this to some x_k are kept (seed 001: "
                        "0.4 m)"))
        .param(ParamSpec::integer("min_points", 1)
                   .at_least(0)
                   .unit("points")
                   .doc("a ROI with fewer points is an error, not an empty result downstream "
                        "stages would silently make nothing of; 0 accepts an empty ROI"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    roi_ = plexus::filters::SkeletonRoi(static_cast<float>(params.real("r_roi")));
    min_points_ = static_cast<std::size_t>(params.integer("min_points"));
    r_roi_ = params.real("r_roi");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto skeleton = ctx.input<plexus::Skeleton>("skeleton");
    if (skeleton->frame_id != cloud->frame_id)
      throw plexus::Error(ctx.stage_id() + ": the skeleton is in frame '" + skeleton->frame_id +
                          "' but the cloud is in frame '" + cloud->frame_id +
                          "': d(p) needs both in the same frame");
    std::vector<Eigen::Vector3f> x;
    try {
      x = plexus::filters::skeleton_points(*skeleton);
    } catch (const plexus::Error& e) {
      throw plexus::Error(ctx.stage_id() + ": input 'skeleton': " + e.what());
    }

    plexus::filters::RoiPoints roi;
    roi.points.reserve(last_size_);
    roi.distance.reserve(last_size_);
    roi_.select(cloud->points, x, roi);
    last_size_ = roi.points.size();

    ctx.results().record("roi_points", static_cast<double>(roi.points.size()));
    ctx.results().record("roi_fraction", roi.finite ? static_cast<double>(roi.points.size()) /
                                                          static_cast<double>(roi.finite)
                                                    : 0.0);
    if (roi.points.empty()) ctx.results().count("frames_with_empty_roi");
    if (roi.points.size() < min_points_)
      throw plexus::Error(
          ctx.stage_id() + ": " + std::to_string(roi.points.size()) + " of the cloud's " +
          std::to_string(roi.finite) + " finite points lie within r_roi = " +
          plexus::format_number(r_roi_) + " m of the skeleton's " +
          std::to_string(x.size()) + " interpolation points (min_points " +
          std::to_string(min_points_) + "): the camera does not see the robot where the "
          "skeleton puts it — check the transform from robot to camera (forward_kinematics' "
          "camera_from_robot or calibration_pairs) and that the robot is in view");

    plexus::Labels nearest;
    nearest.values = std::move(roi.nearest);
    nearest.frame_id = cloud->frame_id;
    nearest.stamp = cloud->stamp;
    ctx.output("nearest", std::move(nearest));

    plexus::PointScalars distance;
    distance.values = std::move(roi.distance);
    distance.quantity = "distance to the skeleton";
    distance.unit = "m";
    distance.frame_id = cloud->frame_id;
    distance.stamp = cloud->stamp;
    ctx.output("distance", std::move(distance));
    plexus::output_filtered(ctx, *cloud, false,
                            {std::move(roi.points), {}, std::move(roi.index_of)}, "index_map");
  }

 private:
  std::size_t min_points_ = 1;
  double r_roi_ = 0.4;  // as written, for messages
  plexus::filters::SkeletonRoi roi_{0.4f};  // keeps the grid's buffers from frame to frame
  std::size_t last_size_ = 0;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("skeleton_roi");
  m.stage<SkeletonRoiStage>();
  return m;
}

}  // namespace
}  // namespace plexus::filters

PLEXUS_PLUGIN(plexus::filters::manifest)
