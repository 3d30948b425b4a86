// The executor: ticks, dependency scheduling on a thread pool, timing, error policy.
#include "plexus/executor.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include "internal/thread_pool.hpp"

namespace plexus {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

class TickContext final : public StageContext {
 public:
  TickContext(const ValidatedStage& stage, Results& results,
              const std::optional<Stamp>& tick_stamp, const std::atomic<bool>* const& stop)
      : stage_(stage), results_(results), tick_stamp_(tick_stamp), stop_(stop),
        inputs_(stage.type->contract.inputs.size()),
        outputs_(stage.type->contract.outputs.size()),
        previous_(stage.type->contract.outputs.size()),
        feeds_back_(stage.type->contract.outputs.size(), false) {}

  std::int64_t frame() const override { return frame_; }
  const std::string& stage_id() const override { return stage_.id; }
  Results& results() override { return results_; }
  void end_of_stream() override {
    if (stage_.type->contract.kind != StageKind::source)
      throw PluginBug("stage '" + stage_.id + "' called end_of_stream() but is a " +
                             to_string(stage_.type->contract.kind) + ", not a source");
    ended_ = true;
  }
  std::optional<Stamp> tick_stamp() const override { return tick_stamp_; }
  bool stop_requested() const override { return stop_ && stop_->load(); }
  void set_stamp(Stamp stamp) override {
    if (stage_.type->contract.kind != StageKind::source)
      throw PluginBug("stage '" + stage_.id + "' called set_stamp() but is a " +
                      to_string(stage_.type->contract.kind) + ", not a source");
    stamp_ = stamp;
  }

  std::shared_ptr<const void> raw_input(const std::string& port,
                                        const char* type) const override {
    const auto& ports = stage_.type->contract.inputs;
    for (std::size_t i = 0; i < ports.size(); ++i) {
      if (ports[i].name != port) continue;
      if (ports[i].type != type)
        throw PluginBug("stage type '" + stage_.type->contract.name + "' read input '" +
                               port + "' as " + type + ", but its contract says " +
                               ports[i].type);
      return inputs_[i];
    }
    throw PluginBug("stage type '" + stage_.type->contract.name + "' read input '" + port +
                           "', which its contract does not declare");
  }

  void raw_output(const std::string& port, const char* type,
                  std::shared_ptr<const void> value) override {
    const auto& ports = stage_.type->contract.outputs;
    for (std::size_t i = 0; i < ports.size(); ++i) {
      if (ports[i].name != port) continue;
      if (ports[i].type != type)
        throw PluginBug("stage type '" + stage_.type->contract.name + "' wrote output '" +
                               port + "' as " + type + ", but its contract says " +
                               ports[i].type);
      if (!value)
        throw PluginBug("stage type '" + stage_.type->contract.name +
                               "' wrote a null value to output '" + port + "'");
      outputs_[i] = PluginRegistry::keep_library(*stage_.type, std::move(value));
      return;
    }
    throw PluginBug("stage type '" + stage_.type->contract.name + "' wrote output '" +
                           port + "', which its contract does not declare");
  }

  // Starts a tick: the last tick's outputs that feed a feedback edge become previous().
  void begin_tick(std::int64_t frame) {
    frame_ = frame;
    ended_ = false;
    stamp_.reset();
    for (std::size_t p = 0; p < outputs_.size(); ++p)
      if (feeds_back_[p]) previous_[p] = std::move(outputs_[p]);
    std::fill(outputs_.begin(), outputs_.end(), nullptr);
    std::fill(inputs_.begin(), inputs_.end(), nullptr);
  }
  // Drops every value it holds (the end of the run).
  void release() {
    begin_tick(0);
    std::fill(previous_.begin(), previous_.end(), nullptr);
  }
  void feeds_back(std::size_t port) {
    feeds_back_[port] = true;
  }
  const std::shared_ptr<const void>& previous(std::size_t port) const { return previous_[port]; }
  bool ended() const { return ended_; }
  const std::optional<Stamp>& stamp() const { return stamp_; }
  const std::shared_ptr<const void>& produced(std::size_t port) const { return outputs_[port]; }
  void set_input(std::size_t port, std::shared_ptr<const void> value) {
    inputs_[port] = std::move(value);
  }

 private:
  const ValidatedStage& stage_;
  Results& results_;
  const std::optional<Stamp>& tick_stamp_;  // the executor's, set by the clock each tick
  const std::atomic<bool>* const& stop_;     // the executor's, the run's stop_requested
  std::optional<Stamp> stamp_;
  std::vector<std::shared_ptr<const void>> inputs_;
  std::vector<std::shared_ptr<const void>> outputs_;
  std::vector<std::shared_ptr<const void>> previous_;  // the last tick's, where feeds_back_
  std::vector<bool> feeds_back_;                       // per output: read @previous
  std::int64_t frame_ = 0;
  bool ended_ = false;
};

enum class Outcome { ran, failed, skipped };

// One tick's bookkeeping, per stage: what happened, why it failed, how many inputs are still
// outstanding, and whether an upstream failure keeps it from running.
struct Tick {
  explicit Tick(std::size_t n) : outcome(n), message(n), pending(n), blocked(n) {}
  void begin(std::int64_t f) {
    frame = f;
    std::fill(outcome.begin(), outcome.end(), Outcome::skipped);
    std::fill(blocked.begin(), blocked.end(), false);
  }
  std::int64_t frame = 0;
  std::vector<Outcome> outcome;
  std::vector<std::string> message;
  std::vector<std::size_t> pending;
  std::vector<bool> blocked;
};

// Runs `tasks` on `pool` and waits for all of them.
void run_all(internal::ThreadPool& pool, const std::vector<std::function<void()>>& tasks) {
  std::mutex mutex;
  std::condition_variable done;
  std::size_t left = tasks.size();
  for (const auto& task : tasks)
    pool.submit([&, task] {
      task();
      std::lock_guard<std::mutex> lock(mutex);
      if (--left == 0) done.notify_one();
    });
  std::unique_lock<std::mutex> lock(mutex);
  done.wait(lock, [&] { return left == 0; });
}

}  // namespace

struct Executor::Impl {
  ValidatedPipeline pipeline;
  std::vector<std::shared_ptr<Stage>> instances;
  std::vector<StageReport> reports;
  std::vector<std::unique_ptr<TickContext>> contexts;
  std::vector<std::vector<std::size_t>> downstream;
  std::vector<std::size_t> upstream_count;
  std::vector<std::size_t> sources, others;
  std::optional<std::size_t> clock;     // the `clock:` source, run before the other sources
  std::optional<Stamp> tick_stamp;     // its stamp this tick, which every stage sees
  const std::atomic<bool>* stop_requested = nullptr;  // the running run's, for the stages
  // With a clock, a source other than it that ended its stream: empty from then on.
  std::vector<std::optional<std::int64_t>> ended_at;
  std::vector<bool> finished;

  std::string where(std::size_t i, std::int64_t frame) const {
    const auto& s = pipeline.stages[i];
    return "pipeline '" + pipeline.config.name + "', stage '" + s.id + "' (" +
           s.type->contract.name + "), frame " + std::to_string(frame);
  }

  std::string plugin_of(std::size_t i) const {
    const auto* plugin = pipeline.stages[i].type->plugin;
    return plugin ? "plugin " + plugin->name + " " + plugin->version + " (" +
                        plugin->file.string() + ")"
                  : std::string("a stage type built into plexus");
  }

  // Runs stage i for this tick; returns what happened and, on failure, the message.
  Outcome run_stage(std::size_t i, std::int64_t frame, std::string& message) {
    const ValidatedStage& s = pipeline.stages[i];
    TickContext& ctx = *contexts[i];
    for (std::size_t p = 0; p < s.inputs.size(); ++p) {
      if (!s.inputs[p]) continue;
      const Connection& c = *s.inputs[p];
      if (c.previous_tick) {  // optional by validation: empty on the first tick
        ctx.set_input(p, contexts[c.stage]->previous(c.port));
        continue;
      }
      const auto& value = contexts[c.stage]->produced(c.port);
      if (!value && s.type->contract.inputs[p].required) {
        const auto& from = pipeline.stages[c.stage];
        message = where(i, frame) + ": required input '" + s.type->contract.inputs[p].name +
                  "' is empty: stage '" + from.id + "' produced no '" +
                  from.type->contract.outputs[c.port].name + "' on this frame" +
                  (ended_at[c.stage] ? " (its stream ended at frame " +
                                           std::to_string(*ended_at[c.stage]) + ")"
                                     : std::string());
        return Outcome::failed;
      }
      ctx.set_input(p, value);
    }
    const auto start = Clock::now();
    Outcome outcome = Outcome::ran;
    try {
      instances[i]->process(ctx);
    } catch (const PluginBug& e) {
      message = where(i, frame) + ": plugin bug in " + plugin_of(i) + ": " + e.what();
      outcome = Outcome::failed;
    } catch (const std::exception& e) {
      message = where(i, frame) + ": " + e.what();
      outcome = Outcome::failed;
    }
    reports[i].ms.add(ms_since(start));
    return outcome;
  }

  // Tick phase 1: the clock source first, when the pipeline names one (its stamp is the
  // tick's), then the other sources side by side. Returns whether the run ends: without a
  // clock when any source ended its stream, with one when the clock did (the frame does not
  // exist); another source that ends is empty from then on, and counts the ticks it missed.
  bool run_sources(Tick& tick, internal::ThreadPool* pool) {
    auto run_one = [&](std::size_t i) {
      if (ended_at[i]) {
        tick.outcome[i] = Outcome::ran;  // ran dry: its outputs stay empty
        reports[i].results.count("ticks_after_end");
        return;
      }
      tick.outcome[i] = run_stage(i, tick.frame, tick.message[i]);
    };
    std::vector<std::size_t> rest = sources;
    tick_stamp.reset();
    if (clock) {
      run_one(*clock);
      if (contexts[*clock]->ended()) return true;
      rest.erase(std::find(rest.begin(), rest.end(), *clock));
      if (tick.outcome[*clock] == Outcome::ran) {
        tick_stamp = contexts[*clock]->stamp();
        if (!tick_stamp) {
          tick.outcome[*clock] = Outcome::failed;
          tick.message[*clock] = where(*clock, tick.frame) + ": plugin bug in " +
                                 plugin_of(*clock) + ": it is the pipeline's clock but set " +
                                 "no stamp (StageContext::set_stamp) on this frame";
        }
      }
      if (tick.outcome[*clock] != Outcome::ran) return false;  // the others skip: no stamp
    }
    if (pool && rest.size() > 1) {
      std::vector<std::function<void()>> tasks;
      for (auto i : rest) tasks.push_back([&, i] { run_one(i); });
      run_all(*pool, tasks);
    } else {
      for (auto i : rest) run_one(i);
    }
    bool ended = false;
    for (auto i : sources) {
      if (!contexts[i]->ended()) continue;
      if (!clock) {
        ended = true;
        continue;
      }
      ended_at[i] = tick.frame;
      reports[i].results.set("stream_ended_at_frame", static_cast<double>(tick.frame));
      reports[i].results.count("ticks_after_end");
    }
    return ended;
  }

  // Tick phase 2: every other stage once its inputs are ready (in topological order on one
  // thread, as they become ready on a pool); the stages downstream of a failure skip.
  void run_others(Tick& tick, internal::ThreadPool* pool) {
    for (std::size_t i = 0; i < tick.pending.size(); ++i) tick.pending[i] = upstream_count[i];
    for (auto i : sources) {
      for (auto d : downstream[i]) {
        if (tick.outcome[i] != Outcome::ran) tick.blocked[d] = true;
        --tick.pending[d];  // the sources are done
      }
    }
    if (!pool) {
      for (auto i : others) {
        if (!tick.blocked[i]) tick.outcome[i] = run_stage(i, tick.frame, tick.message[i]);
        if (tick.outcome[i] != Outcome::ran)
          for (auto d : downstream[i]) tick.blocked[d] = true;
      }
      return;
    }
    std::mutex mutex;
    std::condition_variable done;
    std::size_t left = others.size();
    std::function<void(std::size_t)> complete;
    // Both called with `mutex` held.
    std::function<void(std::size_t)> launch = [&](std::size_t i) {
      if (tick.blocked[i]) {
        complete(i);
        return;
      }
      pool->submit([&, i] {
        const Outcome o = run_stage(i, tick.frame, tick.message[i]);
        std::lock_guard<std::mutex> lock(mutex);
        tick.outcome[i] = o;
        complete(i);
      });
    };
    complete = [&](std::size_t i) {
      for (auto d : downstream[i]) {
        if (tick.outcome[i] != Outcome::ran) tick.blocked[d] = true;
        if (--tick.pending[d] == 0) launch(d);
      }
      if (--left == 0) done.notify_one();
    };
    std::unique_lock<std::mutex> lock(mutex);
    if (left == 0) return;
    for (auto i : others)
      if (tick.pending[i] == 0) launch(i);
    done.wait(lock, [&] { return left == 0; });
  }

  // Tick phase 3: errors and skips into the reports. Returns whether a stage failed.
  bool record_outcomes(const Tick& tick, RunReport& report, const RunOptions& options) {
    bool failed = false;
    for (std::size_t i = 0; i < tick.outcome.size(); ++i) {
      if (tick.outcome[i] == Outcome::failed) {
        failed = true;
        ++reports[i].errors;
        if (options.on_error) options.on_error(tick.message[i]);
        if (report.failure.empty() && pipeline.config.on_error == OnError::stop)
          report.failure = tick.message[i];
      } else if (tick.outcome[i] == Outcome::skipped) {
        ++reports[i].skipped;
      }
    }
    return failed;
  }

  void finish_all(RunReport& report, const RunOptions& options) {
    for (std::size_t i = 0; i < instances.size(); ++i) {
      if (finished[i]) continue;
      finished[i] = true;
      try {
        instances[i]->finish(reports[i].results);
      } catch (const std::exception& e) {
        const std::string message = "pipeline '" + pipeline.config.name + "', stage '" +
                                    pipeline.stages[i].id + "' (" +
                                    pipeline.stages[i].type->contract.name +
                                    "), at the end of the run: " + e.what();
        if (options.on_error) options.on_error(message);
        if (report.failure.empty()) report.failure = message;
      }
    }
  }
};

Executor::Executor(const ValidatedPipeline& pipeline, const PluginRegistry& registry)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.pipeline = pipeline;
  const std::size_t n = m.pipeline.stages.size();
  m.reports.resize(n);
  m.downstream.resize(n);
  m.upstream_count.assign(n, 0);
  m.finished.assign(n, true);
  Diagnostics d;
  for (std::size_t i = 0; i < n; ++i) {
    const ValidatedStage& s = m.pipeline.stages[i];
    const StageConfig& config = m.pipeline.config.stages[s.config_index];
    m.reports[i].id = s.id;
    m.reports[i].type = s.type->contract.name;
    std::set<std::size_t> ups;
    for (const auto& c : s.inputs)
      if (c && !c->previous_tick) ups.insert(c->stage);
    for (auto u : ups) m.downstream[u].push_back(i);
    m.upstream_count[i] = ups.size();
    (s.type->contract.kind == StageKind::source ? m.sources : m.others).push_back(i);
    if (m.pipeline.config.clock == s.id) m.clock = i;

    const std::string who = "stage '" + s.id + "' (" + s.type->contract.name + ")";
    try {
      m.instances.push_back(registry.create(*s.type));
      m.instances.back()->configure(s.params);
      m.finished[i] = false;
    } catch (const ParamValueError& e) {
      d.error(e.where(), who + ": parameter '" + e.param() + "': " + e.what());
    } catch (const ParamError& e) {
      auto it = config.params.find(e.param());
      d.error(it != config.params.end() ? it->second.value.where : config.where,
              who + ": parameter '" + e.param() + "': " + e.what());
    } catch (const PluginBug& e) {
      // No line of the pipeline file is at fault: point at the library.
      d.error({s.type->plugin ? s.type->plugin->file.string() : "plexus"},
              who + ": plugin bug in " + m.plugin_of(i) + ": " + e.what());
    } catch (const std::exception& e) {
      d.error(config.where, who + ": " + e.what());
    }
    if (m.instances.size() == i) m.instances.push_back(nullptr);
    m.contexts.push_back(std::make_unique<TickContext>(s, m.reports[i].results, m.tick_stamp,
                                                              m.stop_requested));
  }
  m.ended_at.assign(n, std::nullopt);
  for (const auto& s : m.pipeline.stages)
    for (const auto& c : s.inputs)
      if (c && c->previous_tick) m.contexts[c->stage]->feeds_back(c->port);
  if (!d.ok()) {
    // Close what was opened before reporting.
    RunReport ignored;
    RunOptions quiet;
    for (std::size_t i = 0; i < n; ++i)
      if (!m.instances[i]) m.finished[i] = true;
    m.finish_all(ignored, quiet);
    throw PipelineError(d);
  }
}

Executor::~Executor() = default;

std::shared_ptr<const void> Executor::raw_output(const std::string& stage, const std::string& port,
                                                 const char* type) const {
  const auto index = impl_->pipeline.index_of(stage);
  if (!index) throw std::invalid_argument("the pipeline has no (enabled) stage '" + stage + "'");
  const auto& outputs = impl_->pipeline.stages[*index].type->contract.outputs;
  for (std::size_t p = 0; p < outputs.size(); ++p) {
    if (outputs[p].name != port) continue;
    if (outputs[p].type != type)
      throw std::logic_error("output '" + stage + "." + port + "' is " + outputs[p].type +
                             ", not " + type);
    return impl_->contexts[*index]->produced(p);
  }
  throw std::invalid_argument("stage '" + stage + "' has no output '" + port + "'");
}

RunReport Executor::run(const RunOptions& options) {
  Impl& m = *impl_;
  RunReport report;
  report.pipeline = m.pipeline.config.name;
  const int threads = options.threads > 0 ? options.threads : m.pipeline.threads;
  std::optional<internal::ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  Tick tick(m.pipeline.stages.size());
  m.stop_requested = options.stop_requested;

  const std::int64_t max_frames =
      options.max_frames >= 0 ? options.max_frames : m.pipeline.config.frames.value_or(-1);
  for (std::int64_t frame = 0; max_frames < 0 || frame < max_frames; ++frame) {
    if (options.stop_requested && options.stop_requested->load()) {
      report.interrupted = true;
      break;
    }
    const auto tick_start = Clock::now();
    tick.begin(frame);
    for (auto& c : m.contexts) c->begin_tick(frame);
    if (m.run_sources(tick, pool ? &*pool : nullptr)) {
      // A source that ended its stream because the stop came while it waited: interrupted.
      if (options.stop_requested && options.stop_requested->load())
        report.interrupted = true;
      else
        report.end_of_stream = true;
      break;
    }
    const auto processing_start = Clock::now();
    m.run_others(tick, pool ? &*pool : nullptr);
    const bool failed = m.record_outcomes(tick, report, options);
    if (failed && m.pipeline.config.on_error == OnError::stop) break;
    if (failed) ++report.skipped_frames;
    ++report.frames;
    report.processing_ms.add(ms_since(processing_start));
    report.frame_ms.add(ms_since(tick_start));
    if (options.on_frame) options.on_frame(report.frames);
  }
  if (report.failure.empty() && report.frames > 0 && report.skipped_frames == report.frames) {
    // on_error: skip_frame goes on past failures, but a run in which nothing got through
    // has produced nothing: it failed.
    report.failure = "pipeline '" + m.pipeline.config.name + "': every one of its " +
                     std::to_string(report.frames) +
                     " frames failed (on_error: skip_frame skipped them all)";
    if (options.on_error) options.on_error(report.failure);
  }
  // Values of the last tick are released before the stages finish.
  for (auto& c : m.contexts) c->release();
  m.finish_all(report, options);
  m.stop_requested = nullptr;
  report.stages = m.reports;
  return report;
}

}  // namespace plexus
