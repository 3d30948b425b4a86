// cli/commands.hpp — the subcommands of `plexus`, each returning its exit code.
//
// Every command takes its own arguments (after the command word) and throws UsageError for
// arguments it cannot accept; main() turns that into exit code 2.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "plexus/diagnostics.hpp"
#include "plexus/executor.hpp"
#include "plexus/pipeline.hpp"
#include "plexus/plugin_registry.hpp"
#include "plexus/version.hpp"

namespace plexus::cli {

// The exit code of a run stopped by Ctrl-C after flushing its sinks: 128 + SIGINT, as a shell
// reports a process the signal ended, so `plexus run … && next` does not go on.
constexpr int kExitInterrupted = 130;

struct GlobalOptions {
  std::vector<std::filesystem::path> plugin_paths;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

PluginRegistry load_registry(const GlobalOptions& global);

// Shared by the commands that run pipelines.
std::string pipeline_name(const PipelineConfig& config);  // `pipeline:` or the file's stem
std::int64_t parse_count(const std::string& text, const std::string& option, std::int64_t min);
void write_file(const std::filesystem::path& path, const std::string& text);  // whole or not at all
// Reads, overrides and validates; prints the diagnostics and returns nullopt when invalid.
std::optional<ValidatedPipeline> load_pipeline(const PluginRegistry& registry,
                                               const std::string& file,
                                               const std::vector<std::string>& sets,
                                               const std::optional<std::string>& out_dir);
// Writes the resolved pipeline and versions into the output folder, runs it (progress line on
// a terminal, Ctrl-C stops after the current frame); nullopt when a stage failed to configure.
std::optional<RunReport> execute_pipeline(const PluginRegistry& registry,
                                          const ValidatedPipeline& pipeline,
                                          std::int64_t max_frames, bool quiet);

int run_command(const GlobalOptions& global, const std::vector<std::string>& args);
int validate_command(const GlobalOptions& global, const std::vector<std::string>& args);
int plugins_command(const GlobalOptions& global, const std::vector<std::string>& args);
int describe_command(const GlobalOptions& global, const std::vector<std::string>& args);
int graph_command(const GlobalOptions& global, const std::vector<std::string>& args);
int compare_command(const GlobalOptions& global, const std::vector<std::string>& args);

}  // namespace plexus::cli
