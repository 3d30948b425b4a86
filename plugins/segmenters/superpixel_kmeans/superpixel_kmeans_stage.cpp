// superpixel_kmeans_stage.cpp — the superpixel_kmeans stage type and the plugin's manifest.
#include <utility>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "superpixel_kmeans.hpp"

namespace plexus::segmenters {
namespace {

class SuperpixelKMeans final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("superpixel_kmeans", plexus::StageKind::segmenter)
        .doc("Over-segments a cloud (the ROI of skeleton_roi) into k superpixels by continuous "
             "k-means (seed 001, 3.2, Alg. 1, eq. 8): k-means++ seeds the means on the first "
             "frame (deterministic for `seed`), later frames start from the previous frame's "
             "means (Remark 4); Lloyd iterations until no mean moves more than `tolerance` or "
             "`max_iterations` ran. A mean left without points is re-seeded at the point "
             "farthest from its mean, so no mean is ever NaN. With k or fewer finite points "
             "each point is its own cluster; with none, there is no cluster.")
        .input<plexus::Cloud>("cloud", "the points to over-segment (P_ROI); non-finite ones are skipped")
        .output<plexus::Clusters>("clusters",
                                  "the superpixels S_i: index lists into the input cloud, in "
                                  "the order of their means (stable from frame to frame), "
                                  "empty ones left out")
        .param(ParamSpec::integer("k", 30).at_least(1).doc(
            "k_s, the number of superpixels (seed 001, Remark 3: 30)"))
        .param(ParamSpec::integer("max_iterations", 10)
                   .at_least(1)
                   .doc("Lloyd iterations per frame at most; with inherited means a frame "
                        "usually converges in a few"))
        .param(ParamSpec::real("tolerance", 0.001)
                   .unit("m")
                   .range(0.0, 1.0)
                   .doc("converged when no mean moved more than this in an iteration"))
        .param(ParamSpec::integer("seed", 1).at_least(0).doc(
            "seed of the k-means++ choice of the first frame's means"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    KMeansOptions options;
    options.k = static_cast<int>(params.integer("k"));
    options.max_iterations = static_cast<int>(params.integer("max_iterations"));
    options.tolerance = static_cast<float>(params.real("tolerance"));
    options.seed = static_cast<std::uint64_t>(params.integer("seed"));
    kmeans_ = ContinuousKMeans(options);
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const KMeansOutcome outcome = kmeans_.run(cloud->points, cluster_of_);
    auto lists = clusters_of(cluster_of_, kmeans_.options().k);
    ctx.results().record("iterations", outcome.iterations);
    ctx.results().record("converged", outcome.converged ? 1.0 : 0.0);
    ctx.results().record("clusters", static_cast<double>(lists.size()));
    if (outcome.reseeded > 0) ctx.results().count("reseeded_means", outcome.reseeded);
    ctx.output("clusters", plexus::Clusters::of(cloud, std::move(lists)));
  }

 private:
  ContinuousKMeans kmeans_{KMeansOptions{}};  // the means, inherited from frame to frame
  std::vector<std::int32_t> cluster_of_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("superpixel_kmeans");
  m.stage<SuperpixelKMeans>();
  return m;
}

}  // namespace
}  // namespace plexus::segmenters

PLEXUS_PLUGIN(plexus::segmenters::manifest)
