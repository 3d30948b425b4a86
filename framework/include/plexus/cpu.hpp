// plexus/cpu.hpp — whether a hot loop may use AVX2, decided at run time.
//
//   #if defined(__x86_64__)
//   __attribute__((target("avx2"))) void scan_avx2(...);   // the same loop, 8 lanes
//   #endif
//   void scan(...) { if (plexus::use_avx2()) scan_avx2(...); else scan_sse(...); }
//
// plexus is built for the baseline of its architecture, as Debian's PCL is (flags such as
// -march=native change Eigen's alignment and crash inside PCL), so a stage that has an AVX2
// version of a loop compiles that one function for AVX2 (without FMA, which rounds
// differently) and asks here before calling it. PLEXUS_NO_AVX2=1 in the environment turns it
// off, which is how the tests run the baseline path on a machine that has AVX2.
#pragma once

namespace plexus {

// True on an x86 CPU with AVX2 unless PLEXUS_NO_AVX2 is set to a value other than "" or "0";
// false elsewhere. Reads the environment on every call (cheap: call it once per frame).
bool use_avx2();

}  // namespace plexus
