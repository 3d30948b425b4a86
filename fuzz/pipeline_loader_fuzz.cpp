// pipeline_loader_fuzz.cpp — libFuzzer target of the pipeline loader: YAML text through
// parse_pipeline_config, two `--set`s, validate_pipeline against the registry of this build's
// real plugins, and the resolved YAML a run would write. Any text must give located errors or
// a valid pipeline, never a crash, a hang, an exception or an allocation beyond the limits;
// and the resolved YAML of a valid pipeline must read back as a valid pipeline.
//
//   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DPLEXUS_FUZZ=ON -DPLEXUS_BUILD_BENCH=OFF
//   cmake --build build-fuzz --target pipeline_loader_fuzz   # builds the plugins it loads
//   mkdir -p /tmp/loader_units  # libFuzzer adds the inputs it finds to its first folder
//   build-fuzz/fuzz/pipeline_loader_fuzz -max_total_time=300 -rss_limit_mb=2048 -timeout=10
//       /tmp/loader_units fuzz/corpus/pipeline_loader pipelines      (one command)
//
// The plugins are those of PLEXUS_PLUGIN_PATH, then <this executable>/../lib/plexus/plugins
// (the build's); a registry without stage types stops the target at once, so a wrong path
// cannot pass as a clean run. `extends:` and relative input paths resolve against the
// repository's pipelines/ folder, so the corpus can extend lola.yaml. In the ordinary build
// it runs once over its corpus as the CTest test fuzz_regression.pipeline_loader_fuzz.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "plexus/diagnostics.hpp"
#include "plexus/pipeline.hpp"
#include "plexus/pipeline_config.hpp"
#include "plexus/plugin_registry.hpp"

namespace {

constexpr const char* kName = "fuzz.yaml";

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "pipeline_loader_fuzz: %s:\n%s\n", what, detail.c_str());
  std::abort();
}

const plexus::PluginRegistry& registry() {
  static const plexus::PluginRegistry loaded = [] {
    plexus::PluginRegistry r = plexus::PluginRegistry::load(plexus::plugin_search_path({}));
    if (r.stage_types().empty()) broken("no stage types", "no plugin found on the search path");
    for (const auto& failure : r.failures())
      broken("a plugin did not load", failure.str());
    return r;
  }();
  return loaded;
}

// Every problem is located: a file (or `--set` argument) and a message.
void check_located(const plexus::Diagnostics& d) {
  for (const auto& item : d.items())
    if (item.where.file.empty() || item.message.empty() || item.where.line < 0 ||
        item.where.column < 0)
      broken("an unlocated problem", item.str());
}

plexus::ValidatedPipeline load(const std::string& yaml, plexus::Diagnostics& d, bool overrides) {
  const std::filesystem::path pipelines = PLEXUS_TEST_SOURCE_DIR "/pipelines";
  plexus::PipelineConfig config = plexus::parse_pipeline_config(yaml, kName, pipelines, d);
  if (overrides)
    for (const char* assignment : {"voxel.leaf=0.02", "threads=2"})
      plexus::apply_override(config, assignment, d);
  // Validation resolves output paths under this folder; it creates nothing.
  return plexus::validate_pipeline(config, registry(), {"/tmp/plexus_fuzz_out"}, d);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  plexus::Diagnostics d;
  const plexus::ValidatedPipeline pipeline = load(yaml, d, true);
  check_located(d);
  if (!d.ok()) {
    if (d.text().empty()) broken("errors without text", yaml);
    return 0;
  }
  // What `plexus run` writes as pipeline.resolved.yaml must be a pipeline plexus accepts.
  const std::string resolved = pipeline.resolved_yaml();
  plexus::Diagnostics again;
  const plexus::ValidatedPipeline reloaded = load(resolved, again, false);
  if (!again.ok()) broken("the resolved YAML does not load", again.text() + "\n" + resolved);
  if (reloaded.stages.size() != pipeline.stages.size())
    broken("the resolved YAML has other stages", resolved);
  return 0;
}
