// Rendering stage contracts: `plexus describe` and the generated docs/stages.md.
#include "describe.hpp"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace plexus::cli {

namespace {

std::string value_text(const ParamValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return format_number(*d);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  const auto& l = std::get<std::vector<double>>(v);
  std::string out = "[";
  for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + format_number(l[i]);
  return out + "]";
}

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

std::string range_text(const ParamSpec& p) {
  if (!p.min && !p.max) return "";
  return "[" + (p.min ? format_number(*p.min) : std::string("-inf")) + ", " +
         (p.max ? format_number(*p.max) : std::string("inf")) + "]";
}

std::string default_text(const ParamSpec& p) {
  if (p.is_required) return "required";
  if (!p.default_value) return "unset";
  return value_text(*p.default_value);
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
      std::visit([&](const auto& v) { e["default"] = v; }, *p.default_value);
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
    for (const auto& p : v)
      o << "  " << p.name << " : " << p.type
        << (inputs ? (p.required ? "  required" : "  optional") : "") << "\n      " << p.doc
        << "\n";
  };
  ports("inputs", c.inputs, true);
  ports("outputs", c.outputs, false);
  o << "\nparameters:\n";
  if (c.params.empty()) o << "  (none)\n";
  for (const auto& p : c.params) {
    o << "  " << p.name << " : " << type_text(p) << " = " << default_text(p);
    if (!p.unit_symbol.empty()) o << " " << p.unit_symbol;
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
    for (const auto& p : v)
      o << "| `" << p.name << "` | " << p.type << " |"
        << (inputs ? (p.required ? " yes |" : " no |") : "") << " " << escape_cell(p.doc)
        << " |\n";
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
