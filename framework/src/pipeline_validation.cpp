// Validation of a pipeline against the stage contracts: every problem, located, at once.
#include "plexus/pipeline.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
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

std::string range_text(const ParamSpec& spec) {
  std::string lo = spec.min ? format_number(*spec.min) : "-inf";
  std::string hi = spec.max ? format_number(*spec.max) : "inf";
  return "[" + lo + ", " + hi + "]" + (spec.unit_symbol.empty() ? "" : " " + spec.unit_symbol);
}

std::string yaml_of(const ParamValue& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const {
      RawValue r;
      r.kind = RawValue::Kind::scalar;
      r.scalar = s;
      r.quoted = true;
      return r.yaml();
    }
    std::string operator()(const std::vector<double>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + format_number(l[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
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

struct ParamChecker {
  const std::string& who;
  const fs::path& output_dir;
  Diagnostics& d;

  bool in_range(const ParamSpec& spec, double x, const RawValue& at, const std::string& text) {
    if ((spec.min && x < *spec.min) || (spec.max && x > *spec.max)) {
      d.error(at.where, who + ": parameter '" + spec.name + "' = " + text +
                            " is out of range " + range_text(spec));
      return false;
    }
    return true;
  }

  void wrong_type(const ParamSpec& spec, const RawValue& v, const std::string& expected) {
    d.error(v.where, who + ": parameter '" + spec.name + "' must be " + expected + ", not " +
                         v.describe());
  }

  std::optional<ParamValue> convert(const ParamSpec& spec, const ParamSetting& setting) {
    const RawValue& v = setting.value;
    switch (spec.type) {
      case ParamType::boolean: {
        if (auto b = parse_bool(v)) return *b;
        wrong_type(spec, v, "true or false");
        return std::nullopt;
      }
      case ParamType::integer: {
        auto i = parse_int(v);
        if (!i) {
          wrong_type(spec, v, "an integer" +
                                  (spec.unit_symbol.empty() ? "" : " (" + spec.unit_symbol + ")"));
          return std::nullopt;
        }
        if (!in_range(spec, double(*i), v, v.scalar)) return std::nullopt;
        return *i;
      }
      case ParamType::real: {
        auto x = parse_double(v);
        if (!x) {
          wrong_type(spec, v, "a number" +
                                  (spec.unit_symbol.empty() ? "" : " (" + spec.unit_symbol + ")"));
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
      case ParamType::path: {
        if (v.kind != RawValue::Kind::scalar || v.scalar.empty()) {
          wrong_type(spec, v, "a path");
          return std::nullopt;
        }
        fs::path p(v.scalar);
        if (p.is_relative())
          p = (spec.path_role == PathRole::output && !setting.from_command_line)
                  ? output_dir / p
                  : setting.base_dir / p;
        return p.lexically_normal().string();
      }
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
    }
    return std::nullopt;
  }
};

}  // namespace

Params validate_params(const StageContract& contract,
                       const std::map<std::string, ParamSetting>& settings,
                       const fs::path& output_dir, const std::string& who,
                       const SourceLocation& stage_where, Diagnostics& diagnostics) {
  ParamChecker checker{who, output_dir, diagnostics};
  std::map<std::string, ParamValue> values;
  std::vector<std::string> names;
  for (const auto& spec : contract.params) names.push_back(spec.name);
  for (const auto& [name, setting] : settings) {
    if (!contract.find_param(name)) {
      diagnostics.error(setting.key_where,
                        who + ": unknown parameter '" + name + "'" + did_you_mean(name, names) +
                            (names.empty() ? "; this stage type has no parameters" : ""));
    }
  }
  for (const auto& spec : contract.params) {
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
  return Params(contract.name, std::move(values));
}

namespace {

std::string libraries_that_failed(const PluginRegistry& registry) {
  if (registry.failures().empty()) return "";
  std::string s = "; libraries that failed to load:";
  for (const auto& f : registry.failures()) s += " [" + f.str() + "]";
  return s;
}

std::string who_of(const StageConfig& s) { return "stage '" + s.id + "' (" + s.use + ")"; }

}  // namespace

ValidatedPipeline validate_pipeline(const PipelineConfig& config, const PluginRegistry& registry,
                                    const ValidateOptions& options, Diagnostics& d) {
  ValidatedPipeline out;
  out.config = config;
  out.output_dir = options.output_dir;
  out.threads = config.threads.value_or(1);

  // Pass 1: stage types and parameters.
  struct Node {
    std::size_t config_index;
    const RegisteredStage* type;
    Params params;
  };
  std::vector<Node> nodes;
  std::map<std::string, std::size_t> node_of;  // stage id -> index in nodes
  const auto types = registry.stage_types();
  for (std::size_t ci = 0; ci < out.config.stages.size(); ++ci) {
    const StageConfig& s = out.config.stages[ci];
    if (!s.enabled) continue;
    const RegisteredStage* type = registry.find(s.use);
    if (!type) {
      if (!s.use.empty())
        d.error(s.use_where, "stage '" + s.id + "': unknown stage type '" + s.use + "'" +
                                 did_you_mean(s.use, types) + libraries_that_failed(registry));
      continue;
    }
    Params params = validate_params(type->contract, s.params, options.output_dir, who_of(s),
                                    s.where, d);
    node_of[s.id] = nodes.size();
    nodes.push_back({ci, type, std::move(params)});
  }
  if (nodes.empty() && d.ok()) d.error({config.file.string()}, "the pipeline has no enabled stages");

  // Pass 2: connections.
  std::vector<std::vector<std::optional<Connection>>> inputs(nodes.size());
  std::vector<std::set<std::size_t>> upstream(nodes.size());
  std::vector<std::string> all_ids;
  for (const auto& s : out.config.stages) all_ids.push_back(s.id);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const StageConfig& s = out.config.stages[nodes[n].config_index];
    const StageContract& contract = nodes[n].type->contract;
    inputs[n].resize(contract.inputs.size());
    std::vector<std::string> port_names;
    for (const auto& p : contract.inputs) port_names.push_back(p.name);
    for (const auto& [port, in] : s.inputs) {
      const PortSpec* spec = contract.find_input(port);
      if (!spec) {
        d.error(in.key_where, who_of(s) + ": unknown input port '" + port + "'" +
                              did_you_mean(port, port_names) +
                              (port_names.empty() ? "; this stage type has no inputs" : ""));
        continue;
      }
      const StageConfig* from = out.config.find_stage(in.stage);
      if (!from) {
        d.error(in.where, who_of(s) + ": input '" + port + "' comes from stage '" + in.stage +
                              "', which the pipeline does not have" +
                              did_you_mean(in.stage, all_ids));
        continue;
      }
      if (!from->enabled) {
        d.error(in.where, who_of(s) + ": input '" + port + "' comes from stage '" + in.stage +
                              "', which is disabled (enabled: false)");
        continue;
      }
      auto from_node = node_of.find(in.stage);
      if (from_node == node_of.end()) continue;  // its type is unknown: reported above
      const StageContract& from_contract = nodes[from_node->second].type->contract;
      std::size_t out_port = 0;
      while (out_port < from_contract.outputs.size() &&
             from_contract.outputs[out_port].name != in.port)
        ++out_port;
      if (out_port == from_contract.outputs.size()) {
        std::vector<std::string> outs;
        std::string list;
        for (const auto& o : from_contract.outputs) {
          outs.push_back(o.name);
          list += (list.empty() ? "" : ", ") + o.name + " (" + o.type + ")";
        }
        d.error(in.where, who_of(s) + ": input '" + port + "': stage '" + in.stage + "' (" +
                              from->use + ") has no output '" + in.port + "'" +
                              did_you_mean(in.port, outs) + "; its outputs: " +
                              (list.empty() ? "none" : list));
        continue;
      }
      const PortSpec& produced = from_contract.outputs[out_port];
      if (produced.type != spec->type) {
        d.error(in.where, who_of(s) + ": input '" + port + "' expects " + spec->type +
                              ", but '" + in.stage + "." + in.port + "' is " + produced.type);
        continue;
      }
      const std::size_t input_index = std::size_t(spec - contract.inputs.data());
      inputs[n][input_index] = Connection{from_node->second, out_port};
      upstream[n].insert(from_node->second);
    }
    for (std::size_t i = 0; i < contract.inputs.size(); ++i) {
      const PortSpec& p = contract.inputs[i];
      if (p.required && !inputs[n][i] && !s.inputs.count(p.name))
        d.error(s.inputs.empty() ? s.where : s.inputs_where,
                who_of(s) + ": required input '" + p.name + "' (" + p.type +
                    ") is not connected");
    }
  }

  // Pass 3: topological order (Kahn; ties in the order written), then cycles.
  std::vector<std::size_t> pending(nodes.size());
  std::vector<std::vector<std::size_t>> downstream(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    pending[n] = upstream[n].size();
    for (auto u : upstream[n]) downstream[u].push_back(n);
  }
  std::vector<std::size_t> order;
  std::vector<bool> placed(nodes.size(), false);
  while (order.size() < nodes.size()) {
    std::size_t next = nodes.size();
    for (std::size_t n = 0; n < nodes.size(); ++n)
      if (!placed[n] && pending[n] == 0) { next = n; break; }
    if (next == nodes.size()) break;
    placed[next] = true;
    order.push_back(next);
    for (auto dn : downstream[next]) --pending[dn];
  }
  if (order.size() < nodes.size()) {
    // Walk upstream from an unplaced node until a node repeats: that loop is a cycle.
    std::size_t start = 0;
    while (placed[start]) ++start;
    std::vector<std::size_t> walk{start};
    std::set<std::size_t> on_walk{start};
    for (;;) {
      std::size_t prev = *std::find_if(upstream[walk.back()].begin(), upstream[walk.back()].end(),
                                       [&](std::size_t u) { return !placed[u]; });
      if (on_walk.count(prev)) {
        auto first = std::find(walk.begin(), walk.end(), prev);
        std::vector<std::size_t> cycle(first, walk.end());
        std::reverse(cycle.begin(), cycle.end());
        std::string text;
        for (auto c : cycle) text += out.config.stages[nodes[c].config_index].id + " -> ";
        text += out.config.stages[nodes[cycle.front()].config_index].id;
        d.error(out.config.stages[nodes[cycle.front()].config_index].where,
                "the stages form a cycle: " + text);
        break;
      }
      walk.push_back(prev);
      on_walk.insert(prev);
    }
  }
  if (!d.ok()) return out;

  std::vector<std::size_t> position(nodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = i;
  for (std::size_t n : order) {
    ValidatedStage vs;
    vs.config_index = nodes[n].config_index;
    vs.id = out.config.stages[vs.config_index].id;
    vs.type = nodes[n].type;
    vs.params = nodes[n].params;
    for (auto& c : inputs[n]) {
      if (c) c->stage = position[c->stage];
      vs.inputs.push_back(c);
    }
    out.stages.push_back(std::move(vs));
  }
  return out;
}

std::string ValidatedPipeline::resolved_yaml() const {
  std::ostringstream y;
  auto quoted = [](const std::string& s) { return yaml_of(ParamValue(s)); };
  y << "# Resolved by plexus " << "from " << config.file.string()
    << " (after extends: and --set; every parameter with its value)\n";
  y << "pipeline: " << quoted(config.name) << "\n";
  if (!config.doc.empty()) y << "doc: " << quoted(config.doc) << "\n";
  y << "threads: " << threads << "\n";
  if (config.frames) y << "frames: " << *config.frames << "\n";
  y << "on_error: " << (config.on_error == OnError::stop ? "stop" : "skip_frame") << "\n";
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
        << from.type->contract.outputs[s.inputs[i]->port].name << "\n";
    }
  }
  for (const auto& s : config.stages)
    if (!s.enabled) y << "  " << s.id << ":\n    use: " << s.use << "\n    enabled: false\n";
  return y.str();
}

}  // namespace plexus
