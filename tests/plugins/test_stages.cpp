// tests/plugins/test_stages.cpp — small stages for the framework's own tests.
//
// counter_source counts frames; accumulate keeps a running sum (state across frames); add
// joins two branches (the second optional); every_other produces only on even frames; fail_on
// throws on chosen frames; text_sink writes one line per frame. Each can sleep (`delay_ms`) so
// that parallel branches really overlap in the thread-count tests. The contract tests use
// grid_source, flatten, keep_grid, needs_grid, place and band, which declare conditional
// outputs, port properties, needs and parameter checks (and pass values through unchanged).
#include <chrono>
#include <fstream>
#include <optional>
#include <thread>

#include "plexus/plexus.hpp"
#include "plexus/plugin_export.hpp"
#include "test_value.hpp"

namespace {

using plexus::ContractBuilder;
using plexus::ParamSpec;
using plexus::StageKind;
using plexus::test::TestValue;

void pause(std::int64_t ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

class CounterSource final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("counter_source", StageKind::source)
        .doc("Emits start, start+1, ... for `count` frames, then ends its stream.")
        .output<TestValue>("value", "the frame's number, offset by `start`")
        .param(ParamSpec::integer("count", 10).at_least(0).doc("frames before the end"))
        .param(ParamSpec::integer("start", 0).doc("first value"))
        .param(ParamSpec::integer("delay_ms", 0).range(0, 10000).unit("ms").doc("sleep per frame"))
        .param(ParamSpec::integer("stamp_ms", 0).at_least(0).unit("ms")
                   .doc("frame k's stamp is k × stamp_ms; 0 sets no stamp"))
        .build();
  }
  void configure(const plexus::Params& p) override {
    count_ = p.integer("count");
    start_ = p.integer("start");
    delay_ = p.integer("delay_ms");
    stamp_ms_ = p.integer("stamp_ms");
  }
  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() >= count_) return ctx.end_of_stream();
    pause(delay_);
    if (stamp_ms_ > 0) ctx.set_stamp(double(ctx.frame() * stamp_ms_) / 1000.0);
    ctx.output("value", TestValue{start_ + ctx.frame()});
  }

 private:
  std::int64_t count_ = 0, start_ = 0, delay_ = 0, stamp_ms_ = 0;
};

// A source that reports the tick's stamp it sees, as a stream that samples the clock would.
class TickStampSource final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("tick_stamp_source", StageKind::source)
        .doc("Emits the tick's stamp in milliseconds, or -1 when the tick has none.")
        .output<TestValue>("value", "the tick's stamp (ms), -1 without a clock")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    const std::optional<double> stamp = ctx.tick_stamp();
    ctx.output("value", TestValue{stamp ? std::int64_t(*stamp * 1000.0 + 0.5) : -1});
  }
};

// A simulated plant: a source that takes a command from the previous tick.
class EchoSource final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("echo_source", StageKind::source)
        .doc("Emits the previous tick's command + 1 (1 on the first tick) for `count` frames.")
        .optional_input<TestValue>("command", "the command, read from the previous tick")
        .output<TestValue>("value", "command + 1")
        .param(ParamSpec::integer("count", 10).at_least(0).doc("frames before the end"))
        .build();
  }
  void configure(const plexus::Params& p) override { count_ = p.integer("count"); }
  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() >= count_) return ctx.end_of_stream();
    const auto command = ctx.input<TestValue>("command");
    ctx.output("value", TestValue{(command ? command->value : 0) + 1});
  }

 private:
  std::int64_t count_ = 0;
};

class Accumulate final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("accumulate", StageKind::filter)
        .doc("Running sum of gain × value over the frames so far (state across frames).")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the running sum")
        .param(ParamSpec::integer("gain", 1).doc("factor applied to each value"))
        .param(ParamSpec::integer("delay_ms", 0).range(0, 10000).unit("ms").doc("sleep per frame"))
        .build();
  }
  void configure(const plexus::Params& p) override {
    gain_ = p.integer("gain");
    delay_ = p.integer("delay_ms");
  }
  void process(plexus::StageContext& ctx) override {
    pause(delay_);
    sum_ += gain_ * ctx.input<TestValue>("value")->value;
    ctx.output("value", TestValue{sum_});
  }

 private:
  std::int64_t gain_ = 1, delay_ = 0, sum_ = 0;
};

class Add final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("add", StageKind::filter)
        .doc("a + b; b is optional and counts as 0 when empty.")
        .input<TestValue>("a", "first term")
        .optional_input<TestValue>("b", "second term")
        .output<TestValue>("sum", "a + b")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    auto b = ctx.input<TestValue>("b");
    ctx.results().count(b ? "with_b" : "without_b");
    ctx.output("sum", TestValue{ctx.input<TestValue>("a")->value + (b ? b->value : 0)});
  }
};

class EveryOther final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("every_other", StageKind::filter)
        .doc("Passes its input on even frames and produces nothing on odd frames.")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the same number, on even frames only")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() % 2 == 0) ctx.output("value", ctx.input<TestValue>("value"));
  }
};

class FailOn final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("fail_on", StageKind::filter)
        .doc("Passes its input on, but throws on the frames listed in `frames`.")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the same number")
        .param(ParamSpec::numbers("frames", {}).doc("frame numbers on which to throw"))
        .param(ParamSpec::input_path("must_exist").doc("when set, a file configure() checks"))
        .build();
  }
  void configure(const plexus::Params& p) override {
    for (double f : p.numbers("frames")) frames_.push_back(std::int64_t(f));
    if (p.has("must_exist") && !std::ifstream(p.path("must_exist")))
      throw plexus::ParamError("must_exist", "no such file: " + p.path("must_exist").string());
  }
  void process(plexus::StageContext& ctx) override {
    for (auto f : frames_)
      if (f == ctx.frame()) throw plexus::Error("planned failure");
    ctx.output("value", ctx.input<TestValue>("value"));
  }

 private:
  std::vector<std::int64_t> frames_;
};

// A stage whose factory fails, as a driver stage's might when its library finds no hardware.
class ThrowsWhenMade final : public plexus::Stage {
 public:
  ThrowsWhenMade() { throw plexus::Error("no sensor on this bus"); }
  static plexus::StageContract contract() {
    return ContractBuilder("throws_when_made", StageKind::source)
        .doc("Throws from its constructor: the plugin factory fails.")
        .output<TestValue>("value", "never produced")
        .build();
  }
  void process(plexus::StageContext&) override {}
};

// A source whose `value` is "organized" in the frame its `frame` parameter names; `extra`
// exists only when `extra` is set, `pose_value` only in mode "posed".
class GridSource final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    namespace property = plexus::property;
    return ContractBuilder("grid_source", StageKind::source)
        .doc("Emits the frame number, as an organized value in frame `frame`, for 3 frames.")
        .output<TestValue>("value", "the frame's number")
            .has(property::organized, "yes")
            .has_from_param(property::frame, "frame")
        .output<TestValue>("extra", "`extra` on every frame").only_when_set("extra")
        .output<TestValue>("pose_value", "the frame's number as a \"pose\"")
            .only_when("mode", "posed").only_when_set("pose_file")
            .has(property::frame, "world").has_from_param(property::sensor_frame, "frame")
        .param(ParamSpec::string("frame", "camera").doc("the frame `value` is in"))
        .param(ParamSpec::integer("extra").doc("when set, `extra` carries it"))
        .param(ParamSpec::choice("mode", "plain", {"plain", "posed"}).doc("posed: emit pose_value"))
        .param(ParamSpec::string("pose_file").doc("also switches pose_value on"))
        .build();
  }
  void configure(const plexus::Params& p) override {
    if (p.has("extra")) extra_ = p.integer("extra");
    posed_ = p.string("mode") == "posed" || p.has("pose_file");
  }
  void process(plexus::StageContext& ctx) override {
    if (ctx.frame() >= 3) return ctx.end_of_stream();
    ctx.output("value", TestValue{ctx.frame()});
    if (extra_) ctx.output("extra", TestValue{*extra_});
    if (posed_) ctx.output("pose_value", TestValue{ctx.frame()});
  }

 private:
  std::optional<std::int64_t> extra_;
  bool posed_ = false;
};

// Passes its value through, declared unorganized (as a voxel grid's output is).
class Flatten final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    namespace property = plexus::property;
    return ContractBuilder("flatten", StageKind::filter)
        .doc("Passes the value through; its output is not organized, in the input's frame.")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the same number")
            .has(property::organized, "no").has_like(property::frame, "value")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    ctx.output("value", ctx.input<TestValue>("value"));
  }
};

// Passes its value through, keeping whatever its input is.
class KeepGrid final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    namespace property = plexus::property;
    return ContractBuilder("keep_grid", StageKind::filter)
        .doc("Passes the value through, organized and framed as its input.")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the same number")
            .has_like(property::organized, "value").has_like(property::frame, "value")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    ctx.output("value", ctx.input<TestValue>("value"));
  }
};

// Needs an organized value (as depth_map needs an organized cloud).
class NeedsGrid final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    namespace property = plexus::property;
    return ContractBuilder("needs_grid", StageKind::sink)
        .doc("Accepts only organized values.")
        .input<TestValue>("value", "an organized number").needs(property::organized, "yes")
        .build();
  }
  void process(plexus::StageContext&) override {}
};

// Needs its value in the frame that its pose places (as to_world does).
class Place final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    namespace property = plexus::property;
    return ContractBuilder("place", StageKind::filter)
        .doc("Passes `value` through into the pose's frame.")
        .input<TestValue>("value", "a number in the pose's sensor frame")
            .needs_same(property::frame, "pose", property::sensor_frame)
        .input<TestValue>("pose", "a pose in frame world").needs(property::frame, "world")
        .output<TestValue>("value", "the same number")
            .has_like(property::frame, "pose").has_like(property::organized, "value")
        .build();
  }
  void process(plexus::StageContext& ctx) override {
    ctx.output("value", ctx.input<TestValue>("value"));
  }
};

// Passes values inside [lo, hi]; a band whose bounds are crossed is refused by its check.
class Band final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("band", StageKind::filter)
        .doc("Passes values in [lo, hi].")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the number, when inside the band")
        .param(ParamSpec::real("lo").required().unit("m").doc("lower bound"))
        .param(ParamSpec::real("hi", 10.0).unit("m").doc("upper bound"))
        .check([](const plexus::Params& p, plexus::ParamProblems& problems) {
          if (p.real("lo") >= p.real("hi"))
            problems.add("hi", "must be greater than lo (" + plexus::format_number(p.real("lo")) +
                                   ")");
        })
        .build();
  }
  void configure(const plexus::Params& p) override {
    lo_ = p.real("lo");
    hi_ = p.real("hi");
  }
  void process(plexus::StageContext& ctx) override {
    auto v = ctx.input<TestValue>("value");
    if (double(v->value) >= lo_ && double(v->value) <= hi_) ctx.output("value", v);
  }

 private:
  double lo_ = 0, hi_ = 0;
};

// Reads its parameter as another type than it declares: a plugin bug.
class MisreadsParam final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("misreads_param", StageKind::filter)
        .doc("Declares `gain` a double and reads it as an int.")
        .input<TestValue>("value", "a number")
        .param(ParamSpec::real("gain", 1.0).doc("a factor"))
        .build();
  }
  void configure(const plexus::Params& p) override { (void)p.integer("gain"); }
  void process(plexus::StageContext&) override {}
};

// Multiplies values by the sum of `weights`, a yaml parameter: a list of mappings {w: number}.
// Its check refuses an item that is not such a mapping, at the item; configure() refuses a
// negative weight at the weight (a rule validation does not know, as a missing file is).
class WeightedSum final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("weighted_sum", StageKind::filter)
        .doc("Multiplies each value by the sum of its weights.")
        .input<TestValue>("value", "a number")
        .output<TestValue>("value", "the number times the sum of the weights")
        .param(ParamSpec::yaml("weights").required().doc("a list of {w: number}"))
        .check(plexus::check_by_throwing([](const plexus::Params& p) { read(p); }))
        .build();
  }
  static std::vector<std::pair<double, plexus::SourceLocation>> read(const plexus::Params& p) {
    using Kind = plexus::RawValue::Kind;
    const plexus::RawValue& list = p.yaml("weights");
    if (list.kind != Kind::sequence)
      throw plexus::ParamValueError("weights", list.where, "must be a list of {w: number}");
    std::vector<std::pair<double, plexus::SourceLocation>> out;
    for (const auto& item : list.items) {
      if (item.kind != Kind::mapping || item.entries.size() != 1 ||
          item.entries[0].first.scalar != "w")
        throw plexus::ParamValueError("weights", item.where,
                                      "each item must be a mapping {w: number}, not " +
                                          item.describe());
      const plexus::RawValue& w = item.entries[0].second;
      out.emplace_back(std::stod(w.scalar), w.where);
    }
    return out;
  }
  void configure(const plexus::Params& p) override {
    sum_ = 0;
    for (const auto& [w, where] : read(p)) {
      if (w < 0) throw plexus::ParamValueError("weights", where, "a weight must not be negative");
      sum_ += w;
    }
  }
  void process(plexus::StageContext& ctx) override {
    ctx.output("value", TestValue{std::int64_t(double(ctx.input<TestValue>("value")->value) * sum_)});
  }

 private:
  double sum_ = 0;
};

class TextSink final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    return ContractBuilder("text_sink", StageKind::sink)
        .doc("Writes `frame N: value` per frame to `path` and counts lines in its results.")
        .input<TestValue>("value", "the number to write")
        .param(ParamSpec::output_path("path", "values.txt").doc("output file"))
        .param(ParamSpec::integer("delay_ms", 0).range(0, 10000).unit("ms").doc("sleep per frame"))
        .build();
  }
  void configure(const plexus::Params& p) override {
    out_.open(p.path("path"), std::ios::trunc);
    if (!out_) throw plexus::ParamError("path", "cannot open " + p.path("path").string());
    delay_ = p.integer("delay_ms");
  }
  void process(plexus::StageContext& ctx) override {
    pause(delay_);
    out_ << "frame " << ctx.frame() << ": " << ctx.input<TestValue>("value")->value << "\n";
    ctx.results().count("lines");
    ctx.results().record("value", double(ctx.input<TestValue>("value")->value));
  }
  void finish(plexus::Results& results) override {
    out_.flush();
    results.set("finished", "yes");
  }

 private:
  std::ofstream out_;
  std::int64_t delay_ = 0;
};

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("test_stages");
  m.stage<CounterSource>().stage<TickStampSource>().stage<EchoSource>().stage<Accumulate>().stage<Add>().stage<EveryOther>().stage<FailOn>()
      .stage<TextSink>().stage<ThrowsWhenMade>().stage<GridSource>().stage<Flatten>()
      .stage<KeepGrid>().stage<NeedsGrid>().stage<Place>().stage<Band>().stage<MisreadsParam>()
      .stage<WeightedSum>();
  m.port_type<TestValue>("an integer, for the framework's tests");
  return m;
}

}  // namespace

PLEXUS_PLUGIN(manifest)
