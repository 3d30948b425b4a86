// Contracts: the ParamSpec factories and the builder's self-check.
#include "plexus/contract.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

namespace plexus {

const char* to_string(StageKind kind) {
  switch (kind) {
    case StageKind::source: return "source";
    case StageKind::filter: return "filter";
    case StageKind::segmenter: return "segmenter";
    case StageKind::approximator: return "approximator";
    case StageKind::tracker: return "tracker";
    case StageKind::sink: return "sink";
    case StageKind::planner: return "planner";
  }
  return "?";
}

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::boolean: return "bool";
    case ParamType::integer: return "int";
    case ParamType::real: return "double";
    case ParamType::string: return "string";
    case ParamType::path: return "path";
    case ParamType::choice: return "enum";
    case ParamType::numbers: return "list of numbers";
  }
  return "?";
}

std::string format_number(double value) {
  char buf[64];
  if (std::abs(value) < 1e15 && value == std::floor(value)) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

namespace {
ParamSpec make(std::string name, ParamType type, std::optional<ParamValue> value) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.default_value = std::move(value);
  return spec;
}
}  // namespace

ParamSpec ParamSpec::boolean(std::string name, bool v) {
  return make(std::move(name), ParamType::boolean, v);
}
ParamSpec ParamSpec::integer(std::string name, std::int64_t v) {
  return make(std::move(name), ParamType::integer, v);
}
ParamSpec ParamSpec::integer(std::string name) {
  return make(std::move(name), ParamType::integer, std::nullopt);
}
ParamSpec ParamSpec::real(std::string name, double v) {
  return make(std::move(name), ParamType::real, v);
}
ParamSpec ParamSpec::real(std::string name) {
  return make(std::move(name), ParamType::real, std::nullopt);
}
ParamSpec ParamSpec::string(std::string name, std::string v) {
  return make(std::move(name), ParamType::string, std::move(v));
}
ParamSpec ParamSpec::string(std::string name) {
  return make(std::move(name), ParamType::string, std::nullopt);
}
ParamSpec ParamSpec::input_path(std::string name) {
  return make(std::move(name), ParamType::path, std::nullopt);
}
ParamSpec ParamSpec::output_path(std::string name, std::string v) {
  ParamSpec spec = make(std::move(name), ParamType::path, std::move(v));
  spec.path_role = PathRole::output;
  return spec;
}
ParamSpec ParamSpec::choice(std::string name, std::string v, std::vector<std::string> choices) {
  ParamSpec spec = make(std::move(name), ParamType::choice, std::move(v));
  spec.choices = std::move(choices);
  return spec;
}
ParamSpec ParamSpec::numbers(std::string name, std::vector<double> v) {
  return make(std::move(name), ParamType::numbers, std::move(v));
}
ParamSpec ParamSpec::numbers(std::string name) {
  return make(std::move(name), ParamType::numbers, std::nullopt);
}

namespace {
template <class Vec, class Name>
auto find_by_name(const Vec& v, const Name& name) -> decltype(&v.front()) {
  for (const auto& item : v)
    if (item.name == name) return &item;
  return nullptr;
}
}  // namespace

const PortSpec* StageContract::find_input(const std::string& port) const {
  return find_by_name(inputs, port);
}
const PortSpec* StageContract::find_output(const std::string& port) const {
  return find_by_name(outputs, port);
}
const ParamSpec* StageContract::find_param(const std::string& param) const {
  return find_by_name(params, param);
}

ContractBuilder::ContractBuilder(std::string name, StageKind kind) {
  contract_.name = std::move(name);
  contract_.kind = kind;
}

ContractBuilder& ContractBuilder::doc(std::string text) {
  contract_.doc = std::move(text);
  return *this;
}

ContractBuilder& ContractBuilder::add_input(std::string port, std::string type, bool required,
                                            std::string doc) {
  contract_.inputs.push_back({std::move(port), std::move(type), required, std::move(doc)});
  return *this;
}

ContractBuilder& ContractBuilder::add_output(std::string port, std::string type,
                                             std::string doc) {
  contract_.outputs.push_back({std::move(port), std::move(type), true, std::move(doc)});
  return *this;
}

ContractBuilder& ContractBuilder::param(ParamSpec spec) {
  contract_.params.push_back(std::move(spec));
  return *this;
}

StageContract ContractBuilder::build() const {
  const std::string who = "contract of stage type '" + contract_.name + "': ";
  if (contract_.name.empty()) throw std::logic_error("a stage contract has no name");
  if (contract_.doc.empty()) throw std::logic_error(who + "no doc");
  auto unique = [&](const auto& items, const char* what) {
    std::set<std::string> seen;
    for (const auto& item : items)
      if (!seen.insert(item.name).second)
        throw std::logic_error(who + "two " + what + " named '" + item.name + "'");
  };
  unique(contract_.inputs, "inputs");
  unique(contract_.outputs, "outputs");
  unique(contract_.params, "parameters");
  if (contract_.kind == StageKind::source && !contract_.inputs.empty())
    throw std::logic_error(who + "a source has no inputs");
  for (const auto& p : contract_.params) {
    const std::string pw = who + "parameter '" + p.name + "': ";
    if (p.type == ParamType::choice) {
      if (p.choices.empty()) throw std::logic_error(pw + "an enum without choices");
      const auto* v = p.default_value ? std::get_if<std::string>(&*p.default_value) : nullptr;
      if (v && std::find(p.choices.begin(), p.choices.end(), *v) == p.choices.end())
        throw std::logic_error(pw + "default '" + *v + "' is not one of its choices");
    }
    if (!p.default_value) continue;
    auto check = [&](double x) {
      if ((p.min && x < *p.min) || (p.max && x > *p.max))
        throw std::logic_error(pw + "default outside its range");
    };
    if (const auto* d = std::get_if<double>(&*p.default_value)) check(*d);
    if (const auto* i = std::get_if<std::int64_t>(&*p.default_value)) check(double(*i));
    if (const auto* l = std::get_if<std::vector<double>>(&*p.default_value)) {
      for (double x : *l) check(x);
      if (p.list_size && l->size() != *p.list_size)
        throw std::logic_error(pw + "default has the wrong number of elements");
    }
  }
  return contract_;
}

}  // namespace plexus
