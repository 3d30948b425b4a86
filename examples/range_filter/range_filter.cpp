// examples/range_filter/range_filter.cpp — a complete plexus plugin in one file.
//
// Keeps the points of a camera-frame cloud whose distance from the sensor lies in
// [min_range, max_range] and publishes how many it kept. docs/writing-a-plugin.md walks
// through it line by line.
#include <cmath>

#include <plexus/plexus.hpp>
#include <plexus/types/cloud.hpp>

namespace {

class RangeFilter final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    return plexus::ContractBuilder("range_filter", plexus::StageKind::filter)
        .doc("Keeps the points whose distance from the sensor lies in [min_range, max_range]; "
             "the output is unorganized.")
        .input<plexus::Cloud>("cloud", "points in the sensor's frame")
        .output<plexus::Cloud>("cloud", "the points within range")
        .param(ParamSpec::real("min_range", 0.3).unit("m").at_least(0).doc("nearest kept distance"))
        .param(ParamSpec::real("max_range", 4.0).unit("m").at_least(0).doc("farthest kept distance"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    min_ = p.real("min_range");
    max_ = p.real("max_range");
    if (min_ >= max_)
      throw plexus::ParamError("max_range", "must be greater than min_range");
  }

  void process(plexus::StageContext& ctx) override {
    auto in = ctx.input<plexus::Cloud>("cloud");
    if (in->frame_id == plexus::kWorldFrame)
      throw plexus::Error("range_filter measures from the sensor: give it a camera-frame cloud");
    plexus::Cloud out;
    out.frame_id = in->frame_id;
    out.stamp = in->stamp;
    out.points.reserve(in->size());
    for (const auto& p : in->points) {
      const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      if (std::isfinite(r) && r >= min_ && r <= max_) out.points.push_back(p);
    }
    ctx.results().record("kept", double(out.size()));
    ctx.output("cloud", std::move(out));
  }

 private:
  double min_ = 0.3, max_ = 4.0;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("range_filter", "1.0.0");
  m.stage<RangeFilter>();
  return m;
}

}  // namespace

PLEXUS_PLUGIN(manifest)
