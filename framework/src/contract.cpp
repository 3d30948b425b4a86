// Contracts: the ParamSpec factories and the builder's self-check.
#include "plexus/contract.hpp"

#include "plexus/pipeline_config.hpp"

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
    case ParamType::yaml: return "YAML value";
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

std::string format_value(const ParamValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return format_number(*d);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* node = std::get_if<std::shared_ptr<const RawValue>>(&v))
    return *node ? (*node)->yaml() : "null";
  const auto& l = std::get<std::vector<double>>(v);
  std::string out = "[";
  for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + format_number(l[i]);
  return out + "]";
}

std::string format_range(const ParamSpec& spec) {
  if (!spec.min && !spec.max) return "";
  return "[" + (spec.min ? format_number(*spec.min) : std::string("-inf")) + ", " +
         (spec.max ? format_number(*spec.max) : std::string("inf")) + "]" +
         (spec.unit_symbol.empty() ? "" : " " + spec.unit_symbol);
}

std::string condition_text(const std::vector<ParamCondition>& when) {
  std::string s;
  for (const auto& c : when)
    s += (s.empty() ? "only when `" : " or `") + c.param + "` " +
         (c.equals ? "is " + *c.equals : std::string("is set"));
  return s;
}

std::string port_facts_text(const PortSpec& port) {
  std::vector<std::string> facts;
  for (const auto& need : port.needs)
    facts.push_back("needs " + need.name + " = " +
                    (need.same_as_input.empty()
                         ? need.value
                         : "the " + need.same_as_property + " of input '" + need.same_as_input +
                               "'"));
  for (const auto& prop : port.properties) {
    switch (prop.source) {
      case PortProperty::Source::fixed:
        facts.push_back(prop.name + " = " + prop.value);
        break;
      case PortProperty::Source::like_input:
        facts.push_back(prop.name + " = the " + prop.input_property + " of input '" +
                        prop.value + "'");
        break;
      case PortProperty::Source::param:
        facts.push_back(prop.name + " = parameter `" + prop.value + "`");
        break;
    }
  }
  if (!port.only_when.empty()) facts.push_back(condition_text(port.only_when));
  std::string s;
  for (const auto& f : facts) s += (s.empty() ? "" : "; ") + f;
  return s;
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
ParamSpec ParamSpec::yaml(std::string name) {
  return make(std::move(name), ParamType::yaml, std::nullopt);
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
const PortProperty* PortSpec::find_property(const std::string& property) const {
  return find_by_name(properties, property);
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
  PortSpec spec;
  spec.name = std::move(port);
  spec.type = std::move(type);
  spec.required = required;
  spec.doc = std::move(doc);
  contract_.inputs.push_back(std::move(spec));
  last_ = Last::input;
  return *this;
}

ContractBuilder& ContractBuilder::add_output(std::string port, std::string type,
                                             std::string doc) {
  PortSpec spec;
  spec.name = std::move(port);
  spec.type = std::move(type);
  spec.doc = std::move(doc);
  contract_.outputs.push_back(std::move(spec));
  last_ = Last::output;
  return *this;
}

ContractBuilder& ContractBuilder::param(ParamSpec spec) {
  contract_.params.push_back(std::move(spec));
  return *this;
}

PortSpec& ContractBuilder::last(bool input, const char* method) {
  if (last_ != (input ? Last::input : Last::output))
    throw std::logic_error("contract of stage type '" + contract_.name + "': " + method +
                           "() must follow the " + (input ? "input" : "output") +
                           " it describes");
  return input ? contract_.inputs.back() : contract_.outputs.back();
}

ContractBuilder& ContractBuilder::needs(const std::string& property, std::string value) {
  last(true, "needs").needs.push_back({property, std::move(value), "", ""});
  return *this;
}

ContractBuilder& ContractBuilder::needs_same(const std::string& property,
                                             std::string other_input,
                                             std::string other_property) {
  last(true, "needs_same")
      .needs.push_back({property, "", std::move(other_input), std::move(other_property)});
  return *this;
}

ContractBuilder& ContractBuilder::has(const std::string& property, std::string value) {
  last(false, "has").properties.push_back(
      {property, PortProperty::Source::fixed, std::move(value), ""});
  return *this;
}

ContractBuilder& ContractBuilder::has_like(const std::string& property, std::string input,
                                           std::string input_property) {
  last(false, "has_like").properties.push_back(
      {property, PortProperty::Source::like_input, std::move(input),
       input_property.empty() ? property : std::move(input_property)});
  return *this;
}

ContractBuilder& ContractBuilder::has_from_param(const std::string& property, std::string param) {
  last(false, "has_from_param").properties.push_back(
      {property, PortProperty::Source::param, std::move(param), ""});
  return *this;
}

ContractBuilder& ContractBuilder::only_when_set(std::string param) {
  last(false, "only_when_set").only_when.push_back({std::move(param), std::nullopt});
  return *this;
}

ContractBuilder& ContractBuilder::only_when(std::string param, std::string value) {
  last(false, "only_when").only_when.push_back({std::move(param), std::move(value)});
  return *this;
}

ContractBuilder& ContractBuilder::check(ParamCheck check) {
  if (!check) throw std::logic_error("contract of stage type '" + contract_.name +
                                     "': check() needs a function");
  contract_.checks.push_back(std::move(check));
  return *this;
}

void ContractBuilder::check_properties(const std::string& who) const {
  const StageContract& c = contract_;
  for (const auto& in : c.inputs) {
    std::set<std::string> seen;
    for (const auto& need : in.needs) {
      const std::string w = who + "input '" + in.name + "': ";
      if (!seen.insert(need.name).second)
        throw std::logic_error(w + "two needs of property '" + need.name + "'");
      if (need.same_as_input.empty()) {
        if (need.value.empty()) throw std::logic_error(w + "property '" + need.name + "' needs a value");
        continue;
      }
      if (need.same_as_input == in.name || !c.find_input(need.same_as_input))
        throw std::logic_error(w + "property '" + need.name + "' is compared with input '" +
                               need.same_as_input + "', another input it does not have");
    }
  }
  for (const auto& out : c.outputs) {
    const std::string w = who + "output '" + out.name + "': ";
    std::set<std::string> seen;
    for (const auto& prop : out.properties) {
      if (!seen.insert(prop.name).second)
        throw std::logic_error(w + "property '" + prop.name + "' declared twice");
      if (prop.source == PortProperty::Source::like_input && !c.find_input(prop.value))
        throw std::logic_error(w + "property '" + prop.name + "' follows input '" + prop.value +
                               "', which the contract does not declare");
      if (prop.source == PortProperty::Source::param) {
        const ParamSpec* p = c.find_param(prop.value);
        if (!p || (p->type != ParamType::string && p->type != ParamType::choice))
          throw std::logic_error(w + "property '" + prop.name + "' comes from parameter '" +
                                 prop.value + "', which is not a string parameter of it");
      }
      if (prop.source == PortProperty::Source::fixed && prop.value.empty())
        throw std::logic_error(w + "property '" + prop.name + "' has no value");
    }
    for (const auto& when : out.only_when) {
      const ParamSpec* p = c.find_param(when.param);
      if (!p)
        throw std::logic_error(w + "exists only with parameter '" + when.param +
                               "', which the contract does not declare");
      if (!when.equals && p->default_value)
        throw std::logic_error(w + "exists only when parameter '" + when.param +
                               "' is set, but it has a default: it is always set");
      if (when.equals && p->type == ParamType::choice &&
          std::find(p->choices.begin(), p->choices.end(), *when.equals) == p->choices.end())
        throw std::logic_error(w + "exists only when '" + when.param + "' is '" + *when.equals +
                               "', which is not one of its choices");
    }
  }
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
  if (contract_.kind == StageKind::source)
    for (const auto& in : contract_.inputs)
      if (in.required)
        throw std::logic_error(who + "input '" + in.name + "' is required, but a source's "
                               "inputs are fed from the previous tick (feedback edges), empty "
                               "on the first: declare it optional_input");
  check_properties(who);
  for (const auto& p : contract_.params) {
    const std::string pw = who + "parameter '" + p.name + "': ";
    if (p.path_kind != PathKind::file &&
        (p.type != ParamType::path || p.path_role != PathRole::input))
      throw std::logic_error(pw + "folder() and glob() describe input paths only");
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
