// twist_jsonl_stage.cpp — the twist_jsonl sink stage type and the plugin's manifest.
//
//   cmd_vel:
//     use: twist_jsonl
//     inputs: { twist: dwa.cmd_vel }
//     params: { path: cmd_vel.jsonl }
#include <memory>

#include "obstacle_jsonl.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/navigation.hpp"
#include "twist_jsonl.hpp"

namespace plexus::sinks {
namespace {

class TwistJsonl final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("twist_jsonl", plexus::StageKind::sink)
        .doc("Writes each tick's velocity command (the future ROS 2 /cmd_vel) as one JSON line: "
             "{\"frame\", \"stamp\" (the twist's), \"linear\": [x,y,z] (m/s), \"angular\": "
             "[x,y,z] (rad/s)}, in the twist's base frame. A tick without a command writes "
             "{\"frame\", \"stamp\" (the tick's; absent without a clock), \"twist\": null}, so "
             "the file has one line per tick and a missing command is told from a stop. Each "
             "line is written whole or not at all (as obstacle_jsonl does); a NaN or infinite "
             "value is an error. The file is truncated when the run starts and synced to disk "
             "when it ends.")
        .optional_input<plexus::Twist>("twist", "the command, e.g. dwa's")
        .param(ParamSpec::output_path("path", "cmd_vel.jsonl")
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
    const auto twist = ctx.input<plexus::Twist>("twist");
    if (twist) {
      file_->append(plexus::sinks::twist_json_line(ctx.frame(), *twist));
      ctx.results().count("commands");
    } else {
      file_->append(plexus::sinks::no_twist_json_line(ctx.frame(), ctx.tick_stamp()));
      ctx.results().count("no_command");
    }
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
  plexus::PluginManifest m("twist_jsonl");
  m.stage<TwistJsonl>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
