// plexus/contract.hpp — what a stage type declares about itself, in one static place.
//
// Everything user-facing is generated from a contract: validation of pipeline files,
// `plexus describe`, docs/stages.md. A stage type returns its contract from a static function:
//
//   static plexus::StageContract contract() {
//     using plexus::ParamSpec;
//     namespace property = plexus::property;
//     return plexus::ContractBuilder("voxel_grid", plexus::StageKind::filter)
//         .doc("Replaces the points of each cubic voxel by their centroid.")
//         .input<plexus::Cloud>("cloud", "points to downsample")
//         .optional_input<plexus::Labels>("labels", "per-point labels, carried by majority vote")
//         .output<plexus::Cloud>("cloud", "one point per occupied voxel")
//             .has(property::organized, "no")            // what the values are, statically
//             .has_like(property::frame, "cloud")        // the input cloud's frame
//         .param(ParamSpec::real("leaf", 0.01).unit("m").range(1e-4, 100.0).doc("voxel edge"))
//         .build();
//   }
//
// Beyond types, a contract says what `plexus validate` can know before any frame runs
// (docs/architecture.md §3): an output that exists only with some parameters (`only_when`),
// properties of an output's values (`has`: organized or not, the frame they are in) and what
// an input needs of them (`needs`), and a `check` of the parameters taken together (a band
// whose lower bound lies above its upper one). Whatever depends on the data (a file's fields)
// stays unknown here and is checked by the stage at run time.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "plexus/frames.hpp"
#include "plexus/port_type.hpp"

namespace plexus {

class Params;
class ParamProblems;
struct RawValue;  // plexus/pipeline_config.hpp

enum class StageKind { source, filter, segmenter, approximator, tracker, sink, planner };
const char* to_string(StageKind kind);

// `yaml`: a nested value (lists of mappings, say) kept as written, each part with its
// FILE:LINE:COL, for the stage to read itself (Params::yaml); see ParamValueError.
enum class ParamType { boolean, integer, real, string, path, choice, numbers, yaml };
const char* to_string(ParamType type);

// The shortest text that reads back as `value`, integers without exponent ("10000", "0.01").
std::string format_number(double value);

// Whether a path parameter names something to read (resolved against the pipeline file's
// folder) or something to write (resolved under the run's output folder).
enum class PathRole { input, output };
// What an input path names; validation checks it exists as that before anything runs, and
// refuses FIFOs, devices and sockets (they would block or never end).
enum class PathKind {
  file,    // a regular file
  folder,  // a folder
  glob,    // a folder, a file, or a glob on the file name in an existing folder (data/*.pcd)
};

// A parameter's value once validated. Paths are stored as absolute path strings; a yaml
// parameter's value is the node as written.
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::shared_ptr<const RawValue>>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::string;
  PathRole path_role = PathRole::input;
  PathKind path_kind = PathKind::file;      // input paths only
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
  // A nested YAML value the stage reads itself; it has no default (optional or required).
  static ParamSpec yaml(std::string name);

  ParamSpec& unit(std::string symbol) { unit_symbol = std::move(symbol); return *this; }
  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& at_least(double lo) { min = lo; return *this; }
  ParamSpec& at_most(double hi) { max = hi; return *this; }
  ParamSpec& size(std::size_t n) { list_size = n; return *this; }
  ParamSpec& required() { is_required = true; default_value.reset(); return *this; }
  ParamSpec& folder() { path_kind = PathKind::folder; return *this; }  // input paths
  ParamSpec& glob() { path_kind = PathKind::glob; return *this; }      // input paths
  ParamSpec& doc(std::string text) { doc_text = std::move(text); return *this; }
};

// The port properties the framework's stages declare. A property is an open name with a text
// value; plugins may use names of their own.
namespace property {
// "yes": the cloud keeps its sensor's width x height grid (NaN where there was no return);
// "no": an unordered list of points.
inline constexpr const char* organized = "organized";
// The frame the values are expressed in: "camera", "world", "odom", a robot's base, ...
inline constexpr const char* frame = "frame";
// A Pose's child frame: the sensor (or body) it places in `frame`.
inline constexpr const char* sensor_frame = "sensor_frame";
}  // namespace property

// What an output port says about one property of its values, before anything runs.
struct PortProperty {
  enum class Source {
    fixed,       // always `value`
    like_input,  // the same as property `input_property` of input port `value`
    param,       // the value of string parameter `value`
  };
  std::string name;
  Source source = Source::fixed;
  std::string value;
  std::string input_property;  // like_input only
};

// What an input port needs of one property of the values connected to it.
struct PropertyNeed {
  std::string name;
  std::string value;  // the value needed, or, with `same_as_input`, empty
  std::string same_as_input;      // ... or equal to property `same_as_property` of this input
  std::string same_as_property;
};

// One alternative of an output's existence: parameter `param` has a value (set, or by
// default), or, with `equals`, that value (written as describe() prints it).
struct ParamCondition {
  std::string param;
  std::optional<std::string> equals;
};

struct PortSpec {
  std::string name;
  std::string type;   // registered port type name, e.g. "Cloud"
  bool required = true;
  std::string doc;
  std::vector<PortProperty> properties;  // outputs: what the values are
  std::vector<PropertyNeed> needs;       // inputs: what the values must be
  // Outputs: empty when the port always carries a value (or may, depending on the data);
  // otherwise it carries one only while one of these holds.
  std::vector<ParamCondition> only_when;

  const PortProperty* find_property(const std::string& property) const;
};

// The parameters of one stage taken together, before anything runs: a check adds a problem
// per contradiction, naming the parameter to point at (see ParamProblems in params.hpp).
using ParamCheck = std::function<void(const Params&, ParamProblems&)>;

struct StageContract {
  std::string name;   // the stage type, used after `use:` in pipeline files
  StageKind kind = StageKind::filter;
  std::string doc;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  std::vector<ParamCheck> checks;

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

  // Of the input declared last: its values must have `property` = `value`, or the same value
  // as `other_property` of input `other_input`.
  ContractBuilder& needs(const std::string& property, std::string value);
  ContractBuilder& needs_same(const std::string& property, std::string other_input,
                              std::string other_property);
  // Of the output declared last: its values have `property` = `value`; or that property (or
  // `input_property`) of input `input`; or the value of string parameter `param`.
  ContractBuilder& has(const std::string& property, std::string value);
  ContractBuilder& has_like(const std::string& property, std::string input,
                            std::string input_property = "");
  ContractBuilder& has_from_param(const std::string& property, std::string param);
  // Of the output declared last: it carries values only when `param` has a value (or that
  // value); several calls are alternatives.
  ContractBuilder& only_when_set(std::string param);
  ContractBuilder& only_when(std::string param, std::string value);

  // A check of the parameters taken together; `plexus validate` runs it (see ParamCheck).
  ContractBuilder& check(ParamCheck check);

  // Checks the contract itself (unique port and parameter names, defaults inside their
  // range, sources without inputs, properties and conditions naming ports and parameters that
  // exist) and throws std::logic_error naming the stage type.
  StageContract build() const;

  ContractBuilder& add_input(std::string port, std::string type, bool required, std::string doc);
  ContractBuilder& add_output(std::string port, std::string type, std::string doc);

 private:
  PortSpec& last(bool input, const char* method);
  void check_properties(const std::string& who) const;

  StageContract contract_;
  enum class Last { none, input, output } last_ = Last::none;
};

// Text of a parameter value as describe and messages print it: 0.01, true, [0, 0, 1], camera.
std::string format_value(const ParamValue& value);
// "[0.5, inf] m" — a parameter's range with its unit; "" when it has none.
std::string format_range(const ParamSpec& spec);
// "only when `poses` is set or `format` is lepp3"; "" for an output that always exists.
std::string condition_text(const std::vector<ParamCondition>& when);
// What a port says beyond its type, for describe and the docs: an output's properties and
// condition ("organized = no; frame = as input 'cloud'"), an input's needs ("needs organized
// = yes"); "" when it says nothing more.
std::string port_facts_text(const PortSpec& port);

}  // namespace plexus
