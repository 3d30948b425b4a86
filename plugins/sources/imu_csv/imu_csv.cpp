// plugins/sources/imu_csv/imu_csv.cpp — recorded IMU samples as a timed stream (seed 003: the
// D435i's gyro and accelerometer, 200 Hz beside a 30 Hz camera).
//
//   clock: camera
//   stages:
//     camera: { use: depth_images, params: { path: session, layout: tum } }
//     imu:    { use: imu_csv, params: { path: session/imu.csv } }
//
// The file: a header row with `stamp` (seconds) and gx, gy, gz (rad/s), optionally ax, ay, az
// (m/s²), in any order, then one sample per row (plexus/sample_table.hpp). With a clock each
// tick emits the samples stamped in (previous tick, this tick]; without one, one per tick.
#include <string>
#include <vector>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "plexus/sample_stream.hpp"
#include "plexus/sample_table.hpp"
#include "plexus/types/imu.hpp"

namespace plexus::sources {
namespace {

class ImuCsv final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("imu_csv", plexus::StageKind::source)
        .doc("Recorded IMU samples from a comma-separated table: a header row naming the "
             "columns `stamp` (s), gx, gy, gz (rad/s) and optionally ax, ay, az (m/s²), in any "
             "order (others are ignored), then one sample per row; '#' lines skipped. With the "
             "pipeline's `clock:`, each tick emits the samples stamped in (previous tick, this "
             "tick], and the stream ends after the last one; without a clock, one sample per "
             "tick, stamping the tick. A missing column, a cell that is not a finite number or "
             "a stamp that does not increase is an error naming the file and line.")
        .output<plexus::ImuSamples>("imu", "this tick's samples, oldest first; from / to the "
                                           "interval they cover")
        .param(ParamSpec::input_path("path").doc("the IMU table"))
        .param(ParamSpec::string("frame_id", "imu").doc("the IMU's frame"))
        .param(ParamSpec::real("time_offset", 0.0)
                   .unit("s")
                   .doc("added to every stamp of the file, to put it on the clock's time base"))
        .check(plexus::check_by_throwing(&read_samples))
        .build();
  }

  // The file's samples; its problems are ParamErrors on `path` (validate reports them).
  static std::vector<plexus::ImuSample> read_samples(const plexus::Params& p) {
    const std::string file = p.path("path").string();
    try {
      const plexus::SampleTable t = plexus::read_sample_table(p.path("path"), "column");
      if (!t.stamped)
        throw plexus::Error(file + ": the header has no `stamp` column first; an IMU table is "
                            "'stamp,gx,gy,gz[,ax,ay,az]'");
      const std::size_t gx = plexus::column_index(t, "gx", file);
      const std::size_t gy = plexus::column_index(t, "gy", file);
      const std::size_t gz = plexus::column_index(t, "gz", file);
      bool has_accel = false;
      for (const auto& c : t.columns) has_accel = has_accel || c == "ax";
      std::size_t ax = 0, ay = 0, az = 0;
      if (has_accel) {
        ax = plexus::column_index(t, "ax", file);
        ay = plexus::column_index(t, "ay", file);
        az = plexus::column_index(t, "az", file);
      }
      std::vector<plexus::ImuSample> samples(t.rows.size());
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto& r = t.rows[i];
        samples[i].stamp = t.stamps[i];
        samples[i].angular_velocity = {r[gx], r[gy], r[gz]};
        if (has_accel) samples[i].linear_acceleration = {r[ax], r[ay], r[az]};
      }
      return samples;
    } catch (const plexus::ParamError&) {
      throw;
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("path", e.what());
    }
  }

  void configure(const plexus::Params& p) override {
    samples_ = read_samples(p);
    std::vector<double> stamps;
    for (auto& s : samples_) {
      s.stamp += p.real("time_offset");
      stamps.push_back(s.stamp);
    }
    cursor_ = plexus::SampleCursor(std::move(stamps));
    frame_id_ = p.string("frame_id");
  }

  void process(plexus::StageContext& ctx) override {
    if (cursor_.done()) return ctx.end_of_stream();
    plexus::SampleBatch batch;
    try {
      batch = cursor_.next(ctx.tick_stamp());
    } catch (const plexus::Error& e) {
      throw plexus::Error(ctx.stage_id() + ": " + e.what());
    }
    if (!ctx.tick_stamp()) ctx.set_stamp(batch.to);  // the clock, or no clock
    plexus::ImuSamples out;
    out.frame_id = frame_id_;
    out.from = batch.from;
    out.to = batch.to;
    out.samples.assign(samples_.begin() + static_cast<std::ptrdiff_t>(batch.begin),
                       samples_.begin() + static_cast<std::ptrdiff_t>(batch.end));
    ctx.results().record("samples", static_cast<double>(out.samples.size()));
    ctx.output("imu", std::move(out));
  }

 private:
  std::vector<plexus::ImuSample> samples_;
  plexus::SampleCursor cursor_;
  std::string frame_id_;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("imu_csv");
  m.stage<ImuCsv>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
