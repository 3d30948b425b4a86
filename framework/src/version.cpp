#include "plexus/version.hpp"

namespace plexus {
const char* project_version() { return PLEXUS_PROJECT_VERSION; }
}  // namespace plexus
