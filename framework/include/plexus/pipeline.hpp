// plexus/pipeline.hpp — a pipeline checked against the stage contracts, ready to run.
//
//   plexus::Diagnostics d;
//   auto config = plexus::load_pipeline_config(file, d);
//   plexus::ValidatedPipeline pipeline = plexus::validate_pipeline(config, registry, {out_dir}, d);
//   if (!d.ok()) { std::cerr << d.text(); return 1; }   // every problem, each FILE:LINE:COL
//
// Validation (docs/architecture.md §4; as MediaPipe's ValidatedGraphConfig does) reports all
// problems at once: unknown stage type or parameter (with did-you-mean, and with the libraries
// that failed to load when a type is missing), wrong value type, out of range, unknown port,
// port type mismatch, a required input left unconnected, an input from a disabled stage, a
// cycle (naming its stages; a feedback edge, STAGE.PORT@previous, closes no cycle, but it must
// feed an optional input, since it is empty on the first tick; a source's inputs are all
// feedback edges, since the sources run first). Disabled stages are dropped; the rest come out in topological
// order (ties in the order written).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plexus/diagnostics.hpp"
#include "plexus/params.hpp"
#include "plexus/pipeline_config.hpp"
#include "plexus/plugin_registry.hpp"

namespace plexus {

struct Connection {
  std::size_t stage = 0;  // index into ValidatedPipeline::stages
  std::size_t port = 0;   // index into that stage's contract outputs
  // A feedback edge (STAGE.PORT@previous): the value that port had at the end of the previous
  // tick, empty on the first; it does not order the stages within a tick.
  bool previous_tick = false;
};

struct ValidatedStage {
  std::string id;
  const RegisteredStage* type = nullptr;
  Params params;
  std::vector<std::optional<Connection>> inputs;  // one per contract input, in contract order
  std::size_t config_index = 0;                   // into ValidatedPipeline::config.stages
};

struct ValidateOptions {
  std::filesystem::path output_dir;  // output paths resolve under it (absolute)
};

struct ValidatedPipeline {
  PipelineConfig config;
  std::vector<ValidatedStage> stages;  // topological order
  int threads = 1;
  std::filesystem::path output_dir;

  std::optional<std::size_t> index_of(const std::string& stage_id) const;
  // The fully resolved pipeline as YAML: after `extends:` and `--set`, every parameter with
  // its value (defaults included, paths absolute).
  std::string resolved_yaml() const;
};

ValidatedPipeline validate_pipeline(const PipelineConfig& config, const PluginRegistry& registry,
                                    const ValidateOptions& options, Diagnostics& diagnostics);

// Checks one stage's parameter settings against its contract and returns the values
// (defaults filled in, paths resolved). `who` prefixes messages ("stage 'voxel' (voxel_grid)").
Params validate_params(const StageContract& contract,
                       const std::map<std::string, ParamSetting>& settings,
                       const std::filesystem::path& output_dir, const std::string& who,
                       const SourceLocation& stage_where, Diagnostics& diagnostics);

}  // namespace plexus
