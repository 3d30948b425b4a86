// Pipeline files: reading, `extends:` merging and `--set` overrides (docs/architecture.md §4).
#include "plexus/pipeline_config.hpp"

#include <set>

#include "internal/yaml_document.hpp"
#include "plexus/text_file.hpp"

namespace plexus {

namespace fs = std::filesystem;

std::string RawValue::describe() const {
  switch (kind) {
    case Kind::null: return "nothing";
    case Kind::scalar: return "'" + scalar + "'";
    case Kind::sequence: return "a list";
    case Kind::mapping: return "a mapping";
  }
  return "?";
}

namespace {
std::string quote_scalar(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string RawValue::yaml() const {
  switch (kind) {
    case Kind::null: return "null";
    case Kind::scalar: return quoted ? quote_scalar(scalar) : scalar;
    case Kind::sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i].yaml();
      return s + "]";
    }
    case Kind::mapping: {
      std::string s = "{";
      for (std::size_t i = 0; i < entries.size(); ++i)
        s += (i ? ", " : "") + entries[i].first.yaml() + ": " + entries[i].second.yaml();
      return s + "}";
    }
  }
  return "null";
}

StageConfig* PipelineConfig::find_stage(const std::string& id) {
  for (auto& s : stages)
    if (s.id == id) return &s;
  return nullptr;
}
const StageConfig* PipelineConfig::find_stage(const std::string& id) const {
  return const_cast<PipelineConfig*>(this)->find_stage(id);
}

namespace {

// Far beyond any real pipeline; a larger file is not one.
constexpr std::size_t kMaxPipelineFileBytes = 4 << 20;

// A stage as one file writes it; merging with a base file's stage decides what it becomes.
struct StagePatch {
  StageConfig stage;
  bool use_written = false;
  std::optional<bool> enabled;
};

struct FileContent {
  PipelineConfig config;            // name, doc, threads, on_error as written in this file
  bool name_written = false, doc_written = false, on_error_written = false;
  std::vector<StagePatch> stages;
  std::optional<std::pair<std::string, SourceLocation>> extends;
};

const std::vector<std::string> kTopKeys = {"pipeline", "doc",      "extends", "threads",
                                           "frames",   "on_error", "clock",   "stages"};
const std::vector<std::string> kStageKeys = {"use", "params", "inputs", "enabled", "doc"};

bool scalar_to_bool(const RawValue& v, bool& out) {
  if (v.kind != RawValue::Kind::scalar || v.quoted) return false;
  static const std::set<std::string> yes = {"true", "True", "TRUE", "yes", "on"};
  static const std::set<std::string> no = {"false", "False", "FALSE", "no", "off"};
  if (yes.count(v.scalar)) { out = true; return true; }
  if (no.count(v.scalar)) { out = false; return true; }
  return false;
}

std::optional<std::string> expect_string(const RawValue& v, const std::string& what,
                                         Diagnostics& d) {
  if (v.kind != RawValue::Kind::scalar) {
    d.error(v.where, what + " must be a string, not " + v.describe());
    return std::nullopt;
  }
  return v.scalar;
}

void parse_on_error(const RawValue& v, OnError& out, Diagnostics& d) {
  if (v.kind == RawValue::Kind::scalar && v.scalar == "stop") out = OnError::stop;
  else if (v.kind == RawValue::Kind::scalar && v.scalar == "skip_frame") out = OnError::skip_frame;
  else
    d.error(v.where, "'on_error' must be 'stop' or 'skip_frame', not " + v.describe() +
                         did_you_mean(v.scalar, {"stop", "skip_frame"}));
}

void parse_clock(const RawValue& v, PipelineConfig& c, Diagnostics& d) {
  if (auto id = expect_string(v, "'clock'", d)) {
    if (id->empty()) {
      d.error(v.where, "'clock' must name a source stage, not ''");
      return;
    }
    c.clock = *id;
    c.clock_where = v.where;
  }
}

void parse_threads(const RawValue& v, PipelineConfig& c, Diagnostics& d) {
  try {
    std::size_t used = 0;
    const int n = v.kind == RawValue::Kind::scalar ? std::stoi(v.scalar, &used) : 0;
    if (used != v.scalar.size() || n < 1 || n > 256) throw std::invalid_argument("");
    c.threads = n;
    c.threads_where = v.where;
  } catch (const std::exception&) {
    d.error(v.where, "'threads' must be an integer from 1 to 256, not " + v.describe());
  }
}

void parse_frames(const RawValue& v, PipelineConfig& c, Diagnostics& d) {
  try {
    std::size_t used = 0;
    const long long n = v.kind == RawValue::Kind::scalar ? std::stoll(v.scalar, &used) : 0;
    if (used != v.scalar.size() || n < 1) throw std::invalid_argument("");
    c.frames = n;
  } catch (const std::exception&) {
    d.error(v.where, "'frames' must be an integer >= 1, not " + v.describe());
  }
}

void parse_inputs(const RawValue& v, StageConfig& s, Diagnostics& d) {
  s.inputs_where = v.where;
  if (v.kind != RawValue::Kind::mapping) {
    d.error(v.where, "stage '" + s.id + "': 'inputs' must be a mapping port: stage.port, not " +
                         v.describe());
    return;
  }
  for (const auto& [key, value] : v.entries) {
    InputSetting in;
    in.where = value.where;
    in.key_where = key.where;
    std::string text = value.kind == RawValue::Kind::scalar ? value.scalar : std::string();
    const auto at = text.find('@');
    if (at != std::string::npos) {
      const std::string suffix = text.substr(at + 1);
      if (suffix != kPreviousTick) {
        d.error(value.where, "stage '" + s.id + "': input '" + key.scalar + "': unknown '@" +
                                 suffix + "' in " + value.describe() + "; the one suffix is @" +
                                 kPreviousTick + " (the output of the previous tick, a "
                                 "feedback edge: STAGE.PORT@" + kPreviousTick + ")");
        continue;
      }
      in.previous_tick = true;
      text.resize(at);
    }
    const auto dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
      d.error(value.where, "stage '" + s.id + "': input '" + key.scalar +
                               "' must name an output as STAGE.PORT (e.g. source.cloud), or "
                               "STAGE.PORT@previous for the previous tick's, not " +
                               value.describe());
      continue;
    }
    in.stage = text.substr(0, dot);
    in.port = text.substr(dot + 1);
    s.inputs[key.scalar] = in;
  }
}

void parse_params(const RawValue& v, StageConfig& s, const fs::path& base_dir, Diagnostics& d) {
  if (v.kind == RawValue::Kind::null) return;
  if (v.kind != RawValue::Kind::mapping) {
    d.error(v.where, "stage '" + s.id + "': 'params' must be a mapping, not " + v.describe());
    return;
  }
  for (const auto& [key, value] : v.entries) {
    s.params[key.scalar] = ParamSetting{value, key.where, base_dir, false};
  }
}

StagePatch parse_stage(const RawValue& key, const RawValue& body, const fs::path& base_dir,
                       Diagnostics& d) {
  StagePatch patch;
  StageConfig& s = patch.stage;
  s.id = key.scalar;
  s.where = key.where;
  if (body.kind != RawValue::Kind::mapping) {
    d.error(body.kind == RawValue::Kind::null ? key.where : body.where,
            "stage '" + s.id + "' must be a mapping with 'use:', 'params:', 'inputs:'");
    return patch;
  }
  for (const auto& [k, v] : body.entries) {
    if (k.scalar == "use") {
      patch.use_written = true;
      s.use_where = v.where;
      if (auto use = expect_string(v, "stage '" + s.id + "': 'use'", d)) {
        s.use = *use;
        if (use->empty())
          d.error(v.where, "stage '" + s.id + "': 'use' is empty: which stage type? "
                           "(`plexus plugins` lists them)");
      }
    } else if (k.scalar == "params") {
      parse_params(v, s, base_dir, d);
    } else if (k.scalar == "inputs") {
      parse_inputs(v, s, d);
    } else if (k.scalar == "enabled") {
      bool on = true;
      if (scalar_to_bool(v, on)) patch.enabled = on;
      else d.error(v.where, "stage '" + s.id + "': 'enabled' must be true or false, not " +
                                v.describe());
    } else if (k.scalar == "doc") {
      expect_string(v, "stage '" + s.id + "': 'doc'", d);
    } else {
      d.error(k.where, "stage '" + s.id + "': unknown key '" + k.scalar + "'" +
                           did_you_mean(k.scalar, kStageKeys) +
                           "; a stage has use, params, inputs, enabled, doc");
    }
  }
  return patch;
}

FileContent parse_file(const RawValue& root, const std::string& name, const fs::path& base_dir,
                       Diagnostics& d) {
  FileContent content;
  if (root.kind != RawValue::Kind::mapping) {
    d.error(root.kind == RawValue::Kind::null ? SourceLocation{name, 1, 1} : root.where,
            "a pipeline file must be a mapping with 'pipeline:' and 'stages:'");
    return content;
  }
  bool has_stages = false;
  for (const auto& [k, v] : root.entries) {
    const std::string& key = k.scalar;
    if (key == "pipeline") {
      if (auto s = expect_string(v, "'pipeline'", d)) content.config.name = *s;
      content.name_written = true;
    } else if (key == "doc") {
      if (auto s = expect_string(v, "'doc'", d)) content.config.doc = *s;
      content.doc_written = true;
    } else if (key == "extends") {
      if (auto s = expect_string(v, "'extends'", d)) content.extends = {{*s, v.where}};
    } else if (key == "threads") {
      parse_threads(v, content.config, d);
    } else if (key == "frames") {
      parse_frames(v, content.config, d);
    } else if (key == "on_error") {
      parse_on_error(v, content.config.on_error, d);
      content.on_error_written = true;
    } else if (key == "clock") {
      parse_clock(v, content.config, d);
    } else if (key == "stages") {
      has_stages = true;
      if (v.kind != RawValue::Kind::mapping) {
        d.error(v.where, "'stages' must be a mapping of stage ids to stages, not " +
                             v.describe());
        continue;
      }
      for (const auto& [sk, sv] : v.entries) {
        if (sk.kind != RawValue::Kind::scalar || sk.scalar.empty() ||
            sk.scalar.find_first_of(". =") != std::string::npos) {
          d.error(sk.where, "a stage id must be a non-empty name without '.', '=' or spaces");
          continue;
        }
        content.stages.push_back(parse_stage(sk, sv, base_dir, d));
      }
    } else {
      d.error(k.where, "unknown key '" + key + "'" + did_you_mean(key, kTopKeys) +
                           "; a pipeline file has pipeline, doc, extends, threads, frames, "
                           "on_error, clock, stages");
    }
  }
  if (!has_stages && !content.extends)
    d.error({name, 1, 1}, "the pipeline has no 'stages:'");
  return content;
}

StageConfig finalize(StagePatch patch, Diagnostics& d) {
  if (!patch.use_written)
    d.error(patch.stage.where, "stage '" + patch.stage.id + "' has no 'use:' (which stage type?)");
  if (patch.enabled) patch.stage.enabled = *patch.enabled;
  return std::move(patch.stage);
}

void merge_into(PipelineConfig& base, FileContent&& derived, Diagnostics& d) {
  if (derived.name_written) base.name = derived.config.name;
  if (derived.doc_written) base.doc = derived.config.doc;
  if (derived.config.threads) {
    base.threads = derived.config.threads;
    base.threads_where = derived.config.threads_where;
  }
  if (derived.config.frames) base.frames = derived.config.frames;
  if (derived.on_error_written) base.on_error = derived.config.on_error;
  if (!derived.config.clock.empty()) {
    base.clock = derived.config.clock;
    base.clock_where = derived.config.clock_where;
  }
  for (auto& patch : derived.stages) {
    StageConfig* existing = base.find_stage(patch.stage.id);
    if (!existing) {
      base.stages.push_back(finalize(std::move(patch), d));
      continue;
    }
    if (patch.use_written && patch.stage.use != existing->use) {
      // A changed `use:` replaces the stage whole: the base's params belong to another type.
      *existing = finalize(std::move(patch), d);
      continue;
    }
    existing->where = patch.stage.where;
    for (auto& [k, v] : patch.stage.params) existing->params[k] = std::move(v);
    for (auto& [k, v] : patch.stage.inputs) existing->inputs[k] = std::move(v);
    if (patch.enabled) existing->enabled = *patch.enabled;
  }
}

PipelineConfig load_chain(const fs::path& file, std::vector<fs::path>& chain, Diagnostics& d,
                          const SourceLocation& referenced_at) {
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(file), ec);
  for (const auto& f : chain)
    if (f == absolute) {
      d.error(referenced_at, "'extends' makes a cycle: " + absolute.string() +
                                 " extends itself through its bases");
      return {};
    }
  std::string text;
  try {
    text = read_input_file(absolute, kMaxPipelineFileBytes);
  } catch (const Error& e) {
    d.error(referenced_at.file.empty() ? SourceLocation{absolute.string()} : referenced_at,
            std::string("cannot read pipeline file: ") + e.what());
    return {};
  }
  chain.push_back(absolute);
  const std::size_t errors_before = d.items().size();
  const RawValue root = internal::parse_yaml(text, absolute.string(), d);
  if (d.items().size() != errors_before) {
    chain.pop_back();
    return {};  // a syntax error: nothing more can be said about this file
  }
  FileContent content = parse_file(root, absolute.string(), absolute.parent_path(), d);

  PipelineConfig config;
  if (content.extends) {
    const fs::path base_file = absolute.parent_path() / content.extends->first;
    config = load_chain(base_file, chain, d, content.extends->second);
  }
  merge_into(config, std::move(content), d);
  config.file = absolute;
  chain.pop_back();
  return config;
}

}  // namespace

PipelineConfig load_pipeline_config(const fs::path& file, Diagnostics& diagnostics) {
  std::vector<fs::path> chain;
  return load_chain(file, chain, diagnostics, {});
}

PipelineConfig parse_pipeline_config(const std::string& yaml, const std::string& name,
                                     const fs::path& base_dir, Diagnostics& diagnostics) {
  const std::size_t errors_before = diagnostics.items().size();
  const RawValue root = internal::parse_yaml(yaml, name, diagnostics);
  if (diagnostics.items().size() != errors_before) return {};
  FileContent content = parse_file(root, name, base_dir, diagnostics);
  if (content.extends)
    diagnostics.error(content.extends->second, "'extends' needs a pipeline read from a file");
  PipelineConfig config;
  merge_into(config, std::move(content), diagnostics);
  config.file = base_dir / name;
  return config;
}

void apply_override(PipelineConfig& config, const std::string& assignment,
                    Diagnostics& diagnostics) {
  const std::string origin = "--set '" + assignment + "'";
  const int argument = ++config.overrides;
  const auto eq = assignment.find('=');
  const auto dot = assignment.substr(0, eq).find('.');
  auto at = [&](int column) {
    SourceLocation where{origin, 1, column};
    where.argument = argument;
    return where;
  };
  const SourceLocation whole = at(1);
  if (eq == std::string::npos || eq == 0) {
    diagnostics.error(whole,
                      "expected STAGE.PARAM=VALUE (or threads=N, frames=N, on_error=stop|skip_frame)");
    return;
  }
  const std::string lhs = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const int value_column = int(eq) + 1;  // 0-based column offset of the value in the argument
  const std::size_t errors_before = diagnostics.items().size();
  RawValue value = internal::parse_yaml(text.empty() ? "\"\"" : text, origin, diagnostics, 0,
                                        value_column, argument);
  if (diagnostics.items().size() != errors_before) return;
  if (dot == std::string::npos) {
    if (lhs == "threads") parse_threads(value, config, diagnostics);
    else if (lhs == "frames") parse_frames(value, config, diagnostics);
    else if (lhs == "on_error") parse_on_error(value, config.on_error, diagnostics);
    else
      diagnostics.error(whole, "'" + lhs + "' is not STAGE.PARAM, 'threads', 'frames' or 'on_error'" +
                                   did_you_mean(lhs, {"threads", "frames", "on_error"}));
    return;
  }
  const std::string stage_id = lhs.substr(0, dot);
  const std::string param = lhs.substr(dot + 1);
  StageConfig* stage = config.find_stage(stage_id);
  if (!stage) {
    std::vector<std::string> ids;
    for (const auto& s : config.stages) ids.push_back(s.id);
    diagnostics.error(whole, "the pipeline has no stage '" + stage_id + "'" +
                                 did_you_mean(stage_id, ids));
    return;
  }
  if (param == "enabled") {
    bool on = true;
    if (scalar_to_bool(value, on)) stage->enabled = on;
    else diagnostics.error(value.where, "'enabled' must be true or false");
    return;
  }
  const SourceLocation key_where = at(int(dot) + 2);
  stage->params[param] = ParamSetting{value, key_where, fs::current_path(), true};
}

std::map<std::string, ParamSetting> parse_param_mapping(const std::string& yaml,
                                                        const std::string& name,
                                                        const fs::path& base_dir,
                                                        Diagnostics& diagnostics) {
  StageConfig s;
  s.id = name;
  parse_params(internal::parse_yaml(yaml, name, diagnostics), s, base_dir, diagnostics);
  return s.params;
}

}  // namespace plexus
