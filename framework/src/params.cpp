// Params: typed read access to validated parameter values.
#include "plexus/params.hpp"

#include <stdexcept>

namespace plexus {

Params::Params(std::string stage_type, std::map<std::string, ParamValue> values)
    : stage_type_(std::move(stage_type)), values_(std::move(values)) {}

bool Params::has(const std::string& name) const { return values_.count(name) != 0; }

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("stage type '" + stage_type_ + "' read parameter '" + name +
                           "', which has no value (not in its contract, or optional and unset)");
  return it->second;
}

namespace {
template <class T>
const T& get(const ParamValue& v, const std::string& type, const std::string& name,
             const char* wanted) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error("stage type '" + type + "' read parameter '" + name + "' as " + wanted +
                         ", which its contract does not declare");
}
}  // namespace

bool Params::boolean(const std::string& n) const { return get<bool>(at(n), stage_type_, n, "bool"); }
std::int64_t Params::integer(const std::string& n) const {
  return get<std::int64_t>(at(n), stage_type_, n, "int");
}
double Params::real(const std::string& n) const { return get<double>(at(n), stage_type_, n, "double"); }
const std::string& Params::string(const std::string& n) const {
  return get<std::string>(at(n), stage_type_, n, "string");
}
std::filesystem::path Params::path(const std::string& n) const {
  return get<std::string>(at(n), stage_type_, n, "path");
}
const std::vector<double>& Params::numbers(const std::string& n) const {
  return get<std::vector<double>>(at(n), stage_type_, n, "list of numbers");
}

}  // namespace plexus
