// collision_jsonl_stage.cpp — the collision_jsonl sink stage type and the plugin's manifest.
#include <memory>

#include "collision_jsonl.hpp"
#include "obstacle_jsonl.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sinks {
namespace {

class CollisionJsonl final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("collision_jsonl", plexus::StageKind::sink)
        .doc("Writes each frame's collision points (collision_predictor) as one JSON line: "
             "{\"frame\", \"stamp\", \"arms\": {\"left\": {\"distance\", \"sphere\", \"p_cr\", "
             "\"p_co\", \"p_co_filtered\", \"velocity\"} or null, \"right\": ...}}, in the "
             "sensor frame (m, m/s). Each line is written whole or not at all (as obstacle_jsonl "
             "does); a NaN or infinite value is an error. The file is truncated when the run "
             "starts and synced to disk when it ends.")
        .input<plexus::CollisionPoints>("collisions", "per arm, the nearest obstacle or none")
        .param(ParamSpec::output_path("path", "collisions.jsonl")
                   .doc("the JSON Lines file; relative paths go under the run's output folder"))
        .build();
  }

  void configure(const plexus::Params& params) override {
    try {
      file_ = std::make_unique<plexus::sinks::JsonlFile>(params.path("path"));
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("path", e.what());
    }
  }

  void process(plexus::StageContext& ctx) override {
    const auto collisions = ctx.input<plexus::CollisionPoints>("collisions");
    file_->append(plexus::sinks::collisions_json_line(ctx.frame(), *collisions));
    ctx.results().count("lines");
  }

  void finish(plexus::Results& results) override {
    if (!file_) return;
    results.set("path", file_->path().string());
    file_->close();
  }

 private:
  std::unique_ptr<plexus::sinks::JsonlFile> file_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("collision_jsonl");
  m.stage<CollisionJsonl>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
