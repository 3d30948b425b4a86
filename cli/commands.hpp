// cli/commands.hpp — the subcommands of `plexus`, each returning its exit code.
//
// Every command takes its own arguments (after the command word) and throws UsageError for
// arguments it cannot accept; main() turns that into exit code 2.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "plexus/diagnostics.hpp"
#include "plexus/plugin_registry.hpp"
#include "plexus/version.hpp"

namespace plexus::cli {

struct GlobalOptions {
  std::vector<std::filesystem::path> plugin_paths;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

PluginRegistry load_registry(const GlobalOptions& global);

int run_command(const GlobalOptions& global, const std::vector<std::string>& args);
int validate_command(const GlobalOptions& global, const std::vector<std::string>& args);
int plugins_command(const GlobalOptions& global, const std::vector<std::string>& args);
int describe_command(const GlobalOptions& global, const std::vector<std::string>& args);
int graph_command(const GlobalOptions& global, const std::vector<std::string>& args);

}  // namespace plexus::cli
