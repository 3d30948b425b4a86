// segmentation_eval_stage.cpp — the segmentation_eval sink stage type and the plugin's manifest.
#include <cmath>
#include <string>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "segmentation_score.hpp"

namespace plexus::sinks {
namespace {

// A `numbers` parameter as labels: each a whole number (the contract already refused < 0).
std::vector<std::uint32_t> label_list(const plexus::Params& params, const std::string& name) {
  std::vector<std::uint32_t> labels;
  for (const double value : params.numbers(name)) {
    if (value != std::floor(value) || value > 4294967295.0)
      throw plexus::ParamError(name, "'" + name + "' holds " + plexus::format_number(value) +
                                         ", which is not a label (a whole number >= 0)");
    labels.push_back(static_cast<std::uint32_t>(value));
  }
  return labels;
}

class SegmentationEval final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("segmentation_eval", plexus::StageKind::sink)
        .doc("Scores clusters against ground-truth labels on the original points: a segment is "
             "found when a cluster overlaps it with IoU > 0.5 (one to one); every cluster of at "
             "least min_points valid points that finds no segment is a false positive. Records "
             "per frame f1, precision, recall, tp, fp, fn, over, under; at the end mean_f1 (mean "
             "of per-frame F1), pooled_f1, pooled_precision, pooled_recall (of the summed "
             "counts) and frames. Clusters of a voxelized cloud are lifted back to the original "
             "points through voxel_grid's voxel_of. Exact definitions: the plugin's README.")
        .input<plexus::Clusters>("clusters", "the segmentation to score")
        .input<plexus::Labels>("labels", "ground truth, one label per original point")
        .optional_input<plexus::IndexMap>(
            "voxel_of",
            "voxel_grid's point -> voxel map when the clusters index its output; without it the "
            "clusters must index the labels' cloud")
        .param(ParamSpec::integer("min_points", 100)
                   .at_least(1)
                   .doc("clusters with fewer valid original points are ignored"))
        .param(ParamSpec::integer("min_segment_points")
                   .at_least(1)
                   .doc("ground-truth segments with fewer points are ignored (no miss; a "
                        "cluster finding one is no false positive); default: min_points, so "
                        "that a segment too small to be a cluster is never a miss"))
        .param(ParamSpec::numbers("invalid_labels", {0})
                   .at_least(0)
                   .doc("labels of points that count for nobody (excluded from cluster and "
                        "segment sizes)"))
        .param(ParamSpec::numbers("background_labels", {})
                   .at_least(0)
                   .doc("support/background labels: never segments, but their points count in "
                        "cluster sizes"))
        .param(ParamSpec::integer("segment_min_label", 1)
                   .range(0, 4294967295.0)
                   .doc("labels >= this, neither invalid nor background, are segments (mOSD: "
                        "20 with background [1..9])"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) {
          label_list(p, "invalid_labels");
          label_list(p, "background_labels");
        }))
        .build();
  }

  void configure(const plexus::Params& params) override {
    options_.min_points = static_cast<std::size_t>(params.integer("min_points"));
    options_.min_segment_points =
        params.has("min_segment_points")
            ? static_cast<std::size_t>(params.integer("min_segment_points"))
            : options_.min_points;
    options_.roles.invalid = label_list(params, "invalid_labels");
    options_.roles.background = label_list(params, "background_labels");
    options_.roles.segment_min_label =
        static_cast<std::uint32_t>(params.integer("segment_min_label"));
  }

  void process(plexus::StageContext& ctx) override {
    const auto clusters = ctx.input<plexus::Clusters>("clusters");
    const auto labels = ctx.input<plexus::Labels>("labels");
    const auto voxel_of = ctx.input<plexus::IndexMap>("voxel_of");
    const auto cluster_of =
        plexus::sinks::cluster_of_points(*clusters, voxel_of.get(), labels->values.size());
    const plexus::sinks::FrameScore score = plexus::sinks::score_segmentation(
        cluster_of, clusters->indices.size(), labels->values, options_);

    plexus::Results& results = ctx.results();
    results.record("f1", score.f1());
    results.record("precision", score.precision());
    results.record("recall", score.recall());
    results.record("tp", static_cast<double>(score.tp));
    results.record("fp", static_cast<double>(score.fp));
    results.record("fn", static_cast<double>(score.fn));
    results.record("over", static_cast<double>(score.over));
    results.record("under", static_cast<double>(score.under));
    pooled_ += score;
    f1_sum_ += score.f1();
    ++frames_;
  }

  void finish(plexus::Results& results) override {
    results.set("frames", static_cast<double>(frames_));
    if (frames_ == 0) return;  // no mean of nothing
    results.set("mean_f1", f1_sum_ / static_cast<double>(frames_));
    results.set("pooled_f1", pooled_.f1());
    results.set("pooled_precision", pooled_.precision());
    results.set("pooled_recall", pooled_.recall());
  }

 private:
  plexus::sinks::SegmentationScoreOptions options_;
  plexus::sinks::DetectionCounts pooled_;
  double f1_sum_ = 0.0;
  std::int64_t frames_ = 0;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("segmentation_eval");
  m.stage<SegmentationEval>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
