// plexus/pipeline_config.hpp — a pipeline file as written, before it is checked against the
// stage contracts.
//
//   plexus::Diagnostics d;
//   plexus::PipelineConfig config = plexus::load_pipeline_config("pipelines/lola.yaml", d);
//   plexus::apply_override(config, "voxel.leaf=0.02", d);   // from `--set`
//   if (!d.ok()) { std::cerr << d.text(); return 1; }
//
// Reading resolves `extends:` (docs/architecture.md §4): base stages merge by id; a stage that
// keeps its `use:` has its params merged key by key and its inputs replaced port by port; a
// stage whose `use:` changes is replaced whole. Every value keeps the place it was written
// (1-based) and the folder that place's file is in, against which its input paths resolve.
// Duplicate keys and unknown keys are errors here; types and values are checked against the
// contracts by validate_pipeline() (pipeline.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plexus/diagnostics.hpp"

namespace plexus {

// A YAML value kept with its location: a scalar, a sequence of values, or a mapping.
struct RawValue {
  enum class Kind { null, scalar, sequence, mapping };
  Kind kind = Kind::null;
  std::string scalar;
  bool quoted = false;                                  // the scalar was written in quotes
  std::vector<RawValue> items;                          // sequence
  std::vector<std::pair<RawValue, RawValue>> entries;   // mapping, in written order
  SourceLocation where;

  std::string describe() const;  // for messages: 'abc', a list, a mapping
  std::string yaml() const;      // flow-style YAML text of the value
};

struct ParamSetting {
  RawValue value;
  SourceLocation key_where;
  std::filesystem::path base_dir;  // input paths resolve against it
  bool from_command_line = false;
};

// The suffix of a feedback edge's source, "STAGE.PORT@previous".
inline constexpr const char* kPreviousTick = "previous";

struct InputSetting {
  std::string stage;  // "source" of "source.cloud"
  std::string port;   // "cloud"
  // Written "dwa.twist@previous": a feedback edge, the output of the previous tick (empty on
  // the first), which does not order the two stages within a tick.
  bool previous_tick = false;
  SourceLocation where;      // the value, "source.cloud"
  SourceLocation key_where;  // the input port's name
};

struct StageConfig {
  std::string id;
  SourceLocation where;       // the stage's key
  std::string use;
  SourceLocation use_where;
  bool enabled = true;
  std::map<std::string, ParamSetting> params;
  std::map<std::string, InputSetting> inputs;
  SourceLocation inputs_where;
};

enum class OnError { stop, skip_frame };

struct PipelineConfig {
  std::filesystem::path file;  // the file that was loaded (absolute)
  std::string name;
  std::string doc;
  std::optional<int> threads;
  SourceLocation threads_where;
  std::optional<std::int64_t> frames;  // stop after this many frames (`--frames` wins)
  OnError on_error = OnError::stop;
  // The source whose frame's stamp is every tick's stamp (StageContext::tick_stamp): it runs
  // before the other sources, which read it. Empty: no clock, tick_stamp() is unset.
  std::string clock;
  SourceLocation clock_where;
  std::vector<StageConfig> stages;  // in the order written (bases first)
  int overrides = 0;                // `--set` arguments applied so far

  StageConfig* find_stage(const std::string& id);
  const StageConfig* find_stage(const std::string& id) const;
};

// Reads a pipeline file and its `extends:` chain. Problems go to `diagnostics`; the returned
// config holds what could be read.
PipelineConfig load_pipeline_config(const std::filesystem::path& file, Diagnostics& diagnostics);

// The same from YAML text; `name` stands for the file in messages, `base_dir` for its folder.
PipelineConfig parse_pipeline_config(const std::string& yaml, const std::string& name,
                                     const std::filesystem::path& base_dir,
                                     Diagnostics& diagnostics);

// Applies one `--set STAGE.PARAM=VALUE`; VALUE is YAML (`0.02`, `[0, 0, 1]`, `true`). Paths
// given this way resolve against the current directory. `threads=N`, `frames=N` and
// `on_error=...` set the pipeline's own keys.
void apply_override(PipelineConfig& config, const std::string& assignment,
                    Diagnostics& diagnostics);

// Parses a standalone YAML mapping of parameters (the StageHarness, tests), located as `name`.
std::map<std::string, ParamSetting> parse_param_mapping(const std::string& yaml,
                                                        const std::string& name,
                                                        const std::filesystem::path& base_dir,
                                                        Diagnostics& diagnostics);

}  // namespace plexus
