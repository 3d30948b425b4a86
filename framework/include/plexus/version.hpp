// plexus/version.hpp — the project version and the plugin ABI version.
//
// The ABI version is what the plugin loader compares before it touches anything else a
// library exports: a plugin built against another value of PLEXUS_ABI_VERSION is refused
// with both numbers named. Bump it whenever a public header changes a layout or a virtual
// interface (Stage, StageContext, PluginManifest, the types/ headers). 2: contracts carry port
// properties, needs, conditions and checks; Params its declared types; Results a Series.
// 3: StageContext::tick_stamp and set_stamp (the pipeline's clock).
// 4: stamps are plexus::Stamp (whole nanoseconds), not double seconds.
#pragma once

#define PLEXUS_ABI_VERSION 4

namespace plexus {

inline constexpr int kAbiVersion = PLEXUS_ABI_VERSION;

// The project version, e.g. "0.1.0" (set by CMake).
const char* project_version();

}  // namespace plexus
