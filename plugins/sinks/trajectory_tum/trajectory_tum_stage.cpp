// trajectory_tum_stage.cpp — the trajectory_tum sink stage type and the plugin's manifest.
//
//   estimate:
//     use: trajectory_tum
//     inputs: { pose: ekf.pose }          # or { poses: truth.odometry }, never both
//     params: { path: estimate.txt }
//   # then: evo_ape tum out/g1/truth.txt out/g1/estimate.txt
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "obstacle_jsonl.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"
#include "tum_line.hpp"

namespace plexus::sinks {
namespace {

constexpr const char* kWho = "trajectory_tum";

std::string stamp_text(double s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9f", s);
  return buf;
}

class TrajectoryTum final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("trajectory_tum", plexus::StageKind::sink)
        .doc("Writes a pose stream as a TUM trajectory file (`stamp tx ty tz qx qy qz qw`, the "
             "stamp with 9 decimals, the rest with 6, qw >= 0), as evo (`evo_ape tum`) reads "
             "it: from `pose` one line per tick, or from `poses` one line per sample of the "
             "batch that has a pose. Connect exactly one of the two: a tick on which both carry "
             "data is an error, and so is a run in which neither ever did (at its end). Stamps "
             "must increase and the frame must not change. The file is truncated when the run "
             "starts; each tick's lines are appended whole in one write, so the file holds "
             "whole lines at every moment, even after a crash; it is synced when the run ends.")
        .optional_input<plexus::Pose>("pose", "one pose per tick, e.g. an estimator's")
        .optional_input<plexus::Odometry>("poses",
                                          "a batch of stamped poses per tick, e.g. a ground truth")
        .param(ParamSpec::output_path("path", "trajectory.txt")
                   .doc("the TUM file; relative paths go under the run's output folder"))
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
    ++ticks_;
    const auto pose = ctx.input<plexus::Pose>("pose");
    const auto poses = ctx.input<plexus::Odometry>("poses");
    if (pose && poses)
      throw plexus::Error(std::string(kWho) +
                          ": both 'pose' and 'poses' carry data on this tick; connect exactly "
                          "one of them (one trajectory per file)");
    if (!pose && !poses) return;
    const char* port = pose ? "pose" : "poses";
    if (port_ && *port_ != port)
      throw plexus::Error(std::string(kWho) + ": '" + port + "' carries data, but '" + *port_ +
                          "' did on an earlier tick; connect exactly one of them");
    port_ = port;
    // The tick's lines, checked against what is written before any of them is: on an error
    // nothing of this tick reaches the file.
    std::string lines;
    std::int64_t count = 0;
    std::optional<double> last = last_stamp_;
    std::optional<std::string> frame = frame_;
    const auto add = [&](double stamp, const Eigen::Isometry3d& p, const std::string& in) {
      if (frame && in != *frame)
        throw plexus::Error(std::string(kWho) + ": a pose in frame '" + in +
                            "' after poses in '" + *frame + "'; one file holds one frame");
      if (last && !(stamp > *last))
        throw plexus::Error(std::string(kWho) + ": stamp " + stamp_text(stamp) +
                            " does not follow " + stamp_text(*last) +
                            "; a TUM trajectory's stamps increase");
      lines += plexus::sinks::tum_line(stamp, p, kWho);
      last = stamp;
      frame = in;
      ++count;
    };
    if (pose) {
      plexus::require_valid(*pose, kWho);
      add(pose->stamp, pose->world_from_sensor, pose->frame_id);
    } else {
      for (const plexus::OdometrySample& s : poses->samples) {
        if (s.has_pose)
          add(s.stamp, s.pose, poses->frame_id);
        else
          ctx.results().count("samples_without_pose");
      }
    }
    if (count == 0) return;
    file_->append(lines);
    last_stamp_ = last;
    frame_ = frame;
    ctx.results().count("poses", count);
  }

  void finish(plexus::Results& results) override {
    if (!file_) return;
    results.set("path", file_->path().string());
    if (frame_) results.set("frame", *frame_);
    file_->close();
    if (ticks_ > 0 && !port_)
      throw plexus::Error(std::string(kWho) + ": neither 'pose' nor 'poses' carried data in " +
                          std::to_string(ticks_) +
                          " ticks; connect exactly one of them (the file is empty)");
  }

 private:
  std::unique_ptr<plexus::sinks::JsonlFile> file_;
  std::optional<std::string> port_;   // the input that carried data first
  std::optional<std::string> frame_;  // the frame of the poses written
  std::optional<double> last_stamp_;  // of the last line written
  std::int64_t ticks_ = 0;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("trajectory_tum");
  m.stage<TrajectoryTum>();
  return m;
}

}  // namespace
}  // namespace plexus::sinks

PLEXUS_PLUGIN(plexus::sinks::manifest)
