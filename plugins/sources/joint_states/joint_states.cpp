// plugins/sources/joint_states/joint_states.cpp — a robot's recorded joint positions, one
// sample per frame (seed 001: the joint angles forward kinematics turns into the skeleton).
//
//   clock: camera                       # the depth source's frames stamp the ticks
//   stages:
//     camera: { use: depth_images, params: { path: session, layout: tum } }
//     joints: { use: joint_states, params: { path: session/joint_states.csv, max_dt: 0.02 } }
//
// A file with a `stamp` column is sampled at each tick's stamp (StageContext::tick_stamp, set
// by the pipeline's `clock:` source): the row nearest it, within max_dt. A file without one
// plays row by row, one row per frame, and ends the stream after its last row.
#include <cmath>
#include <sstream>

#include "plexus/sample_table.hpp"
#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/types/robot.hpp"

namespace plexus::sources {
namespace {

class JointStates final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("joint_states", plexus::StageKind::source)
        .doc("A robot's joint positions from a comma-separated table: a header row "
             "`stamp,<joint>,...` (or `<joint>,...` without stamps), then one sample per row. "
             "With stamps, every tick takes the row nearest the tick's stamp, which the "
             "pipeline's `clock:` source sets (an error beyond max_dt, or without a clock); "
             "without stamps, row i is frame i and the stream ends after the last row. Cells "
             "that are not finite numbers, missing cells and stamps that do not increase are "
             "errors naming the file and line.")
        .output<plexus::JointState>("joints",
                                    "the sample: every column's joint name and position "
                                    "(rad, or m for a prismatic joint); its stamp is the row's, "
                                    "or the tick's when the file has no stamps (0 without a clock)")
        .param(ParamSpec::input_path("path").doc("the joint-state table"))
        .param(ParamSpec::real("max_dt", 0.02)
                   .unit("s")
                   .range(0.0, 10.0)
                   .doc("the largest distance from the tick's stamp to the row taken; 0.02 s "
                        "is well inside a 30 Hz frame and above the 10 ms period of Baxter's "
                        "100 Hz /robot/joint_states"))
        .check(plexus::check_by_throwing(&read_table))
        .build();
  }

  // The table `path` names; its problems are ParamErrors on `path` (validate reports them).
  static plexus::SampleTable read_table(const plexus::Params& p) {
    try {
      return plexus::read_sample_table(p.path("path"), "joint");
    } catch (const plexus::ParamError&) {
      throw;
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("path", e.what());
    }
  }

  void configure(const plexus::Params& p) override {
    file_ = p.path("path").string();
    max_dt_ = p.real("max_dt");
    table_ = read_table(p);
  }

  void process(plexus::StageContext& ctx) override {
    const std::optional<double> tick = ctx.tick_stamp();
    std::size_t row = 0;
    double stamp = tick.value_or(0.0);
    if (table_.stamped) {
      if (!tick)
        throw plexus::Error("joint_states: " + file_ + " has a stamp column, so it is sampled "
                            "at each tick's stamp, but the pipeline names no `clock:` source "
                            "(add `clock: <the camera's stage>`, or drop the stamp column to "
                            "play one row per frame)");
      row = table_.nearest(*tick);
      const double dt = table_.stamps[row] - *tick;
      if (std::abs(dt) > max_dt_) {
        std::ostringstream m;
        m.precision(15);
        m << "joint_states: no sample within max_dt = " << max_dt_ << " s of the tick's stamp "
          << *tick << " s: the nearest is " << file_ << ":" << table_.lines[row] << " (stamp "
          << table_.stamps[row] << ", " << std::abs(dt) << " s " << (dt < 0 ? "before" : "after")
          << "; the file covers " << table_.stamps.front() << " to " << table_.stamps.back()
          << ")";
        throw plexus::Error(m.str());
      }
      stamp = table_.stamps[row];
    } else {
      if (ctx.frame() >= static_cast<std::int64_t>(table_.rows.size())) {
        ctx.end_of_stream();
        return;
      }
      row = static_cast<std::size_t>(ctx.frame());
    }
    ctx.set_stamp(stamp);
    plexus::JointState state;
    state.names = table_.columns;
    state.positions = table_.rows[row];
    state.stamp = stamp;
    ctx.output("joints", std::move(state));
  }

 private:
  std::string file_;
  double max_dt_ = 0.02;
  plexus::SampleTable table_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("joint_states");
  m.stage<JointStates>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
