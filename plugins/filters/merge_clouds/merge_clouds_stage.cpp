// merge_clouds_stage.cpp — the merge_clouds stage type and the plugin's manifest.
//
//   merge:
//     use: merge_clouds
//     inputs: { cloud_0: upper.cloud, cloud_1: lower.cloud }
//     params: { frame: head, mount_0: [0, 0, 0.03, 0, 7.5, 0], mount_1: [0, 0, -0.03, 0, 52.5, 0] }
//   ground: { use: ground_tracker, inputs: { cloud: merge.cloud } }
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "merge_clouds.hpp"
#include "plexus/camera_mount.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/index_map.hpp"

namespace plexus::filters {
namespace {

constexpr int kMaxCameras = 4;
constexpr int kRequiredCameras = 2;

std::string indexed(const char* name, int i) { return name + std::to_string(i); }

// Seed 002, II: the head pitched 30° down, the two cameras 45° apart in pitch about it, so
// 30 ∓ 22.5°; the 6 cm between them is a guess (the seed gives no positions).
const std::vector<double> kUpperMount = {0.0, 0.0, 0.03, 0.0, 7.5, 0.0};
const std::vector<double> kLowerMount = {0.0, 0.0, -0.03, 0.0, 52.5, 0.0};

struct MergeConfig {
  std::array<bool, kMaxCameras> mounted{};
  std::array<Eigen::Isometry3d, kMaxCameras> target_from_camera;
  std::array<std::string, kMaxCameras> camera_frame;
  std::string frame;
};

// Reads and checks the parameters as configure() does; a NaN or infinite mount entry is a
// ParamError at that mount.
MergeConfig read_config(const plexus::Params& p) {
  MergeConfig c;
  c.frame = p.string("frame");
  for (int i = 0; i < kMaxCameras; ++i) {
    const std::string mount = indexed("mount_", i);
    c.camera_frame[i] = p.string(indexed("camera_frame_", i));
    c.target_from_camera[i] = Eigen::Isometry3d::Identity();
    if (!p.has(mount)) continue;
    const auto& m = p.numbers(mount);
    for (double v : m)
      if (!std::isfinite(v))
        throw plexus::ParamError(mount, mount + " holds a NaN or infinite value: give the "
                                        "camera's position (m) and roll, pitch, yaw (deg)");
    c.mounted[i] = true;
    c.target_from_camera[i] = plexus::camera_mount({m[0], m[1], m[2]}, {m[3], m[4], m[5]});
  }
  return c;
}

class MergeClouds final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    plexus::ContractBuilder b("merge_clouds", plexus::StageKind::filter);
    b.doc("Merges 2 to 4 camera clouds, each in its camera's optical frame, into one "
          "unorganized cloud in the target frame `frame` (seed 002, II: Hubo 2+'s two depth "
          "cameras 45° apart in pitch on a head pitched 30° down). Camera i is mounted at "
          "`mount_i` = [x, y, z, roll, pitch, yaw] (m, deg; the camera body in the target "
          "frame, x forward, y left, z up, pitch positive looks down, as camera_pose). NaN "
          "points are dropped; `index_map_i` maps each point of cloud i to its index in the "
          "merged cloud (-1 when dropped). Refuses a cloud whose frame_id is not "
          "`camera_frame_i`.");
    for (int i = 0; i < kMaxCameras; ++i) {
      const std::string port = indexed("cloud_", i);
      const std::string doc = "camera " + std::to_string(i) + "'s cloud, in its optical frame";
      if (i < kRequiredCameras)
        b.input<plexus::Cloud>(port, doc);
      else
        b.optional_input<plexus::Cloud>(port, doc + " (needs mount_" + std::to_string(i) + ")");
    }
    b.output<plexus::Cloud>("cloud", "every finite point of the inputs, in frame `frame`: "
                                     "cloud_0's first, then cloud_1's, ...")
        .has(plexus::property::organized, "no")
        .has_from_param(plexus::property::frame, "frame");
    for (int i = 0; i < kMaxCameras; ++i) {
      b.output<plexus::IndexMap>(indexed("index_map_", i),
                                 "for point k of cloud_" + std::to_string(i) +
                                     ": its index in the merged cloud, -1 when dropped (NaN); "
                                     "empty when the input was empty on this tick");
      if (i >= kRequiredCameras) b.only_when_set(indexed("mount_", i));
    }
    b.param(ParamSpec::string("frame", "head").doc("the merged cloud's frame id"));
    for (int i = 0; i < kMaxCameras; ++i) {
      ParamSpec mount = i == 0   ? ParamSpec::numbers("mount_0", kUpperMount)
                        : i == 1 ? ParamSpec::numbers("mount_1", kLowerMount)
                                 : ParamSpec::numbers(indexed("mount_", i));
      b.param(mount.size(6).range(-360.0, 360.0)
                  .doc("camera " + std::to_string(i) +
                       "'s body in the target frame: x, y, z (m), roll, pitch (positive looks "
                       "down), yaw (deg)" +
                       (i == 0   ? "; seed 002's upper Xtion, 30 - 22.5° down"
                        : i == 1 ? "; seed 002's lower Xtion, 30 + 22.5° down"
                                 : "; unset: no camera " + std::to_string(i))));
    }
    for (int i = 0; i < kMaxCameras; ++i)
      b.param(ParamSpec::string(indexed("camera_frame_", i), "camera")
                  .doc("the frame_id cloud_" + std::to_string(i) + " must carry"));
    b.check(plexus::check_by_throwing([](const plexus::Params& p) { read_config(p); }));
    return b.build();
  }

  void configure(const plexus::Params& p) override { config_ = read_config(p); }

  void process(plexus::StageContext& ctx) override {
    std::vector<MergeSource> sources;
    std::vector<std::shared_ptr<const plexus::Cloud>> held;
    for (int i = 0; i < kMaxCameras; ++i) {
      const std::string port = indexed("cloud_", i);
      auto cloud = ctx.input<plexus::Cloud>(port);
      if (cloud) {
        if (!config_.mounted[i])
          throw plexus::Error("input '" + port + "' is connected but mount_" +
                              std::to_string(i) + " is not set: say where camera " +
                              std::to_string(i) + " is");
        if (!cloud->frame_id.empty() && cloud->frame_id != config_.camera_frame[i])
          throw plexus::Error("input '" + port + "' is in frame '" + cloud->frame_id +
                              "' but mount_" + std::to_string(i) + " places frame '" +
                              config_.camera_frame[i] + "' (parameter camera_frame_" +
                              std::to_string(i) + ")");
      }
      if (i >= kRequiredCameras && !config_.mounted[i]) continue;
      sources.push_back({cloud.get(), config_.target_from_camera[i]});
      held.push_back(std::move(cloud));
    }
    MergedClouds merged = merge_clouds(sources, config_.frame);
    ctx.results().record("points", double(merged.cloud.size()));
    std::size_t in_points = 0;
    for (const auto& c : held)
      if (c) in_points += c->size();
    ctx.results().record("dropped", double(in_points - merged.cloud.size()));
    ctx.output("cloud", std::move(merged.cloud));
    for (std::size_t k = 0; k < merged.maps.size(); ++k)
      ctx.output(indexed("index_map_", static_cast<int>(k)), std::move(merged.maps[k]));
  }

 private:
  MergeConfig config_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("merge_clouds");
  m.stage<MergeClouds>();
  return m;
}

}  // namespace
}  // namespace plexus::filters

PLEXUS_PLUGIN(plexus::filters::manifest)
