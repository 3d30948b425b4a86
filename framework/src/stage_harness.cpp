// StageHarness: one stage type, loaded from its plugin, run tick by tick for tests.
#include "plexus/testing/stage_harness.hpp"

#include <cstdlib>

#include "plexus/pipeline.hpp"
#include "plexus/pipeline_config.hpp"
#include "plexus/plugin_registry.hpp"

namespace plexus::testing {

namespace fs = std::filesystem;

namespace {

const PluginRegistry& test_registry() {
  static const PluginRegistry registry = PluginRegistry::load(plugin_search_path({}));
  return registry;
}

class HarnessContext final : public StageContext {
 public:
  explicit HarnessContext(const StageContract& contract)
      : contract_(contract),
        inputs_(contract.inputs.size()),
        outputs_(contract.outputs.size()) {}

  std::int64_t frame() const override { return frame_; }
  const std::string& stage_id() const override { return contract_.name; }
  Results& results() override { return results_; }
  void end_of_stream() override {
    if (contract_.kind != StageKind::source)
      throw PluginBug("stage type '" + contract_.name + "' called end_of_stream() but is "
                             "not a source");
    ended_ = true;
  }
  std::optional<Stamp> tick_stamp() const override { return tick_stamp_; }
  bool stop_requested() const override { return stop_requested_; }
  void set_stamp(Stamp stamp) override {
    if (contract_.kind != StageKind::source)
      throw PluginBug("stage type '" + contract_.name + "' called set_stamp() but is not a "
                             "source");
    stamp_ = stamp;
  }
  std::shared_ptr<const void> raw_input(const std::string& port, const char* type) const override {
    return inputs_[index(contract_.inputs, port, type, "read input")];
  }
  void raw_output(const std::string& port, const char* type,
                  std::shared_ptr<const void> value) override {
    if (!value) throw PluginBug("null value written to output '" + port + "'");
    outputs_[index(contract_.outputs, port, type, "wrote output")] = std::move(value);
  }

  std::size_t index(const std::vector<PortSpec>& ports, const std::string& port,
                    const char* type, const char* verb) const {
    for (std::size_t i = 0; i < ports.size(); ++i) {
      if (ports[i].name != port) continue;
      if (ports[i].type != type)
        throw PluginBug("stage type '" + contract_.name + "' " + verb + " '" + port +
                               "' as " + type + ", but its contract says " + ports[i].type);
      return i;
    }
    throw PluginBug("stage type '" + contract_.name + "' " + verb + " '" + port +
                           "', which its contract does not declare");
  }

  const StageContract& contract_;
  std::vector<std::shared_ptr<const void>> inputs_;
  std::vector<std::shared_ptr<const void>> outputs_;
  Results results_;
  std::int64_t frame_ = 0;
  bool ended_ = false;
  std::optional<Stamp> tick_stamp_;
  bool stop_requested_ = false;
  std::optional<Stamp> stamp_;
};

}  // namespace

struct StageHarness::Impl {
  const RegisteredStage* type = nullptr;
  std::shared_ptr<Stage> stage;
  std::unique_ptr<HarnessContext> ctx;
  bool finished = false;
};

StageHarness::StageHarness(const std::string& stage_type, const std::string& params_yaml,
                           const fs::path& output_dir)
    : impl_(std::make_unique<Impl>()) {
  const PluginRegistry& registry = test_registry();
  impl_->type = registry.find(stage_type);
  if (!impl_->type) {
    std::string failures;
    for (const auto& f : registry.failures()) failures += "\n  " + f.str();
    throw Error("no plugin provides stage type '" + stage_type + "'" +
                did_you_mean(stage_type, registry.stage_types()) + " (searched:" +
                [&] {
                  std::string s;
                  for (const auto& p : registry.search_path()) s += " " + p.string();
                  return s;
                }() +
                ")" + (failures.empty() ? "" : "; failed libraries:" + failures));
  }
  Diagnostics d;
  const fs::path cwd = fs::current_path();
  auto settings = parse_param_mapping(params_yaml, "<params of " + stage_type + ">", cwd, d);
  Params params = validate_params(impl_->type->contract, settings,
                                  output_dir.empty() ? cwd : fs::absolute(output_dir),
                                  "stage type '" + stage_type + "'", {"<params>", 1, 1}, d);
  if (!d.ok()) throw PipelineError(d);
  impl_->stage = registry.create(*impl_->type);
  impl_->stage->configure(params);
  impl_->ctx = std::make_unique<HarnessContext>(impl_->type->contract);
}

StageHarness::~StageHarness() {
  if (impl_ && impl_->stage && !impl_->finished) {
    try {
      impl_->stage->finish(impl_->ctx->results_);
    } catch (...) {
      // A test that wanted finish() errors calls finish() itself.
    }
  }
}

void StageHarness::set_raw_input(const std::string& port, const char* type,
                                 std::shared_ptr<const void> v) {
  impl_->ctx->inputs_[impl_->ctx->index(impl_->type->contract.inputs, port, type, "set input")] =
      std::move(v);
}

void StageHarness::clear_inputs() {
  std::fill(impl_->ctx->inputs_.begin(), impl_->ctx->inputs_.end(), nullptr);
}

void StageHarness::run() {
  auto& ctx = *impl_->ctx;
  for (std::size_t i = 0; i < ctx.inputs_.size(); ++i)
    if (impl_->type->contract.inputs[i].required && !ctx.inputs_[i])
      throw std::logic_error("StageHarness: required input '" +
                             impl_->type->contract.inputs[i].name + "' was not set");
  std::fill(ctx.outputs_.begin(), ctx.outputs_.end(), nullptr);
  ctx.ended_ = false;
  ctx.stamp_.reset();
  impl_->stage->process(ctx);
  ++ctx.frame_;
}

void StageHarness::finish() {
  impl_->finished = true;
  impl_->stage->finish(impl_->ctx->results_);
}

bool StageHarness::ended() const { return impl_->ctx->ended_; }

bool StageHarness::has_output(const std::string& port) const {
  const auto& outs = impl_->type->contract.outputs;
  for (std::size_t i = 0; i < outs.size(); ++i)
    if (outs[i].name == port) return impl_->ctx->outputs_[i] != nullptr;
  throw std::logic_error("stage type '" + impl_->type->contract.name + "' has no output '" +
                         port + "'");
}

std::shared_ptr<const void> StageHarness::raw_output(const std::string& port,
                                                     const char* type) const {
  auto& ctx = *impl_->ctx;
  const auto& v = ctx.outputs_[ctx.index(impl_->type->contract.outputs, port, type, "read output")];
  if (!v) throw std::logic_error("stage type '" + impl_->type->contract.name +
                                 "' produced nothing on output '" + port + "' this tick");
  return v;
}

void StageHarness::set_tick_stamp(std::optional<Stamp> stamp) {
  impl_->ctx->tick_stamp_ = stamp;
}
void StageHarness::request_stop() { impl_->ctx->stop_requested_ = true; }
std::optional<Stamp> StageHarness::stamp() const { return impl_->ctx->stamp_; }

Results& StageHarness::results() { return impl_->ctx->results_; }
std::int64_t StageHarness::frame() const { return impl_->ctx->frame_; }

fs::path shared_data(const std::string& sub) {
  fs::path root;
  if (const char* env = std::getenv("PLEXUS_SHARED_DATA")) root = env;
  else root = PLEXUS_DEFAULT_SHARED_DATA;
  fs::path p = (root / sub).lexically_normal();
  std::error_code ec;
  return fs::exists(p, ec) ? p : fs::path();
}

}  // namespace plexus::testing
