// lccp_stage.cpp — the lccp segmenter stage (PCL's supervoxels + LCCP, Stein et al. CVPR 2014,
// a reference to compare plexus's segmenters with) and the plugin's manifest.
#include <utility>

#include "lccp_segmentation.hpp"
#include "../common/cluster_list.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"

namespace plexus::segmenters {
namespace {

// The options the parameters give; seed_resolution below voxel_resolution is a ParamError
// (a contract check, so `plexus validate` reports it too).
LccpOptions read_lccp_options(const plexus::Params& p) {
  LccpOptions options;
  options.plane_threshold = p.real("plane_threshold");
  options.ransac_iterations = static_cast<int>(p.integer("ransac_iterations"));
  options.min_plane_fraction = p.real("min_plane_fraction");
  options.voxel_resolution = p.real("voxel_resolution");
  options.seed_resolution = p.real("seed_resolution");
  options.spatial_importance = p.real("spatial_importance");
  options.normal_importance = p.real("normal_importance");
  options.single_camera_transform = p.boolean("single_camera_transform");
  options.concavity_tolerance = p.real("concavity_tolerance");
  options.smoothness_threshold = p.real("smoothness_threshold");
  options.extended_convexity = p.boolean("extended_convexity");
  options.sanity_criterion = p.boolean("sanity_criterion");
  const SizeLimits limits = read_size_params(p);
  options.min_points = limits.min_points;
  options.max_points = limits.max_points;
  if (options.seed_resolution < options.voxel_resolution)
    throw plexus::ParamError("seed_resolution",
                             "seed_resolution is below voxel_resolution: every supervoxel "
                             "would be one voxel");
  return options;
}

class Lccp final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const LccpOptions d;
    plexus::ContractBuilder builder("lccp", plexus::StageKind::segmenter);
    builder
        .doc("PCL's model-free reference segmentation (Stein et al., CVPR 2014): removes the "
             "dominant plane (pcl::SACSegmentation, RANSAC), over-segments the rest into "
             "supervoxels (pcl::SupervoxelClustering, geometry only) and merges adjacent "
             "supervoxels across locally convex junctions (pcl::LCCPSegmentation). Segments "
             "of min_points..max_points points are the clusters. Any cloud, organized or not; "
             "about ten times slower than depth_map on VGA tabletop frames: a reference, not "
             "a product.")
        .input<plexus::Cloud>("cloud", "points, camera frame (z forward) with "
                                       "single_camera_transform, else any frame")
        .output<plexus::Clusters>("clusters",
                                  "index lists into the input cloud (shared, not copied), each "
                                  "ascending, largest cluster first; the removed plane's (a, b, "
                                  "c, d) with unit normal towards the sensor")
            .has_like(plexus::property::frame, "cloud")
        .param(ParamSpec::real("plane_threshold", d.plane_threshold)
                   .unit("m")
                   .range(1e-4, 1.0)
                   .doc("RANSAC plane inlier distance; inliers are removed first"))
        .param(ParamSpec::integer("ransac_iterations", d.ransac_iterations)
                   .range(1, 100000)
                   .doc("RANSAC hypotheses"))
        .param(ParamSpec::real("min_plane_fraction", d.min_plane_fraction)
                   .range(0.0, 1.0)
                   .doc("the plane is removed only when it holds at least this fraction of "
                        "the finite points"))
        .param(ParamSpec::real("voxel_resolution", d.voxel_resolution)
                   .unit("m")
                   .range(1e-3, 1.0)
                   .doc("supervoxel octree leaf size"))
        .param(ParamSpec::real("seed_resolution", d.seed_resolution)
                   .unit("m")
                   .range(1e-3, 10.0)
                   .doc("spacing of the supervoxel seeds, at least voxel_resolution"))
        .param(ParamSpec::real("spatial_importance", d.spatial_importance)
                   .range(0.0, 100.0)
                   .doc("weight of the spatial distance in supervoxel growing"))
        .param(ParamSpec::real("normal_importance", d.normal_importance)
                   .range(0.0, 100.0)
                   .doc("weight of the normal difference in supervoxel growing"))
        .param(ParamSpec::boolean("single_camera_transform", d.single_camera_transform)
                   .doc("octree cells grow with depth from the origin (a camera-frame cloud, "
                        "z forward); false for other frames"))
        .param(ParamSpec::real("concavity_tolerance", d.concavity_tolerance)
                   .unit("deg")
                   .range(0.0, 90.0)
                   .doc("concave junctions flatter than this still merge"))
        .param(ParamSpec::real("smoothness_threshold", d.smoothness_threshold)
                   .range(0.0, 10.0)
                   .doc("LCCP's smoothness check on supervoxel pairs; 0 turns it off"))
        .param(ParamSpec::boolean("extended_convexity", d.extended_convexity)
                   .doc("a junction is convex only when a common neighbour agrees (k = 1)"))
        .param(ParamSpec::boolean("sanity_criterion", d.sanity_criterion)
                   .doc("refuse convex junctions seen edge-on"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read_lccp_options(p); }));
    declare_size_params(builder, d.min_points);
    return builder.build();
  }

  void configure(const plexus::Params& p) override { options_ = read_lccp_options(p); }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    LccpSegmentation found = segment_lccp(cloud->points, options_);
    ctx.results().record("clusters", static_cast<double>(found.clusters.size()));
    ctx.results().record("planes", static_cast<double>(found.planes.size()));
    ctx.results().record("supervoxels", static_cast<double>(found.supervoxels));
    ctx.output("clusters",
               plexus::Clusters::of(cloud, std::move(found.clusters), std::move(found.planes)));
  }

 private:
  LccpOptions options_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("lccp");
  m.stage<Lccp>();
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
