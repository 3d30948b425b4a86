// tests/plugins/bad_abi.cpp — a plugin that claims another ABI version; the loader must refuse
// it naming both versions, without calling its manifest.
#include <boost/dll/alias.hpp>

namespace bad_abi {
int abi_version() { return 999; }
int manifest() { return 0; }  // never called: the ABI check comes first
}  // namespace bad_abi

BOOST_DLL_ALIAS(bad_abi::abi_version, plexus_abi_version)
BOOST_DLL_ALIAS(bad_abi::manifest, plexus_manifest)
