// plexus/params.hpp — a stage's validated parameter values, as configure() receives them.
//
//   void configure(const plexus::Params& p) override {
//     leaf_ = p.real("leaf");                 // metres, already range-checked
//     if (p.has("poses")) poses_ = p.path("poses");
//   }
//
// Every value has been checked against the contract before configure() runs, so the
// accessors only throw std::logic_error for a programming mistake: asking for a parameter the
// contract does not declare, or as the wrong type.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "plexus/contract.hpp"

namespace plexus {

class Params {
 public:
  Params() = default;
  Params(std::string stage_type, std::map<std::string, ParamValue> values);

  bool has(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  double real(const std::string& name) const;
  const std::string& string(const std::string& name) const;  // string and choice parameters
  std::filesystem::path path(const std::string& name) const; // absolute
  const std::vector<double>& numbers(const std::string& name) const;

  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::string stage_type_;
  std::map<std::string, ParamValue> values_;
};

}  // namespace plexus
