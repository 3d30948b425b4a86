// plexus/cpu.hpp: the run-time choice of the AVX2 loops.
#include "plexus/cpu.hpp"

#include <cstdlib>
#include <cstring>

namespace plexus {

bool use_avx2() {
  const char* off = std::getenv("PLEXUS_NO_AVX2");
  if (off && std::strcmp(off, "") != 0 && std::strcmp(off, "0") != 0) return false;
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace plexus
