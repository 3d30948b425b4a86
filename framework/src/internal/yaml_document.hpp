// internal/yaml_document.hpp — YAML text to a located RawValue tree (yaml-cpp stays private).
//
// Marks become 1-based, each value names its file, and a key written twice in one mapping is
// an error (yaml-cpp alone keeps the first and drops the second without a word).
#pragma once

#include <string>

#include "plexus/diagnostics.hpp"
#include "plexus/pipeline_config.hpp"

namespace plexus::internal {

// `file` names the text in locations; `line_offset`/`column_offset` shift every mark (a value
// parsed out of a `--set` argument is located inside that argument).
RawValue parse_yaml(const std::string& text, const std::string& file, Diagnostics& diagnostics,
                    int line_offset = 0, int column_offset = 0);

}  // namespace plexus::internal
