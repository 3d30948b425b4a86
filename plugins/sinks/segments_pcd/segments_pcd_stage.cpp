// segments_pcd_stage.cpp — the segments_pcd sink: each frame's segmentation as a binary PCD of
// the original points with their segment label (x y z label), one file per frame, and the
// plugin's manifest.
#include <filesystem>

#include "plexus/frame_files.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "segments_pcd.hpp"

namespace plexus::sinks {
namespace {

class SegmentsPcd final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("segments_pcd", plexus::StageKind::sink)
        .doc("Writes each frame's segmentation as a binary PCD with fields x y z label over the "
             "original points, in their order (an organized cloud keeps its width and height): "
             "label k + 1 for the points of cluster k (clusters in their order, the first when "
             "several hold a point), 0 for the others and for NaN points. One file per frame, "
             "<path>/frame_000000.pcd, frame_000001.pcd, ... (the frame number: name order is "
             "frame order), each written under a temporary name and renamed, so a file is "
             "complete or absent; readable by pcl::io::loadPCDFile and pcd_sequence. Clusters "
             "of a downsampled cloud need voxel_of: an original point gets the label of the "
             "cluster holding its voxel.")
        .input<plexus::Cloud>("cloud", "the original cloud, organized or not")
        .input<plexus::Clusters>("clusters",
                                 "the segmentation: indices into `cloud`, or into the "
                                 "downsampled cloud voxel_of maps to")
        .optional_input<plexus::IndexMap>("voxel_of",
                                          "original point -> index in the clusters' cloud "
                                          "(voxel_grid's voxel_of); required when the clusters "
                                          "index a downsampled cloud")
        .param(ParamSpec::output_path("path", "segments")
                   .doc("folder the files go into, created when missing"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto clusters = ctx.input<plexus::Clusters>("clusters");
    const auto voxel_of = ctx.input<plexus::IndexMap>("voxel_of");
    plexus::sinks::segment_labels(*cloud, *clusters, voxel_of.get(), labels_);
    writer_.write(folder_ / plexus::frame_file_name(ctx.frame(), "pcd"), cloud->points, &labels_,
                  "segments_pcd");
    ctx.results().count("files");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::vector<std::uint32_t> labels_;  // reused from frame to frame
  plexus::BinaryPcdWriter writer_;
};

// Per-point labels (self-identification's categories, ground truth) as the same files.
class LabelsPcd final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("labels_pcd", plexus::StageKind::sink)
        .doc("Writes each frame's per-point labels as a binary PCD with fields x y z label "
             "over the original points, in their order (an organized cloud keeps its width "
             "and height), one file per frame as segments_pcd does: <path>/frame_000000.pcd, "
             "... each complete or absent. Labels of a subset of the points (skeleton_roi's "
             "region of interest, a voxel grid's output) are lifted through its index map; "
             "points outside it, and NaN points, get 0.")
        .input<plexus::Cloud>("cloud", "the original cloud, organized or not")
        .input<plexus::Labels>("labels", "one label per point of `cloud`, or of the cloud "
                                         "`index_map` maps into")
        .optional_input<plexus::IndexMap>("index_map",
                                          "original point -> index into the labels (e.g. "
                                          "skeleton_roi's index_map); -1 for none")
        .param(ParamSpec::output_path("path", "labels")
                   .doc("folder the files go into, created when missing"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    folder_ = plexus::create_output_folder(p.path("path"), "path");
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    const auto labels = ctx.input<plexus::Labels>("labels");
    const auto index_map = ctx.input<plexus::IndexMap>("index_map");
    plexus::sinks::lift_labels(*cloud, labels->values, index_map.get(), "labels_pcd", labels_);
    writer_.write(folder_ / plexus::frame_file_name(ctx.frame(), "pcd"), cloud->points, &labels_,
                  "labels_pcd");
    ctx.results().count("files");
  }

  void finish(plexus::Results& results) override { results.set("path", folder_.string()); }

 private:
  std::filesystem::path folder_;
  std::vector<std::uint32_t> labels_;  // reused from frame to frame
  plexus::BinaryPcdWriter writer_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("segments_pcd");
  m.stage<SegmentsPcd>();
  m.stage<LabelsPcd>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
