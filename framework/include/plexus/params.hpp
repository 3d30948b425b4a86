// plexus/params.hpp — a stage's validated parameter values, as configure() receives them.
//
//   void configure(const plexus::Params& p) override {
//     leaf_ = p.real("leaf");                 // metres, already range-checked
//     if (p.has("poses")) poses_ = p.path("poses");
//     for (const plexus::RawValue& chain : p.yaml("chains").items) read_chain(chain);
//   }
//
// Every value has been checked against the contract before configure() runs, so the
// accessors only throw for a programming mistake in the plugin — asking for a parameter the
// contract does not declare, as another type than declared, or an optional one that is unset
// without has() — and that is a plexus::PluginBug, reported against the plugin library, not
// against the pipeline file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plexus/contract.hpp"
#include "plexus/diagnostics.hpp"
#include "plexus/error.hpp"
#include "plexus/pipeline_config.hpp"

namespace plexus {

class Params {
 public:
  Params() = default;
  // `declared`: the type of every parameter of the contract, set or not.
  Params(std::string stage_type, std::map<std::string, ParamValue> values,
         std::map<std::string, ParamType> declared);

  bool has(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  double real(const std::string& name) const;
  const std::string& string(const std::string& name) const;  // string and choice parameters
  std::filesystem::path path(const std::string& name) const; // absolute
  const std::vector<double>& numbers(const std::string& name) const;
  // A yaml parameter's node as written, every part with its place (RawValue::where).
  const RawValue& yaml(const std::string& name) const;

  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  template <class T>
  const T& get(const std::string& name, ParamType wanted) const;

  std::string stage_type_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, ParamType> declared_;
};

// A ParamError at a place inside a yaml parameter's value (a list's third row, a misspelt
// key): validation and configure() report it at `where`, not at the parameter as a whole.
//
//   if (row.kind != plexus::RawValue::Kind::mapping)
//     throw plexus::ParamValueError("chains", row.where, "a row is a mapping {d, a, alpha, theta_offset}");
class ParamValueError : public ParamError {
 public:
  ParamValueError(std::string param, SourceLocation where, const std::string& message)
      : ParamError(std::move(param), message), where_(std::move(where)) {}
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

// What a contract's check() reports: one problem per contradiction, each naming the parameter
// whose value to point at (the one to change).
//
//   .check([](const plexus::Params& p, plexus::ParamProblems& problems) {
//     if (p.real("lo") >= p.real("hi"))
//       problems.add("hi", "must be greater than lo (" + plexus::format_number(p.real("lo")) + ")");
//   })
class ParamProblems {
 public:
  struct Problem {
    std::string param;
    std::string message;
    std::optional<SourceLocation> where;  // inside a yaml value; else at the parameter
  };
  void add(std::string param, std::string message);
  void add(std::string param, SourceLocation where, std::string message);
  const std::vector<Problem>& items() const { return items_; }

 private:
  std::vector<Problem> items_;
};

// A check made of the code that reads the parameters the way configure() does and throws a
// ParamError at the first contradiction: the rule is written once and `plexus validate` runs
// it too.
//
//   .check(plexus::check_by_throwing([](const plexus::Params& p) { read_options(p); }))
template <class Read>
ParamCheck check_by_throwing(Read read) {
  return [read](const Params& params, ParamProblems& problems) {
    try {
      read(params);
    } catch (const ParamValueError& e) {
      problems.add(e.param(), e.where(), e.what());
    } catch (const ParamError& e) {
      problems.add(e.param(), e.what());
    }
  };
}

}  // namespace plexus
