// The `plexus` subcommands: argument parsing, loading, and what each prints.
#include "commands.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "describe.hpp"
#include "plexus/atomic_file.hpp"
#include "plexus/executor.hpp"
#include "plexus/pipeline.hpp"
#include "plexus/run_report.hpp"

namespace plexus::cli {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  // The first Ctrl-C stops after the current frame; a second one ends the process at once.
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace

std::int64_t parse_count(const std::string& text, const std::string& option, std::int64_t min) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size() && v >= min) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(option + " must be an integer >= " + std::to_string(min) + ", not '" + text +
                   "'");
}

std::string pipeline_name(const PipelineConfig& config) {
  return config.name.empty() ? config.file.stem().string() : config.name;
}

std::optional<ValidatedPipeline> load_pipeline(const PluginRegistry& registry,
                                               const std::string& file,
                                               const std::vector<std::string>& sets,
                                               const std::optional<std::string>& out_dir) {
  Diagnostics d;
  PipelineConfig config = load_pipeline_config(file, d);
  for (const auto& s : sets) apply_override(config, s, d);
  const fs::path output_dir =
      fs::absolute(out_dir ? fs::path(*out_dir) : fs::path("out") / pipeline_name(config))
          .lexically_normal();
  ValidatedPipeline pipeline;
  // Validate even after reading errors, so that every problem is reported at once.
  pipeline = validate_pipeline(config, registry, {output_dir}, d);
  if (!d.ok()) {
    std::cerr << d.text();
    std::cerr << d.items().size() << (d.items().size() == 1 ? " error" : " errors") << " in "
              << file << "\n";
    return std::nullopt;
  }
  return pipeline;
}

namespace {

const char* kRunHelp =
    "usage: plexus run PIPELINE [--frames N] [--set STAGE.PARAM=VALUE]... [--threads N]\n"
    "                  [--out DIR] [--stats FILE.json] [--quiet]\n"
    "\n"
    "Runs PIPELINE frame by frame until its sources end (or N frames), then prints a table per\n"
    "stage (calls, median, p95, max ms) and the stages' published results.\n"
    "\n"
    "  --frames N       stop after N frames (default: the pipeline's `frames:`, else when\n"
    "                   the sources end)\n"
    "  --set S.P=V      override parameter P of stage S (V is YAML: 0.02, [0, 0, 1], true);\n"
    "                   checked like the file; paths resolve against the current directory.\n"
    "                   Also S.enabled=false, threads=N, frames=N, on_error=stop|skip_frame\n"
    "  --threads N      worker threads (default: the pipeline's `threads:`, else 1)\n"
    "  --out DIR        output folder (default out/<pipeline>/); receives the resolved\n"
    "                   pipeline (pipeline.resolved.yaml) and versions.json\n"
    "  --stats FILE     write timings and results as JSON\n"
    "  --quiet          no progress line and no table\n"
    "\n"
    "Ctrl-C stops after the current frame: sinks flush, stats are written, exit code 130.\n"
    "A second Ctrl-C ends the process at once.\n";

std::string versions_json(const PluginRegistry& registry, const ValidatedPipeline& pipeline) {
  nlohmann::json j;
  j["plexus"] = {{"version", project_version()}, {"abi", kAbiVersion}};
  j["pipeline"] = pipeline.config.file.string();
  j["plugins"] = nlohmann::json::array();
  for (const auto& p : registry.plugins())
    j["plugins"].push_back({{"name", p.name}, {"version", p.version}, {"file", p.file.string()}});
  j["stages"] = nlohmann::json::object();
  for (const auto& s : pipeline.stages)
    j["stages"][s.id] = {{"type", s.type->contract.name},
                         {"plugin", s.type->plugin ? s.type->plugin->name : "plexus"},
                         {"version", s.type->plugin ? s.type->plugin->version : project_version()}};
  return j.dump(2) + "\n";
}

}  // namespace

void write_file(const fs::path& path, const std::string& text) {
  write_file_atomically(path, text.data(), text.size(), "plexus");
}

PluginRegistry load_registry(const GlobalOptions& global) {
  return PluginRegistry::load(plugin_search_path(global.plugin_paths));
}

std::optional<RunReport> execute_pipeline(const PluginRegistry& registry,
                                          const ValidatedPipeline& pipeline,
                                          std::int64_t max_frames, bool quiet) {
  fs::create_directories(pipeline.output_dir);
  write_file(pipeline.output_dir / "pipeline.resolved.yaml", pipeline.resolved_yaml());
  write_file(pipeline.output_dir / "versions.json", versions_json(registry, pipeline));

  std::optional<Executor> executor;
  try {
    executor.emplace(pipeline, registry);
  } catch (const PipelineError& e) {
    std::cerr << e.what();
    return std::nullopt;
  }

  const bool progress = !quiet && isatty(STDERR_FILENO);
  const std::int64_t total = max_frames > 0 ? max_frames : pipeline.config.frames.value_or(0);
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  RunOptions options;
  options.max_frames = max_frames;
  options.stop_requested = &g_stop;
  options.on_error = [](const std::string& message) { std::cerr << "error: " << message << "\n"; };
  options.on_frame = [&](std::int64_t done) {
    if (!progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print < std::chrono::milliseconds(100)) return;
    last_print = now;
    const double seconds = std::chrono::duration<double>(now - start).count();
    std::fprintf(stderr, "\rframe %lld%s  %.1f fps   ", static_cast<long long>(done),
                 total > 0 ? ("/" + std::to_string(total)).c_str() : "",
                 seconds > 0 ? double(done) / seconds : 0.0);
    std::fflush(stderr);
  };
  g_stop.store(false);
  std::signal(SIGINT, on_sigint);
  RunReport report = executor->run(options);
  std::signal(SIGINT, SIG_DFL);
  executor.reset();  // stages are gone (files closed, devices released) before we report
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  if (report.interrupted)
    std::cerr << "stopped by Ctrl-C after " << report.frames << " frames\n";
  return report;
}

int run_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  Args args(raw, kRunHelp);
  if (args.wants_help()) {
    std::cout << kRunHelp;
    return 0;
  }
  const auto sets = args.values("--set");
  const auto frames = args.value("--frames");
  const auto threads = args.value("--threads");
  const auto out_dir = args.value("--out");
  const auto stats = args.value("--stats");
  const bool quiet = args.flag("--quiet");
  const std::string file = args.positionals(1, "PIPELINE")[0];
  const std::int64_t max_frames = frames ? parse_count(*frames, "--frames", 1) : -1;
  const int thread_count = threads ? int(parse_count(*threads, "--threads", 1)) : 0;

  const PluginRegistry registry = load_registry(global);
  auto pipeline = load_pipeline(registry, file, sets, out_dir);
  if (!pipeline) return 1;
  if (thread_count > 0) pipeline->threads = thread_count;
  const auto report = execute_pipeline(registry, *pipeline, max_frames, quiet);
  if (!report) return 1;
  if (stats) write_file(*stats, stats_json(*report));
  if (!quiet) {
    print_run_summary(std::cout, *report);
    std::cout << "\noutput: " << pipeline->output_dir.string() << "\n";
  }
  if (!report->failure.empty()) return 1;
  return report->interrupted ? kExitInterrupted : 0;
}

int validate_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  static const char* help =
      "usage: plexus validate PIPELINE [--set STAGE.PARAM=VALUE]...\n\n"
      "Checks PIPELINE against the stage contracts and reports every problem at once as\n"
      "FILE:LINE:COL: error: ... Exit 0 when valid, 1 when not.\n";
  Args args(raw, help);
  if (args.wants_help()) {
    std::cout << help;
    return 0;
  }
  const auto sets = args.values("--set");
  const std::string file = args.positionals(1, "PIPELINE")[0];
  const PluginRegistry registry = load_registry(global);
  auto pipeline = load_pipeline(registry, file, sets, std::nullopt);
  if (!pipeline) return 1;
  std::cout << file << ": valid, " << pipeline->stages.size() << " stages\n";
  return 0;
}

int plugins_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  static const char* help =
      "usage: plexus plugins [--json]\n\n"
      "Lists the plugin libraries found, their versions and stage types, and the libraries\n"
      "that failed to load (as warnings, with the loader's reason).\n";
  Args args(raw, help);
  if (args.wants_help()) {
    std::cout << help;
    return 0;
  }
  const bool json = args.flag("--json");
  args.positionals(0, "");
  const PluginRegistry registry = load_registry(global);
  if (json) {
    nlohmann::json j;
    j["search_path"] = nlohmann::json::array();
    for (const auto& p : registry.search_path()) j["search_path"].push_back(p.string());
    j["plugins"] = nlohmann::json::array();
    for (const auto& p : registry.plugins())
      j["plugins"].push_back({{"name", p.name}, {"version", p.version}, {"file", p.file.string()},
                              {"stages", p.stage_types}, {"port_types", p.port_types}});
    j["failures"] = nlohmann::json::array();
    for (const auto& f : registry.failures())
      j["failures"].push_back({{"file", f.file.string()}, {"reason", f.reason}});
    std::cout << j.dump(2) << "\n";
  } else {
    for (const auto& p : registry.plugins()) {
      std::cout << p.name << " " << p.version << "  (" << p.file.string() << ")\n";
      for (const auto& s : p.stage_types)
        std::cout << "  " << s << "  [" << to_string(registry.find(s)->contract.kind) << "]\n";
      for (const auto& t : p.port_types) std::cout << "  port type " << t << "\n";
    }
    std::cout << (registry.plugins().empty() ? "no plugins found; " : "") << "searched:\n";
    for (const auto& p : registry.search_path())
      std::cout << "  " << p.string() << (fs::is_directory(p) ? "" : "  (missing)") << "\n";
  }
  for (const auto& f : registry.failures()) std::cerr << "warning: " << f.str() << "\n";
  return 0;
}

int describe_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  static const char* help =
      "usage: plexus describe TYPE [--json | --markdown]\n"
      "       plexus describe --all [--json | --markdown]\n\n"
      "Shows a stage type's kind, doc, ports and parameters (type, default, unit, range).\n"
      "`--all --markdown` writes the stage reference (docs/stages.md).\n";
  Args args(raw, help);
  if (args.wants_help()) {
    std::cout << help;
    return 0;
  }
  const bool json = args.flag("--json");
  const bool markdown = args.flag("--markdown");
  const bool all = args.flag("--all");
  if (json && markdown) throw UsageError("--json and --markdown exclude each other");
  const auto names = args.positionals(all ? 0 : 1, "TYPE");
  const PluginRegistry registry = load_registry(global);
  if (all) {
    if (markdown) {
      std::cout << stages_markdown(registry);
    } else if (json) {
      std::cout << "[";
      bool first = true;
      for (const auto& n : registry.stage_types()) {
        std::cout << (first ? "" : ",") << contract_json_value(*registry.find(n));
        first = false;
      }
      std::cout << "]\n";
    } else {
      for (const auto& n : registry.stage_types())
        std::cout << describe_text(*registry.find(n)) << "\n";
    }
    return 0;
  }
  const RegisteredStage* stage = registry.find(names[0]);
  if (!stage) {
    std::cerr << "plexus describe: no plugin provides stage type '" << names[0] << "'"
              << did_you_mean(names[0], registry.stage_types()) << "\n";
    std::cerr << "  plugins are the libplexus_*.so libraries in the search path:\n";
    for (const auto& p : registry.search_path())
      std::cerr << "    " << p.string() << (fs::is_directory(p) ? "" : "  (missing)") << "\n";
    for (const auto& f : registry.failures())
      std::cerr << "  library that failed to load: " << f.str() << "\n";
    return 1;
  }
  std::cout << (json ? describe_json(*stage)
                     : markdown ? describe_markdown(*stage) : describe_text(*stage));
  return 0;
}

int graph_command(const GlobalOptions& global, const std::vector<std::string>& raw) {
  static const char* help =
      "usage: plexus graph PIPELINE [--set STAGE.PARAM=VALUE]...\n\n"
      "Prints the validated pipeline as a Graphviz DOT graph: one node per stage (id and type),\n"
      "one edge per connection labelled with the ports and their type; optional inputs are\n"
      "dotted, feedback edges (STAGE.PORT@previous: the previous tick's value) dashed.\n"
      "  plexus graph pipelines/lola.yaml | dot -Tpng -o lola.png\n";
  Args args(raw, help);
  if (args.wants_help()) {
    std::cout << help;
    return 0;
  }
  const auto sets = args.values("--set");
  const std::string file = args.positionals(1, "PIPELINE")[0];
  const PluginRegistry registry = load_registry(global);
  auto pipeline = load_pipeline(registry, file, sets, std::nullopt);
  if (!pipeline) return 1;
  auto quote = [](const std::string& s) {
    std::string out = "\"";
    for (char c : s) out += (c == '"' ? std::string("\\\"") : std::string(1, c));
    return out + "\"";
  };
  std::ostringstream dot;
  dot << "digraph " << quote(pipeline_name(pipeline->config)) << " {\n  rankdir=LR;\n"
      << "  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  for (const auto& s : pipeline->stages)
    dot << "  " << quote(s.id) << " [label=" << quote(s.id + "\n" + s.type->contract.name + " (" +
                                                          to_string(s.type->contract.kind) + ")")
        << "];\n";
  for (const auto& s : pipeline->stages)
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      if (!s.inputs[i]) continue;
      const auto& from = pipeline->stages[s.inputs[i]->stage];
      const auto& out = from.type->contract.outputs[s.inputs[i]->port];
      const auto& in = s.type->contract.inputs[i];
      // A feedback edge (the previous tick's value) is dashed and does not rank its ends;
      // an optional input within the tick is dotted.
      const bool feedback = s.inputs[i]->previous_tick;
      dot << "  " << quote(from.id) << " -> " << quote(s.id) << " [label="
          << quote(out.name + " → " + in.name + "\n" + out.type +
                   (feedback ? "\n(previous tick)" : ""))
          << (feedback ? ", style=dashed, constraint=false"
                       : in.required ? "" : ", style=dotted")
          << "];\n";
    }
  dot << "}\n";
  std::cout << dot.str();
  return 0;
}

}  // namespace plexus::cli
