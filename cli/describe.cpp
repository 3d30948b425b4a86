// Rendering stage contracts: `plexus describe` and the generated docs/stages.md.
#include "describe.hpp"

#include <cstdio>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace plexus::cli {

namespace {

std::string type_text(const ParamSpec& p) {
  std::string t = to_string(p.type);
  if (p.type == ParamType::path) t += p.path_role == PathRole::input ? " (input)" : " (output)";
  if (p.type == ParamType::choice) {
    t += ": ";
    for (std::size_t i = 0; i < p.choices.size(); ++i) t += (i ? " | " : "") + p.choices[i];
  }
  if (p.type == ParamType::numbers && p.list_size) t += " [" + std::to_string(*p.list_size) + "]";
  return t;
}

// The range without its unit (the unit has a column, or brackets, of its own).
std::string range_text(const ParamSpec& p) {
  ParamSpec bare = p;
  bare.unit_symbol.clear();
  return format_range(bare);
}

std::string default_text(const ParamSpec& p) {
  if (p.is_required) return "required";
  if (!p.default_value) return "unset";
  return format_value(*p.default_value);
}

nlohmann::json contract_json(const RegisteredStage& stage) {
  const StageContract& c = stage.contract;
  nlohmann::json j;
  j["name"] = c.name;
  j["kind"] = to_string(c.kind);
  j["doc"] = c.doc;
  if (stage.plugin) j["plugin"] = {{"name", stage.plugin->name}, {"version", stage.plugin->version},
                                   {"file", stage.plugin->file.string()}};
  auto ports = [](const std::vector<PortSpec>& v, bool inputs) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : v) {
      nlohmann::json e = {{"name", p.name}, {"type", p.type}, {"doc", p.doc}};
      if (inputs) e["required"] = p.required;
      for (const auto& need : p.needs) {
        nlohmann::json n = {{"property", need.name}};
        if (need.same_as_input.empty()) n["value"] = need.value;
        else n["same_as"] = {{"input", need.same_as_input}, {"property", need.same_as_property}};
        e["needs"].push_back(n);
      }
      for (const auto& prop : p.properties) {
        static const char* sources[] = {"fixed", "like_input", "param"};
        nlohmann::json q = {{"property", prop.name}, {"source", sources[int(prop.source)]},
                            {"value", prop.value}};
        if (prop.source == PortProperty::Source::like_input) q["input_property"] = prop.input_property;
        e["properties"].push_back(q);
      }
      for (const auto& c : p.only_when) {
        nlohmann::json w = {{"param", c.param}};
        if (c.equals) w["equals"] = *c.equals;
        e["only_when"].push_back(w);
      }
      a.push_back(e);
    }
    return a;
  };
  j["inputs"] = ports(c.inputs, true);
  j["outputs"] = ports(c.outputs, false);
  j["params"] = nlohmann::json::array();
  for (const auto& p : c.params) {
    nlohmann::json e = {{"name", p.name}, {"type", to_string(p.type)}, {"doc", p.doc_text},
                        {"required", p.is_required}};
    if (p.type == ParamType::path) e["role"] = p.path_role == PathRole::input ? "input" : "output";
    if (p.default_value)
      std::visit(
          [&](const auto& v) {
            if constexpr (std::is_same_v<std::decay_t<decltype(v)>,
                                         std::shared_ptr<const RawValue>>)
              e["default"] = format_value(v);  // ParamSpec::yaml has none; kept total
            else
              e["default"] = v;
          },
          *p.default_value);
    if (!p.unit_symbol.empty()) e["unit"] = p.unit_symbol;
    if (p.min) e["min"] = *p.min;
    if (p.max) e["max"] = *p.max;
    if (p.list_size) e["size"] = *p.list_size;
    if (!p.choices.empty()) e["choices"] = p.choices;
    j["params"].push_back(e);
  }
  return j;
}

std::string escape_cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string contract_json_value(const RegisteredStage& stage) { return contract_json(stage).dump(); }

std::string describe_json(const RegisteredStage& stage) { return contract_json(stage).dump(2) + "\n"; }

std::string describe_text(const RegisteredStage& stage) {
  const StageContract& c = stage.contract;
  std::ostringstream o;
  o << c.name << " (" << to_string(c.kind) << ")";
  if (stage.plugin) o << " — plugin " << stage.plugin->name << " " << stage.plugin->version;
  o << "\n\n" << c.doc << "\n";
  auto ports = [&](const char* title, const std::vector<PortSpec>& v, bool inputs) {
    o << "\n" << title << ":\n";
    if (v.empty()) o << "  (none)\n";
    for (const auto& p : v) {
      o << "  " << p.name << " : " << p.type
        << (inputs ? (p.required ? "  required" : "  optional") : "") << "\n      " << p.doc
        << "\n";
      if (auto facts = port_facts_text(p); !facts.empty()) o << "      (" << facts << ")\n";
    }
  };
  ports("inputs", c.inputs, true);
  ports("outputs", c.outputs, false);
  o << "\nparameters:\n";
  if (c.params.empty()) o << "  (none)\n";
  for (const auto& p : c.params) {
    o << "  " << p.name << " : " << type_text(p);
    if (p.is_required) o << " (required)";
    else if (!p.default_value) o << " (optional)";
    else o << " = " << default_text(p);
    if (!p.unit_symbol.empty()) o << " [" << p.unit_symbol << "]";
    if (auto r = range_text(p); !r.empty()) o << "  range " << r;
    o << "\n      " << p.doc_text << "\n";
  }
  return o.str();
}

std::string describe_markdown(const RegisteredStage& stage) {
  const StageContract& c = stage.contract;
  std::ostringstream o;
  o << "## `" << c.name << "` (" << to_string(c.kind) << ")\n\n" << c.doc << "\n\n";
  if (stage.plugin) o << "Plugin `" << stage.plugin->name << "` " << stage.plugin->version << ".\n\n";
  auto ports = [&](const char* title, const std::vector<PortSpec>& v, bool inputs) {
    o << "**" << title << "**";
    if (v.empty()) {
      o << ": none\n\n";
      return;
    }
    o << "\n\n| port | type |" << (inputs ? " required |" : "") << " description |\n|---|---|"
      << (inputs ? "---|" : "") << "---|\n";
    for (const auto& p : v) {
      const std::string facts = port_facts_text(p);
      o << "| `" << p.name << "` | " << p.type << " |"
        << (inputs ? (p.required ? " yes |" : " no |") : "") << " " << escape_cell(p.doc)
        << (facts.empty() ? "" : " (" + escape_cell(facts) + ")") << " |\n";
    }
    o << "\n";
  };
  ports("Inputs", c.inputs, true);
  ports("Outputs", c.outputs, false);
  o << "**Parameters**";
  if (c.params.empty()) {
    o << ": none\n\n";
    return o.str();
  }
  o << "\n\n| name | type | default | unit | range | description |\n|---|---|---|---|---|---|\n";
  for (const auto& p : c.params)
    o << "| `" << p.name << "` | " << escape_cell(type_text(p)) << " | `"
      << escape_cell(default_text(p)) << "` | " << p.unit_symbol << " | " << range_text(p)
      << " | " << escape_cell(p.doc_text) << " |\n";
  o << "\n";
  return o.str();
}

std::string stages_markdown(const PluginRegistry& registry) {
  std::ostringstream o;
  o << "# Stage reference\n\n"
    << "Generated from the stage contracts by `plexus describe --all --markdown`; do not edit.\n"
    << "A test regenerates it and fails when it differs from this file.\n\n";
  for (const auto& name : registry.stage_types()) {
    const RegisteredStage* s = registry.find(name);
    o << "- [`" << name << "`](#" << name << "-" << to_string(s->contract.kind) << ") — "
      << to_string(s->contract.kind) << "\n";
  }
  o << "\n";
  for (const auto& name : registry.stage_types()) o << describe_markdown(*registry.find(name));
  return o.str();
}

}  // namespace plexus::cli
