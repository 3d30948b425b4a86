// Params: typed read access to validated parameter values.
#include "plexus/params.hpp"

#include "plexus/error.hpp"

namespace plexus {

Params::Params(std::string stage_type, std::map<std::string, ParamValue> values,
               std::map<std::string, ParamType> declared)
    : stage_type_(std::move(stage_type)), values_(std::move(values)),
      declared_(std::move(declared)) {}

bool Params::has(const std::string& name) const { return values_.count(name) != 0; }

template <class T>
const T& Params::get(const std::string& name, ParamType wanted) const {
  const std::string who = "stage type '" + stage_type_ + "' read parameter '" + name + "' as " +
                          to_string(wanted);
  auto declared = declared_.find(name);
  if (declared == declared_.end())
    throw PluginBug(who + ", but its contract declares no such parameter");
  // A path is stored as a string, and string() reads choices too: those are the same type.
  const bool same = declared->second == wanted ||
                    (wanted == ParamType::string && declared->second == ParamType::choice);
  if (!same)
    throw PluginBug(who + ", but its contract declares it " + to_string(declared->second));
  auto it = values_.find(name);
  if (it == values_.end())
    throw PluginBug(who + ", which is optional and not set: ask has(\"" + name + "\") first");
  if (const T* p = std::get_if<T>(&it->second)) return *p;
  throw PluginBug(who + ", but its value is of another type (a framework bug)");
}

bool Params::boolean(const std::string& n) const { return get<bool>(n, ParamType::boolean); }
std::int64_t Params::integer(const std::string& n) const {
  return get<std::int64_t>(n, ParamType::integer);
}
double Params::real(const std::string& n) const { return get<double>(n, ParamType::real); }
const std::string& Params::string(const std::string& n) const {
  return get<std::string>(n, ParamType::string);
}
std::filesystem::path Params::path(const std::string& n) const {
  return get<std::string>(n, ParamType::path);
}
const std::vector<double>& Params::numbers(const std::string& n) const {
  return get<std::vector<double>>(n, ParamType::numbers);
}

const RawValue& Params::yaml(const std::string& n) const {
  return *get<std::shared_ptr<const RawValue>>(n, ParamType::yaml);
}

void ParamProblems::add(std::string param, std::string message) {
  items_.push_back({std::move(param), std::move(message), std::nullopt});
}
void ParamProblems::add(std::string param, SourceLocation where, std::string message) {
  items_.push_back({std::move(param), std::move(message), std::move(where)});
}

}  // namespace plexus
