// Tests of plugin loading: ABI mismatch, duplicates, unresolved symbols, missing dependencies,
// the search order, and libraries kept loaded while their objects live.
#include "plexus/plugin_registry.hpp"

#include <dlfcn.h>

#include <cstdlib>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "plexus/version.hpp"
#include "test_value.hpp"

namespace plexus {
namespace {

namespace fs = std::filesystem;

fs::path good_dir() { return test::binary_dir() / "tests" / "plugins"; }
fs::path bad_dir() { return test::binary_dir() / "tests" / "bad_plugins"; }

const LibraryFailure* failure_of(const PluginRegistry& r, const std::string& file_name) {
  for (const auto& f : r.failures())
    if (f.file.filename() == file_name) return &f;
  return nullptr;
}

TEST(PluginRegistry, LoadsStagesAndPortTypesFromTheManifest) {
  const auto r = PluginRegistry::load({good_dir()});
  EXPECT_TRUE(r.failures().empty());
  ASSERT_EQ(r.plugins().size(), 1u);
  EXPECT_EQ(r.plugins()[0].name, "test_stages");
  // An in-tree plugin's version is the project's (plexus_add_plugin, PLEXUS_PLUGIN).
  EXPECT_EQ(r.plugins()[0].version, plexus::project_version());
  const RegisteredStage* acc = r.find("accumulate");
  ASSERT_NE(acc, nullptr);
  EXPECT_EQ(acc->contract.kind, StageKind::filter);
  EXPECT_EQ(acc->plugin->name, "test_stages");
  ASSERT_NE(r.port_type("TestValue"), nullptr);
  EXPECT_EQ(r.port_type("TestValue")->provider, "test_stages");
  ASSERT_NE(r.port_type("Cloud"), nullptr);  // built in
  EXPECT_EQ(r.port_type("Cloud")->provider, "plexus");
}

TEST(PluginRegistry, RefusesAnotherAbiNamingBothVersions) {
  const auto r = PluginRegistry::load({good_dir(), bad_dir()});
  const LibraryFailure* f = failure_of(r, "libplexus_bad_abi.so");
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->reason.find("ABI version 999"), std::string::npos) << f->reason;
  EXPECT_NE(f->reason.find("ABI version " + std::to_string(kAbiVersion)), std::string::npos);
}

TEST(PluginRegistry, RefusesADuplicateStageTypeNamingBothLibraries) {
  const auto r = PluginRegistry::load({good_dir(), bad_dir()});
  const LibraryFailure* f = failure_of(r, "libplexus_zz_duplicate_stage.so");
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->reason.find("stage type 'accumulate' is already provided by"), std::string::npos);
  EXPECT_NE(f->reason.find("libplexus_test_stages.so"), std::string::npos) << f->reason;
  EXPECT_EQ(f->file.filename(), "libplexus_zz_duplicate_stage.so");
  // The first library keeps the type.
  EXPECT_EQ(r.find("accumulate")->plugin->name, "test_stages");
}

TEST(PluginRegistry, ReportsTheRealLoaderMessage) {
  const auto r = PluginRegistry::load({bad_dir()});
  const LibraryFailure* unresolved = failure_of(r, "libplexus_unresolved_symbol.so");
  ASSERT_NE(unresolved, nullptr);
  EXPECT_NE(unresolved->reason.find("undefined symbol: plexus_test_function_nobody_defines"),
            std::string::npos)
      << unresolved->reason;
  EXPECT_EQ(r.find("broken_stage"), nullptr);  // refused at load, not at its first call
  const LibraryFailure* missing = failure_of(r, "libplexus_missing_dependency.so");
  ASSERT_NE(missing, nullptr);
  EXPECT_NE(missing->reason.find(
                "libplexus_test_dependency.so: cannot open shared object file"),
            std::string::npos)
      << missing->reason;
}

TEST(PluginRegistry, SearchOrderIsCliThenEnvironmentThenExecutable) {
  ::setenv("PLEXUS_PLUGIN_PATH", "/env/one:/env/two", 1);
  const auto path = plugin_search_path({"/cli"});
  ::unsetenv("PLEXUS_PLUGIN_PATH");
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[0], "/cli");
  EXPECT_EQ(path[1], "/env/one");
  EXPECT_EQ(path[2], "/env/two");
  EXPECT_EQ(path[3].filename(), "plugins");
  EXPECT_EQ(path[3].parent_path().filename(), "plexus");
}

TEST(PluginRegistry, SameLibraryTwiceInThePathIsLoadedOnce) {
  const auto r = PluginRegistry::load({good_dir(), good_dir() / ".." / "plugins"});
  EXPECT_EQ(r.plugins().size(), 1u);
  EXPECT_TRUE(r.failures().empty());
}

bool library_is_mapped(const fs::path& file) {
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle) ::dlclose(handle);
  return handle != nullptr;
}

// Runs in a fresh process (threadsafe death-test style re-executes this binary), so no other
// registry in the process holds the library.
int keep_alive_scenario() {
  const fs::path file = good_dir() / "libplexus_test_stages.so";
  if (library_is_mapped(file)) return 10;
  std::shared_ptr<Stage> stage;
  std::shared_ptr<const void> value;
  {
    const auto r = PluginRegistry::load({good_dir()});
    const RegisteredStage* add = r.find("add");
    stage = r.create(*add);
    value = PluginRegistry::keep_library(
        *add, std::make_shared<const test::TestValue>(test::TestValue{42}));
  }
  if (!library_is_mapped(file)) return 11;  // unloaded under a live stage
  stage.reset();
  if (!library_is_mapped(file)) return 12;  // unloaded under a live value
  if (static_cast<const test::TestValue*>(value.get())->value != 42) return 13;
  value.reset();
#ifdef PLEXUS_KEEP_PLUGINS_LOADED
  if (!library_is_mapped(file)) return 15;  // a sanitizer build keeps every plugin mapped
#else
  if (library_is_mapped(file)) return 14;   // never unloaded
#endif
  return 0;
}

TEST(PluginRegistryDeathTest, StagesAndValuesKeepTheirLibraryLoadedThenItUnloads) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(keep_alive_scenario()), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace plexus
