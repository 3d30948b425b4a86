// Plugin loading with Boost.DLL: search order, immediate binding, ABI and duplicate checks.
#include "plexus/plugin_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include <boost/dll/shared_library.hpp>

#include "plexus/error.hpp"
#include "plexus/plugin.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/images.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"

namespace plexus {

namespace fs = std::filesystem;

struct LoadedLibrary {
  boost::dll::shared_library library;
  PluginInfo info;
};

namespace {

std::string dlerror_text(const std::exception& e) {
  const std::string what = e.what();
  const std::string marker = "dlerror system message: ";
  const auto at = what.find(marker);
  if (at == std::string::npos) return what;
  std::string text = what.substr(at + marker.size());
  const auto close = text.rfind(')');  // Boost appends "): <error_code message>"
  return close == std::string::npos ? text : text.substr(0, close);
}

std::vector<fs::path> plugin_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;  // `plexus plugins` shows the search path
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("libplexus_", 0) == 0 && entry.path().extension() == ".so")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <class T>
void builtin_type(std::map<std::string, PortTypeInfo>& types, const char* doc) {
  types[PortTypeName<T>::value] = {PortTypeName<T>::value, doc, "plexus"};
}

}  // namespace

PluginRegistry PluginRegistry::load(const std::vector<fs::path>& search_path) {
  PluginRegistry registry;
  registry.search_path_ = search_path;
  builtin_type<Cloud>(registry.port_types_, "pcl::PointCloud<pcl::PointXYZ> + frame id + stamp");
  builtin_type<Labels>(registry.port_types_, "per-point uint32 labels aligned with a Cloud");
  builtin_type<Pose>(registry.port_types_, "world-from-sensor isometry + covariance + stamp");
  builtin_type<Clusters>(registry.port_types_,
                         "index lists into a Cloud + removed planes' coefficients");
  builtin_type<Obstacles>(registry.port_types_,
                          "objects of point- and line-SSVs with id, state, centroid, velocity");
  builtin_type<IndexMap>(registry.port_types_, "point index map from one cloud to another");
  builtin_type<DepthImage>(registry.port_types_, "depth image (cv::Mat) + pinhole intrinsics");
  builtin_type<ColorImage>(registry.port_types_, "BGR colour image (cv::Mat) + intrinsics");

  std::set<fs::path> seen;
  std::vector<std::shared_ptr<LoadedLibrary>> loaded;
  for (const auto& dir : search_path) {
    for (const auto& file : plugin_files(dir)) {
      std::error_code ec;
      const fs::path canonical = fs::canonical(file, ec);
      if (!seen.insert(ec ? file : canonical).second) continue;

      auto lib = std::make_shared<LoadedLibrary>();
      lib->info.file = file;
      try {
        // rtld_now: Boost.DLL binds lazily by default, and an unresolved symbol would then
        // kill the process at its first call instead of failing here with dlerror's text.
        lib->library.load(boost::dll::fs::path(file.string()),
                          boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
      } catch (const std::exception& e) {
        registry.failures_.push_back({file, "cannot load: " + dlerror_text(e)});
        continue;
      }
#ifdef PLEXUS_KEEP_PLUGINS_LOADED
      // Sanitizer builds only (cmake/PlexusSanitize.cmake): the library is never unmapped, so
      // LeakSanitizer's report at exit names its frames (an unloaded library's are
      // "<unknown module>") and the suppressions by library in cmake/lsan.supp can match.
      ::dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
      if (!lib->library.has("plexus_abi_version") || !lib->library.has("plexus_manifest")) {
        registry.failures_.push_back(
            {file, "not a plexus plugin: it exports no plexus_abi_version/plexus_manifest "
                   "(missing PLEXUS_PLUGIN(...)?)"});
        continue;
      }
      const int abi = lib->library.get_alias<detail::AbiVersionFn>("plexus_abi_version")();
      if (abi != kAbiVersion) {
        registry.failures_.push_back(
            {file, "built against plexus ABI version " + std::to_string(abi) +
                       ", but this plexus has ABI version " + std::to_string(kAbiVersion) +
                       "; rebuild the plugin against this plexus"});
        continue;
      }
      const PluginManifest* manifest = nullptr;
      try {
        manifest = &lib->library.get_alias<detail::ManifestFn>("plexus_manifest")();
      } catch (const std::exception& e) {
        registry.failures_.push_back({file, std::string("its manifest threw: ") + e.what()});
        continue;
      }
      std::string conflict;
      for (const auto& s : manifest->stages) {
        auto it = registry.stages_.find(s.contract.name);
        if (it != registry.stages_.end())
          conflict += (conflict.empty() ? "" : "; ") + std::string("stage type '") +
                      s.contract.name + "' is already provided by " +
                      it->second.plugin->file.string();
      }
      for (const auto& t : manifest->types) {
        auto it = registry.port_types_.find(t.name);
        if (it != registry.port_types_.end())
          conflict += (conflict.empty() ? "" : "; ") + std::string("port type '") + t.name +
                      "' is already provided by " + it->second.provider;
      }
      if (!conflict.empty()) {
        registry.failures_.push_back({file, "refused: " + conflict});
        continue;
      }
      lib->info.name = manifest->name;
      lib->info.version = manifest->version;
      for (const auto& s : manifest->stages) lib->info.stage_types.push_back(s.contract.name);
      for (const auto& t : manifest->types) lib->info.port_types.push_back(t.name);
      for (const auto& s : manifest->stages)
        registry.stages_[s.contract.name] = {lib, s.contract, &lib->info, s.make};
      for (const auto& t : manifest->types)
        registry.port_types_[t.name] = {t.name, t.doc, manifest->name};
      loaded.push_back(lib);
    }
  }
  registry.plugins_->clear();
  for (const auto& lib : loaded) registry.plugins_->push_back(lib->info);
  return registry;
}

const RegisteredStage* PluginRegistry::find(const std::string& stage_type) const {
  auto it = stages_.find(stage_type);
  return it == stages_.end() ? nullptr : &it->second;
}

std::vector<std::string> PluginRegistry::stage_types() const {
  std::vector<std::string> names;
  for (const auto& [name, _] : stages_) names.push_back(name);
  return names;
}

const PortTypeInfo* PluginRegistry::port_type(const std::string& name) const {
  auto it = port_types_.find(name);
  return it == port_types_.end() ? nullptr : &it->second;
}

std::vector<PortTypeInfo> PluginRegistry::port_types() const {
  std::vector<PortTypeInfo> out;
  for (const auto& [_, t] : port_types_) out.push_back(t);
  return out;
}

std::shared_ptr<Stage> PluginRegistry::create(const RegisteredStage& stage) const {
  std::unique_ptr<Stage> made = stage.make();
  if (!made) throw Error("the factory of stage type '" + stage.contract.name + "' made nothing");
  // The deleter holds the library: the stage's code is unmapped only after the stage is gone.
  return std::shared_ptr<Stage>(made.release(),
                                [library = stage.library](Stage* s) { delete s; });
}

std::shared_ptr<const void> PluginRegistry::keep_library(const RegisteredStage& stage,
                                                         std::shared_ptr<const void> value) {
  if (!stage.library || !value) return value;
  struct Holder {
    std::shared_ptr<const void> value;
    std::shared_ptr<const LoadedLibrary> library;
  };
  const void* raw = value.get();
  auto holder = std::make_shared<Holder>(Holder{std::move(value), stage.library});
  return std::shared_ptr<const void>(holder, raw);
}

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& cli_paths) {
  std::vector<fs::path> path = cli_paths;
  if (const char* env = std::getenv("PLEXUS_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const auto colon = s.find(':', start);
      const std::string part = s.substr(start, colon == std::string::npos ? colon : colon - start);
      if (!part.empty()) path.emplace_back(part);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) path.push_back((exe.parent_path() / ".." / "lib" / "plexus" / "plugins").lexically_normal());
  return path;
}

}  // namespace plexus
