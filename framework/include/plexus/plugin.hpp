// plexus/plugin.hpp — how a plugin library exports its stage types.
//
// One plugin library = one manifest, exported with BOOST_DLL_ALIAS by PLEXUS_PLUGIN:
//
//   #include <plexus/plugin.hpp>
//   namespace {
//   plexus::PluginManifest manifest() {
//     plexus::PluginManifest m("voxel_grid", "0.1.0");
//     m.stage<VoxelGrid>();                  // uses VoxelGrid::contract()
//     return m;
//   }
//   }  // namespace
//   PLEXUS_PLUGIN(manifest)
//
// The loader reads the exported ABI version first and refuses the library when it differs
// from its own (see version.hpp); only then does it call the manifest function.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/dll/alias.hpp>

#include "plexus/contract.hpp"
#include "plexus/port_type.hpp"
#include "plexus/stage.hpp"
#include "plexus/version.hpp"

namespace plexus {

struct StageFactory {
  StageContract contract;
  std::function<std::unique_ptr<Stage>()> make;
};

struct PortTypeDecl {
  std::string name;
  std::string doc;
};

class PluginManifest {
 public:
  PluginManifest(std::string name, std::string version)
      : name(std::move(name)), version(std::move(version)) {}

  template <class S>
  PluginManifest& stage() {
    stages.push_back({S::contract(), [] { return std::unique_ptr<Stage>(new S()); }});
    return *this;
  }
  template <class T>
  PluginManifest& port_type(std::string doc) {
    types.push_back({PortTypeName<T>::value, std::move(doc)});
    return *this;
  }

  std::string name;
  std::string version;
  std::vector<StageFactory> stages;
  std::vector<PortTypeDecl> types;
};

namespace detail {
using AbiVersionFn = int();
using ManifestFn = const PluginManifest&();
}  // namespace detail

}  // namespace plexus

#define PLEXUS_PLUGIN(MANIFEST_FUNCTION)                                          \
  namespace plexus_plugin_export {                                                \
  int exported_abi_version() { return PLEXUS_ABI_VERSION; }                \
  const ::plexus::PluginManifest& exported_manifest() {                    \
    static const ::plexus::PluginManifest m = MANIFEST_FUNCTION();                \
    return m;                                                                     \
  }                                                                               \
  }                                                                               \
  BOOST_DLL_ALIAS(plexus_plugin_export::exported_abi_version, plexus_abi_version) \
  BOOST_DLL_ALIAS(plexus_plugin_export::exported_manifest, plexus_manifest)
