// YAML documents: yaml-cpp nodes turned into located RawValues, duplicate keys refused.
#include "internal/yaml_document.hpp"

#include <set>

#include <yaml-cpp/yaml.h>

namespace plexus::internal {
namespace {

struct Converter {
  const std::string& file;
  Diagnostics& diagnostics;
  int line_offset;
  int column_offset;

  SourceLocation where(const YAML::Mark& m) const {
    // yaml-cpp marks are 0-based; column offsets apply on the first line only.
    const int line = m.line + 1;
    return {file, line + line_offset, m.column + 1 + (line == 1 ? column_offset : 0)};
  }

  RawValue convert(const YAML::Node& node) const {
    RawValue v;
    v.where = where(node.Mark());
    switch (node.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        v.kind = RawValue::Kind::null;
        break;
      case YAML::NodeType::Scalar:
        v.kind = RawValue::Kind::scalar;
        v.scalar = node.Scalar();
        v.quoted = node.Tag() == "!";
        break;
      case YAML::NodeType::Sequence:
        v.kind = RawValue::Kind::sequence;
        for (const auto& item : node) v.items.push_back(convert(item));
        break;
      case YAML::NodeType::Map: {
        v.kind = RawValue::Kind::mapping;
        std::map<std::string, SourceLocation> seen;
        for (auto it = node.begin(); it != node.end(); ++it) {
          RawValue key = convert(it->first);
          if (key.kind == RawValue::Kind::scalar) {
            auto [first, inserted] = seen.emplace(key.scalar, key.where);
            if (!inserted) {
              diagnostics.error(key.where, "duplicate key '" + key.scalar +
                                               "' (first written at " + first->second.str() +
                                               ")");
              continue;
            }
          }
          v.entries.emplace_back(std::move(key), convert(it->second));
        }
        break;
      }
    }
    return v;
  }
};

}  // namespace

RawValue parse_yaml(const std::string& text, const std::string& file, Diagnostics& diagnostics,
                    int line_offset, int column_offset) {
  Converter converter{file, diagnostics, line_offset, column_offset};
  try {
    return converter.convert(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    diagnostics.error(converter.where(e.mark), "invalid YAML: " + e.msg);
  }
  return {};
}

}  // namespace plexus::internal
