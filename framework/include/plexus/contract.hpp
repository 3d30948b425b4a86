// plexus/contract.hpp — what a stage type declares about itself, in one static place.
//
// Everything user-facing is generated from a contract: validation of pipeline files,
// `plexus describe`, docs/stages.md. A stage type returns its contract from a static function:
//
//   static plexus::StageContract contract() {
//     using plexus::ParamSpec;
//     return plexus::ContractBuilder("voxel_grid", plexus::StageKind::filter)
//         .doc("Replaces the points of each cubic voxel by their centroid.")
//         .input<plexus::Cloud>("cloud", "points to downsample")
//         .optional_input<plexus::Labels>("labels", "per-point labels, carried by majority vote")
//         .output<plexus::Cloud>("cloud", "one point per occupied voxel")
//         .param(ParamSpec::real("leaf", 0.01).unit("m").range(1e-4, 100.0).doc("voxel edge"))
//         .build();
//   }
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "plexus/port_type.hpp"

namespace plexus {

enum class StageKind { source, filter, segmenter, approximator, tracker, sink, planner };
const char* to_string(StageKind kind);

enum class ParamType { boolean, integer, real, string, path, choice, numbers };
const char* to_string(ParamType type);

// The shortest text that reads back as `value`, integers without exponent ("10000", "0.01").
std::string format_number(double value);

// Whether a path parameter names something to read (resolved against the pipeline file's
// folder) or something to write (resolved under the run's output folder).
enum class PathRole { input, output };

// A parameter's value once validated. Paths are stored as absolute path strings.
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::string;
  PathRole path_role = PathRole::input;
  std::optional<ParamValue> default_value;  // none: absent unless given (or required)
  bool is_required = false;
  std::string unit_symbol;
  std::optional<double> min, max;           // inclusive; for numbers, applies to each element
  std::optional<std::size_t> list_size;     // numbers only: exact element count
  std::vector<std::string> choices;         // choice only
  std::string doc_text;

  static ParamSpec boolean(std::string name, bool default_value);
  static ParamSpec integer(std::string name, std::int64_t default_value);
  static ParamSpec integer(std::string name);
  static ParamSpec real(std::string name, double default_value);
  static ParamSpec real(std::string name);
  static ParamSpec string(std::string name, std::string default_value);
  static ParamSpec string(std::string name);
  static ParamSpec input_path(std::string name);
  static ParamSpec output_path(std::string name, std::string default_value);
  static ParamSpec choice(std::string name, std::string default_value,
                          std::vector<std::string> choices);
  static ParamSpec numbers(std::string name, std::vector<double> default_value);
  static ParamSpec numbers(std::string name);

  ParamSpec& unit(std::string symbol) { unit_symbol = std::move(symbol); return *this; }
  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& at_least(double lo) { min = lo; return *this; }
  ParamSpec& at_most(double hi) { max = hi; return *this; }
  ParamSpec& size(std::size_t n) { list_size = n; return *this; }
  ParamSpec& required() { is_required = true; default_value.reset(); return *this; }
  ParamSpec& doc(std::string text) { doc_text = std::move(text); return *this; }
};

struct PortSpec {
  std::string name;
  std::string type;   // registered port type name, e.g. "Cloud"
  bool required = true;
  std::string doc;
};

struct StageContract {
  std::string name;   // the stage type, used after `use:` in pipeline files
  StageKind kind = StageKind::filter;
  std::string doc;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;

  const PortSpec* find_input(const std::string& port) const;
  const PortSpec* find_output(const std::string& port) const;
  const ParamSpec* find_param(const std::string& param) const;
};

class ContractBuilder {
 public:
  ContractBuilder(std::string name, StageKind kind);

  ContractBuilder& doc(std::string text);
  template <class T>
  ContractBuilder& input(std::string port, std::string doc) {
    return add_input(std::move(port), PortTypeName<T>::value, true, std::move(doc));
  }
  template <class T>
  ContractBuilder& optional_input(std::string port, std::string doc) {
    return add_input(std::move(port), PortTypeName<T>::value, false, std::move(doc));
  }
  template <class T>
  ContractBuilder& output(std::string port, std::string doc) {
    return add_output(std::move(port), PortTypeName<T>::value, std::move(doc));
  }
  ContractBuilder& param(ParamSpec spec);

  // Checks the contract itself (unique port and parameter names, defaults inside their
  // range, sources without inputs) and throws std::logic_error naming the stage type.
  StageContract build() const;

  ContractBuilder& add_input(std::string port, std::string type, bool required, std::string doc);
  ContractBuilder& add_output(std::string port, std::string type, std::string doc);

 private:
  StageContract contract_;
};

}  // namespace plexus
