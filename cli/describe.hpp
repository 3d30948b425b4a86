// cli/describe.hpp — stage contracts rendered for people (text, Markdown) and programs (JSON).
//
//   std::cout << describe_text(stage);           // plexus describe voxel_grid
//   std::cout << stages_markdown(registry);      // plexus describe --all --markdown > docs/stages.md
#pragma once

#include <string>

#include "plexus/plugin_registry.hpp"

namespace plexus::cli {

std::string describe_text(const RegisteredStage& stage);
std::string describe_json(const RegisteredStage& stage);
std::string describe_markdown(const RegisteredStage& stage);
std::string stages_markdown(const PluginRegistry& registry);  // every stage type, one page
std::string contract_json_value(const RegisteredStage& stage);

}  // namespace plexus::cli
