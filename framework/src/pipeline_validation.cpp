// Validation of a pipeline against the stage contracts: every problem, located, at once.
//
// validate_pipeline() runs in named phases (docs/architecture.md §4), each adding what it
// finds to the same Diagnostics: stage types and parameters (with each contract's checks),
// connections (ports, types, outputs that the upstream's parameters switch off), topological
// order (or the cycle), and port properties (an organized cloud, a frame) followed from the
// sources down. Only a pipeline without problems is assembled.
#include "plexus/pipeline.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace plexus {

namespace fs = std::filesystem;

std::optional<std::size_t> ValidatedPipeline::index_of(const std::string& stage_id) const {
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (stages[i].id == stage_id) return i;
  return std::nullopt;
}

namespace {

std::string yaml_of(const ParamValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) {
    RawValue r;
    r.kind = RawValue::Kind::scalar;
    r.scalar = *s;
    r.quoted = true;
    return r.yaml();
  }
  return format_value(v);
}

std::optional<double> parse_double(const RawValue& v) {
  if (v.kind != RawValue::Kind::scalar || v.quoted || v.scalar.empty()) return std::nullopt;
  const char* begin = v.scalar.c_str();
  char* end = nullptr;
  const double d = std::strtod(begin, &end);
  if (end != begin + v.scalar.size() || !std::isfinite(d)) return std::nullopt;
  return d;
}

std::optional<std::int64_t> parse_int(const RawValue& v) {
  if (v.kind != RawValue::Kind::scalar || v.quoted || v.scalar.empty()) return std::nullopt;
  std::int64_t out = 0;
  const char* begin = v.scalar.data();
  const char* end = begin + v.scalar.size();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, out);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return out;
}

std::optional<bool> parse_bool(const RawValue& v) {
  if (v.kind != RawValue::Kind::scalar || v.quoted) return std::nullopt;
  static const std::set<std::string> yes = {"true", "True", "TRUE", "yes", "on"};
  static const std::set<std::string> no = {"false", "False", "FALSE", "no", "off"};
  if (yes.count(v.scalar)) return true;
  if (no.count(v.scalar)) return false;
  return std::nullopt;
}

// What is at an input path, or why it will not do. FIFOs, devices and sockets are refused:
// reading one blocks at open or never ends (/dev/zero).
std::optional<std::string> input_path_problem(const fs::path& p, PathKind kind) {
  struct stat st {};
  const bool exists = ::stat(p.c_str(), &st) == 0;
  auto special = [&]() -> const char* {
    if (S_ISFIFO(st.st_mode)) return "a FIFO";
    if (S_ISCHR(st.st_mode)) return "a character device";
    if (S_ISBLK(st.st_mode)) return "a block device";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return nullptr;
  };
  if (exists && special())
    return "'" + p.string() + "' is " + special() + ", not a regular file";
  switch (kind) {
    case PathKind::file:
      if (!exists) return "no such file '" + p.string() + "'";
      if (S_ISDIR(st.st_mode)) return "'" + p.string() + "' is a folder; a file is expected";
      return std::nullopt;
    case PathKind::folder:
      if (!exists) return "no such folder '" + p.string() + "'";
      if (!S_ISDIR(st.st_mode)) return "'" + p.string() + "' is a file; a folder is expected";
      return std::nullopt;
    case PathKind::glob: {
      if (exists) return std::nullopt;
      struct stat parent {};
      const fs::path folder = p.parent_path();
      if (::stat(folder.c_str(), &parent) != 0 || !S_ISDIR(parent.st_mode))
        return "no such folder '" + folder.string() + "' (of '" + p.string() + "')";
      return std::nullopt;
    }
  }
  return std::nullopt;
}

bool inside(const fs::path& path, const fs::path& folder) {
  const fs::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

struct ParamChecker {
  const std::string& who;
  const fs::path& output_dir;
  Diagnostics& d;

  bool in_range(const ParamSpec& spec, double x, const RawValue& at, const std::string& text) {
    if ((spec.min && x < *spec.min) || (spec.max && x > *spec.max)) {
      d.error(at.where, who + ": parameter '" + spec.name + "' = " + text +
                            " is out of range " + format_range(spec));
      return false;
    }
    return true;
  }

  void wrong_type(const ParamSpec& spec, const RawValue& v, const std::string& expected) {
    d.error(v.where, who + ": parameter '" + spec.name + "' must be " + expected + ", not " +
                         v.describe());
  }

  std::optional<ParamValue> path(const ParamSpec& spec, const ParamSetting& setting) {
    const RawValue& v = setting.value;
    if (v.kind != RawValue::Kind::scalar || v.scalar.empty()) {
      wrong_type(spec, v, "a path");
      return std::nullopt;
    }
    const fs::path written(v.scalar);
    const bool into_output = spec.path_role == PathRole::output && !setting.from_command_line;
    const fs::path p =
        (written.is_relative() ? (into_output ? output_dir : setting.base_dir) / written : written)
            .lexically_normal();
    if (into_output && written.is_relative() && !inside(p, output_dir)) {
      d.error(v.where, who + ": parameter '" + spec.name + "' = '" + v.scalar +
                           "' leaves the output folder " + output_dir.string() +
                           ": a relative output path stays inside it; write elsewhere with an "
                           "absolute path");
      return std::nullopt;
    }
    if (spec.path_role == PathRole::input) {
      if (auto problem = input_path_problem(p, spec.path_kind)) {
        d.error(v.where, who + ": parameter '" + spec.name + "': " + *problem);
        return std::nullopt;
      }
    }
    return p.string();
  }

  std::optional<ParamValue> convert(const ParamSpec& spec, const ParamSetting& setting) {
    const RawValue& v = setting.value;
    const std::string unit = spec.unit_symbol.empty() ? "" : " (" + spec.unit_symbol + ")";
    switch (spec.type) {
      case ParamType::boolean: {
        if (auto b = parse_bool(v)) return *b;
        wrong_type(spec, v, "true or false");
        return std::nullopt;
      }
      case ParamType::integer: {
        auto i = parse_int(v);
        if (!i) {
          wrong_type(spec, v, "an integer" + unit);
          return std::nullopt;
        }
        if (!in_range(spec, double(*i), v, v.scalar)) return std::nullopt;
        return *i;
      }
      case ParamType::real: {
        auto x = parse_double(v);
        if (!x) {
          wrong_type(spec, v, "a number" + unit);
          return std::nullopt;
        }
        if (!in_range(spec, *x, v, v.scalar)) return std::nullopt;
        return *x;
      }
      case ParamType::string: {
        if (v.kind != RawValue::Kind::scalar) {
          wrong_type(spec, v, "a string");
          return std::nullopt;
        }
        return v.scalar;
      }
      case ParamType::path:
        return path(spec, setting);
      case ParamType::choice: {
        if (v.kind == RawValue::Kind::scalar &&
            std::find(spec.choices.begin(), spec.choices.end(), v.scalar) != spec.choices.end())
          return v.scalar;
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        d.error(v.where, who + ": parameter '" + spec.name + "' must be one of " + list +
                             ", not " + v.describe() +
                             (v.kind == RawValue::Kind::scalar ? did_you_mean(v.scalar, spec.choices)
                                                                : ""));
        return std::nullopt;
      }
      case ParamType::numbers: {
        std::vector<double> out;
        if (v.kind != RawValue::Kind::sequence) {
          wrong_type(spec, v, "a list of numbers like [0, 0, 1]");
          return std::nullopt;
        }
        bool good = true;
        for (const auto& item : v.items) {
          auto x = parse_double(item);
          if (!x) {
            d.error(item.where, who + ": parameter '" + spec.name +
                                    "': list elements must be numbers, not " + item.describe());
            good = false;
            continue;
          }
          good = in_range(spec, *x, item, item.scalar) && good;
          out.push_back(*x);
        }
        if (good && spec.list_size && out.size() != *spec.list_size) {
          d.error(v.where, who + ": parameter '" + spec.name + "' must have " +
                               std::to_string(*spec.list_size) + " elements, not " +
                               std::to_string(out.size()));
          good = false;
        }
        if (!good) return std::nullopt;
        return out;
      }
      case ParamType::yaml:
        return std::make_shared<const RawValue>(v);
    }
    return std::nullopt;
  }
};

std::string list_of(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void report_unknown_params(const StageContract& contract,
                           const std::map<std::string, ParamSetting>& settings,
                           const std::string& who, Diagnostics& d) {
  std::vector<std::string> names;
  for (const auto& spec : contract.params) names.push_back(spec.name);
  for (const auto& [name, setting] : settings) {
    if (contract.find_param(name)) continue;
    std::string hint = did_you_mean(name, names);
    if (hint.empty())
      hint = names.empty() ? "; this stage type has no parameters"
                           : "; its parameters are " + list_of(names);
    d.error(setting.key_where, who + ": unknown parameter '" + name + "'" + hint);
  }
}

// The contract's checks of the parameters taken together, each problem at the value of the
// parameter it names (or the stage, when that one was left at its default).
void run_param_checks(const StageContract& contract, const Params& params,
                      const std::map<std::string, ParamSetting>& settings,
                      const std::string& who, const SourceLocation& stage_where,
                      Diagnostics& d) {
  ParamProblems problems;
  for (const auto& check : contract.checks) {
    // A check reports through `problems`; anything it throws is the plugin's bug, reported
    // at the stage so the other problems of the pipeline still are.
    try {
      check(params, problems);
    } catch (const std::exception& e) {
      d.error(stage_where, who + ": plugin bug: a parameter check of stage type '" +
                               contract.name + "' threw instead of reporting: " + e.what());
    }
  }
  for (const auto& p : problems.items()) {
    if (p.where) {
      d.error(*p.where, who + ": parameter '" + p.param + "': " + p.message);
      continue;
    }
    auto it = settings.find(p.param);
    const bool set = it != settings.end();
    std::string value;
    if (params.has(p.param))
      value = " = " + format_value(params.values().at(p.param)) + (set ? "" : " (its default)");
    else
      value = " (not set)";
    d.error(set ? it->second.value.where : stage_where,
            who + ": parameter '" + p.param + "'" + value + ": " + p.message);
  }
}

}  // namespace

Params validate_params(const StageContract& contract,
                       const std::map<std::string, ParamSetting>& settings,
                       const fs::path& output_dir, const std::string& who,
                       const SourceLocation& stage_where, Diagnostics& diagnostics) {
  const std::size_t errors_before = diagnostics.items().size();
  report_unknown_params(contract, settings, who, diagnostics);
  ParamChecker checker{who, output_dir, diagnostics};
  std::map<std::string, ParamValue> values;
  std::map<std::string, ParamType> declared;
  for (const auto& spec : contract.params) {
    declared[spec.name] = spec.type;
    auto it = settings.find(spec.name);
    if (it != settings.end()) {
      if (auto v = checker.convert(spec, it->second)) values[spec.name] = *v;
      continue;
    }
    if (spec.default_value) {
      ParamValue v = *spec.default_value;
      if (spec.type == ParamType::path && spec.path_role == PathRole::output)
        v = (output_dir / std::get<std::string>(v)).lexically_normal().string();
      values[spec.name] = v;
    } else if (spec.is_required) {
      diagnostics.error(stage_where, who + ": required parameter '" + spec.name + "' (" +
                                         to_string(spec.type) + ") is not set");
    }
  }
  Params params(contract.name, std::move(values), std::move(declared));
  // Checks read the values as declared: run them only on a complete, well-typed set.
  if (diagnostics.items().size() == errors_before)
    run_param_checks(contract, params, settings, who, stage_where, diagnostics);
  return params;
}

namespace {

std::string who_of(const StageConfig& s) { return "stage '" + s.id + "' (" + s.use + ")"; }

bool condition_holds(const std::vector<ParamCondition>& when, const Params& params) {
  if (when.empty()) return true;
  for (const auto& c : when) {
    if (!params.has(c.param)) continue;
    if (!c.equals || format_value(params.values().at(c.param)) == *c.equals) return true;
  }
  return false;
}

// A property's value where it is known before running, and the stage that decided it.
struct KnownProperty {
  std::string value;
  std::size_t decided_by = 0;  // node index
};
using PortProperties = std::map<std::string, KnownProperty>;

class PipelineValidator {
 public:
  PipelineValidator(const PipelineConfig& config, const PluginRegistry& registry,
                    const ValidateOptions& options, Diagnostics& d)
      : config_(config), registry_(registry), options_(options), d_(d) {}

  ValidatedPipeline run() {
    resolve_stage_types();
    check_clock();
    connect_inputs();
    const bool ordered = order_stages();
    if (ordered) follow_port_properties();
    return assemble();
  }

 private:
  struct Node {
    std::size_t config_index = 0;
    const RegisteredStage* type = nullptr;
    Params params;
    bool params_valid = true;
    std::vector<std::optional<Connection>> inputs;  // per contract input
    std::vector<SourceLocation> input_where;        // per contract input: the written value
    std::set<std::size_t> upstream;
  };

  const StageConfig& config_of(std::size_t n) const {
    return config_.stages[nodes_[n].config_index];
  }
  const StageContract& contract_of(std::size_t n) const { return nodes_[n].type->contract; }

  std::string unknown_type_hint(const std::string& use) const {
    std::string hint = did_you_mean(use, registry_.stage_types());
    std::string path;
    for (const auto& p : registry_.search_path())
      path += (path.empty() ? "" : ", ") + p.string() +
              (fs::is_directory(p) ? "" : " (missing)");
    hint += "; plugins are the libplexus_*.so libraries in the search path: " +
            (path.empty() ? std::string("(empty)") : path) +
            " (--plugin-path, then PLEXUS_PLUGIN_PATH, then <exe>/../lib/plexus/plugins)";
    if (!registry_.failures().empty()) {
      hint += "; libraries that failed to load:";
      for (const auto& f : registry_.failures()) hint += " [" + f.str() + "]";
    }
    return hint;
  }

  // Phase 1: every enabled stage's type, and its parameters against the type's contract.
  void resolve_stage_types() {
    for (std::size_t ci = 0; ci < config_.stages.size(); ++ci) {
      const StageConfig& s = config_.stages[ci];
      if (!s.enabled) continue;
      if (s.use.empty()) continue;  // no or an empty `use:`: reported where it was read
      const RegisteredStage* type = registry_.find(s.use);
      if (!type) {
        d_.error(s.use_where, "stage '" + s.id + "': unknown stage type '" + s.use + "'" +
                                  unknown_type_hint(s.use));
        continue;
      }
      Node node;
      node.config_index = ci;
      node.type = type;
      const std::size_t errors_before = d_.items().size();
      node.params = validate_params(type->contract, s.params, options_.output_dir, who_of(s),
                                    s.where, d_);
      node.params_valid = d_.items().size() == errors_before;
      node.inputs.resize(type->contract.inputs.size());
      node.input_where.resize(type->contract.inputs.size());
      node_of_[s.id] = nodes_.size();
      nodes_.push_back(std::move(node));
    }
    if (nodes_.empty() && d_.ok())
      d_.error({config_.file.string()}, "the pipeline has no enabled stages");
  }

  // Phase 1b: `clock:` names an enabled source stage.
  void check_clock() {
    if (config_.clock.empty()) return;
    std::vector<std::string> sources;
    for (std::size_t n = 0; n < nodes_.size(); ++n)
      if (contract_of(n).kind == StageKind::source) sources.push_back(config_of(n).id);
    std::string listed;
    for (const auto& id : sources) listed += (listed.empty() ? "" : ", ") + id;
    const std::string choices =
        sources.empty() ? "; the pipeline has no source" : "; its sources are " + listed;
    const StageConfig* stage = config_.find_stage(config_.clock);
    if (!stage) {
      d_.error(config_.clock_where, "'clock' names stage '" + config_.clock +
                                        "', which the pipeline does not have" +
                                        did_you_mean(config_.clock, sources) + choices);
      return;
    }
    if (!stage->enabled) {
      d_.error(config_.clock_where,
               "'clock' names stage '" + config_.clock + "', which is disabled" + choices);
      return;
    }
    auto it = node_of_.find(config_.clock);
    if (it == node_of_.end()) return;  // its type is unknown: reported already
    if (contract_of(it->second).kind != StageKind::source)
      d_.error(config_.clock_where, "'clock' names " + who_of(*stage) + ", a " +
                                        to_string(contract_of(it->second).kind) +
                                        "; the clock is a source whose frames stamp the ticks" +
                                        choices);
  }

  // Phase 2: each written input to an output of the right type that these parameters produce.
  void connect_inputs() {
    std::vector<std::string> all_ids;
    for (const auto& s : config_.stages) all_ids.push_back(s.id);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const StageConfig& s = config_of(n);
      const StageContract& contract = contract_of(n);
      std::vector<std::string> port_names;
      for (const auto& p : contract.inputs) port_names.push_back(p.name);
      for (const auto& [port, in] : s.inputs) {
        const PortSpec* spec = contract.find_input(port);
        if (!spec) {
          d_.error(in.key_where, who_of(s) + ": unknown input port '" + port + "'" +
                                     did_you_mean(port, port_names) +
                                     (port_names.empty() ? "; this stage type has no inputs"
                                                         : "; its inputs are " +
                                                               list_of(port_names)));
          continue;
        }
        auto c = connect(s, port, *spec, in, all_ids);
        if (!c) continue;
        const std::string written = in.stage + "." + in.port;
        if (c->previous_tick && spec->required) {
          d_.error(in.where, who_of(s) + ": input '" + port + "' reads '" + written + "@" +
                                 kPreviousTick + "', the previous tick's, which is empty on "
                                 "the first tick, but '" + port + "' is a required input; a "
                                 "feedback edge feeds an optional input");
          continue;
        }
        if (!c->previous_tick && contract.kind == StageKind::source) {
          d_.error(in.where, who_of(s) + ": input '" + port + "' reads '" + written +
                                 "' within the tick, but the sources run first in a tick; a "
                                 "source reads another stage's output from the previous tick: "
                                 "write '" + written + "@" + kPreviousTick + "'");
          continue;
        }
        const std::size_t i = std::size_t(spec - contract.inputs.data());
        nodes_[n].inputs[i] = c;
        nodes_[n].input_where[i] = in.where;
        if (!c->previous_tick) nodes_[n].upstream.insert(c->stage);
      }
      for (std::size_t i = 0; i < contract.inputs.size(); ++i) {
        const PortSpec& p = contract.inputs[i];
        if (p.required && !nodes_[n].inputs[i] && !s.inputs.count(p.name))
          d_.error(s.inputs.empty() ? s.where : s.inputs_where,
                   who_of(s) + ": required input '" + p.name + "' (" + p.type +
                       ") is not connected");
      }
    }
  }

  std::optional<Connection> connect(const StageConfig& s, const std::string& port,
                                    const PortSpec& spec, const InputSetting& in,
                                    const std::vector<std::string>& all_ids) {
    const StageConfig* from = config_.find_stage(in.stage);
    if (!from) {
      d_.error(in.where, who_of(s) + ": input '" + port + "' comes from stage '" + in.stage +
                             "', which the pipeline does not have" +
                             did_you_mean(in.stage, all_ids));
      return std::nullopt;
    }
    if (!from->enabled) {
      d_.error(in.where, who_of(s) + ": input '" + port + "' comes from stage '" + in.stage +
                             "', which is disabled (enabled: false)");
      return std::nullopt;
    }
    auto from_node = node_of_.find(in.stage);
    if (from_node == node_of_.end()) return std::nullopt;  // its type is unknown: reported
    const Node& upstream = nodes_[from_node->second];
    const StageContract& from_contract = upstream.type->contract;
    const PortSpec* produced = from_contract.find_output(in.port);
    if (!produced) {
      std::vector<std::string> outs;
      std::string list;
      for (const auto& o : from_contract.outputs) {
        outs.push_back(o.name);
        list += (list.empty() ? "" : ", ") + o.name + " (" + o.type + ")";
      }
      d_.error(in.where, who_of(s) + ": input '" + port + "': stage '" + in.stage + "' (" +
                             from->use + ") has no output '" + in.port + "'" +
                             did_you_mean(in.port, outs) + "; its outputs: " +
                             (list.empty() ? "none" : list));
      return std::nullopt;
    }
    if (produced->type != spec.type) {
      d_.error(in.where, who_of(s) + ": input '" + port + "' expects " + spec.type + ", but '" +
                             in.stage + "." + in.port + "' is " + produced->type);
      return std::nullopt;
    }
    if (upstream.params_valid && !condition_holds(produced->only_when, upstream.params)) {
      d_.error(in.where, who_of(s) + ": input '" + port + "' reads '" + in.stage + "." +
                             in.port + "', which stage '" + in.stage + "' (" + from->use +
                             ") does not produce with its parameters: it has '" + in.port +
                             "' " + condition_text(produced->only_when));
      return std::nullopt;
    }
    return Connection{from_node->second, std::size_t(produced - from_contract.outputs.data()),
                      in.previous_tick};
  }

  // Phase 3: topological order (Kahn; ties in the order written), or the cycle that stops it.
  bool order_stages() {
    std::vector<std::size_t> pending(nodes_.size());
    std::vector<std::vector<std::size_t>> downstream(nodes_.size());
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      pending[n] = nodes_[n].upstream.size();
      for (auto u : nodes_[n].upstream) downstream[u].push_back(n);
    }
    std::vector<bool> placed(nodes_.size(), false);
    while (order_.size() < nodes_.size()) {
      std::size_t next = nodes_.size();
      for (std::size_t n = 0; n < nodes_.size(); ++n)
        if (!placed[n] && pending[n] == 0) {
          next = n;
          break;
        }
      if (next == nodes_.size()) break;
      placed[next] = true;
      order_.push_back(next);
      for (auto dn : downstream[next]) --pending[dn];
    }
    if (order_.size() == nodes_.size()) return true;
    report_cycle(placed);
    return false;
  }

  // Walks upstream from an unplaced node until a node repeats: that loop is a cycle.
  void report_cycle(const std::vector<bool>& placed) {
    std::size_t start = 0;
    while (placed[start]) ++start;
    std::vector<std::size_t> walk{start};
    std::set<std::size_t> on_walk{start};
    for (;;) {
      const auto& ups = nodes_[walk.back()].upstream;
      const std::size_t prev =
          *std::find_if(ups.begin(), ups.end(), [&](std::size_t u) { return !placed[u]; });
      if (on_walk.count(prev)) {
        std::vector<std::size_t> cycle(std::find(walk.begin(), walk.end(), prev), walk.end());
        std::reverse(cycle.begin(), cycle.end());
        std::string text;
        for (auto c : cycle) text += config_of(c).id + " -> ";
        text += config_of(cycle.front()).id;
        d_.error(config_of(cycle.front()).where,
                 "the stages form a cycle: " + text + " (a stage that should read an output " +
                     "of the previous tick reads it as STAGE.PORT@" + kPreviousTick +
                     ", a feedback edge)");
        return;
      }
      walk.push_back(prev);
      on_walk.insert(prev);
    }
  }

  // Phase 4: what each output's values are (organized, frame, ...) where the contracts say,
  // from the sources down; each input's needs checked against its upstream's. A property
  // nobody declares is unknown and left to the stage's own check at run time.
  void follow_port_properties() {
    std::vector<std::vector<PortProperties>> known(nodes_.size());
    for (std::size_t n : order_) {
      const StageContract& contract = contract_of(n);
      known[n].resize(contract.outputs.size());
      for (std::size_t o = 0; o < contract.outputs.size(); ++o)
        for (const auto& prop : contract.outputs[o].properties)
          if (auto k = resolve(n, prop, known)) known[n][o][prop.name] = *k;
      check_needs(n, known);
    }
  }

  std::optional<KnownProperty> resolve(std::size_t n, const PortProperty& prop,
                                       const std::vector<std::vector<PortProperties>>& known) {
    switch (prop.source) {
      case PortProperty::Source::fixed:
        return KnownProperty{prop.value, n};
      case PortProperty::Source::param:
        if (!nodes_[n].params.has(prop.value)) return std::nullopt;
        return KnownProperty{format_value(nodes_[n].params.values().at(prop.value)), n};
      case PortProperty::Source::like_input: {
        const StageContract& contract = contract_of(n);
        const PortSpec* in = contract.find_input(prop.value);
        const auto& c = nodes_[n].inputs[std::size_t(in - contract.inputs.data())];
        if (!c || c->previous_tick) return std::nullopt;  // last tick's: known at run time
        const PortProperties& up = known[c->stage][c->port];
        auto it = up.find(prop.input_property);
        if (it == up.end()) return std::nullopt;
        return it->second;
      }
    }
    return std::nullopt;
  }

  std::string output_name(const Connection& c) const {
    return config_of(c.stage).id + "." + contract_of(c.stage).outputs[c.port].name;
  }
  std::string decided_text(const KnownProperty& k) const {
    return "decided by stage '" + config_of(k.decided_by).id + "' (" +
           contract_of(k.decided_by).name + ")";
  }

  void check_needs(std::size_t n, const std::vector<std::vector<PortProperties>>& known) {
    const StageContract& contract = contract_of(n);
    const std::string who = who_of(config_of(n));
    auto upstream_property = [&](std::size_t input,
                                 const std::string& name) -> const KnownProperty* {
      const auto& c = nodes_[n].inputs[input];
      if (!c || c->previous_tick) return nullptr;  // the previous tick's: known at run time
      auto it = known[c->stage][c->port].find(name);
      return it == known[c->stage][c->port].end() ? nullptr : &it->second;
    };
    for (std::size_t i = 0; i < contract.inputs.size(); ++i) {
      const auto& c = nodes_[n].inputs[i];
      if (!c) continue;
      const PortSpec& in = contract.inputs[i];
      for (const auto& need : in.needs) {
        const KnownProperty* have = upstream_property(i, need.name);
        if (!have) continue;  // unknown until run time
        if (need.same_as_input.empty()) {
          if (have->value == need.value) continue;
          d_.error(nodes_[n].input_where[i],
                   who + ": input '" + in.name + "' needs " + need.name + " = " + need.value +
                       ", but '" + output_name(*c) + "' has " + need.name + " = " + have->value +
                       " (" + decided_text(*have) + ")");
          continue;
        }
        const PortSpec* other = contract.find_input(need.same_as_input);
        const std::size_t j = std::size_t(other - contract.inputs.data());
        const KnownProperty* theirs = upstream_property(j, need.same_as_property);
        if (!theirs || theirs->value == have->value) continue;
        d_.error(nodes_[n].input_where[i],
                 who + ": input '" + in.name + "' needs its " + need.name + " to be the " +
                     need.same_as_property + " of input '" + other->name + "', but '" +
                     output_name(*c) + "' has " + need.name + " = " + have->value + " (" +
                     decided_text(*have) + ") and '" + output_name(*nodes_[n].inputs[j]) +
                     "' has " + need.same_as_property + " = " + theirs->value + " (" +
                     decided_text(*theirs) + ")");
      }
    }
  }

  ValidatedPipeline assemble() {
    ValidatedPipeline out;
    out.config = config_;
    out.output_dir = options_.output_dir;
    out.threads = config_.threads.value_or(1);
    if (!d_.ok()) return out;
    std::vector<std::size_t> position(nodes_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) position[order_[i]] = i;
    for (std::size_t n : order_) {
      ValidatedStage vs;
      vs.config_index = nodes_[n].config_index;
      vs.id = config_of(n).id;
      vs.type = nodes_[n].type;
      vs.params = nodes_[n].params;
      for (auto c : nodes_[n].inputs) {
        if (c) c->stage = position[c->stage];
        vs.inputs.push_back(c);
      }
      out.stages.push_back(std::move(vs));
    }
    return out;
  }

  const PipelineConfig& config_;
  const PluginRegistry& registry_;
  const ValidateOptions& options_;
  Diagnostics& d_;
  std::vector<Node> nodes_;
  std::map<std::string, std::size_t> node_of_;  // stage id -> index in nodes_
  std::vector<std::size_t> order_;
};

}  // namespace

ValidatedPipeline validate_pipeline(const PipelineConfig& config, const PluginRegistry& registry,
                                    const ValidateOptions& options, Diagnostics& d) {
  ValidatedPipeline out = PipelineValidator(config, registry, options, d).run();
  d.order_command_line_last();
  return out;
}

std::string ValidatedPipeline::resolved_yaml() const {
  std::ostringstream y;
  auto quoted = [](const std::string& s) { return yaml_of(ParamValue(s)); };
  y << "# Resolved by plexus from " << config.file.string()
    << " (after extends: and --set; every parameter with its value)\n";
  y << "pipeline: " << quoted(config.name) << "\n";
  if (!config.doc.empty()) y << "doc: " << quoted(config.doc) << "\n";
  y << "threads: " << threads << "\n";
  if (config.frames) y << "frames: " << *config.frames << "\n";
  y << "on_error: " << (config.on_error == OnError::stop ? "stop" : "skip_frame") << "\n";
  if (!config.clock.empty()) y << "clock: " << config.clock << "\n";
  y << "stages:\n";
  for (const auto& s : stages) {
    y << "  " << s.id << ":\n    use: " << s.type->contract.name << "\n";
    if (!s.params.values().empty()) {
      y << "    params:\n";
      for (const auto& [k, v] : s.params.values()) y << "      " << k << ": " << yaml_of(v) << "\n";
    }
    bool any = false;
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      if (!s.inputs[i]) continue;
      if (!any) y << "    inputs:\n";
      any = true;
      const auto& from = stages[s.inputs[i]->stage];
      y << "      " << s.type->contract.inputs[i].name << ": " << from.id << "."
        << from.type->contract.outputs[s.inputs[i]->port].name
        << (s.inputs[i]->previous_tick ? std::string("@") + kPreviousTick : std::string())
        << "\n";
    }
  }
  for (const auto& s : config.stages)
    if (!s.enabled) y << "  " << s.id << ":\n    use: " << s.use << "\n    enabled: false\n";
  return y.str();
}

}  // namespace plexus
