#!/usr/bin/env bash
# scripts/sanitize.sh — builds plexus with AddressSanitizer and UndefinedBehaviorSanitizer into
# ./build-sanitize (-DPLEXUS_SANITIZE, cmake/PlexusSanitize.cmake) and runs the whole suite
# under them. A test passes only without any report: ASan and UBSan end the process at the
# first (exit code 1), LeakSanitizer fails it at exit for any leak not suppressed by library in
# cmake/lsan.supp. Extra arguments go to ctest, e.g. a subset:
#
#   scripts/sanitize.sh                      # everything
#   scripts/sanitize.sh -R 'PcdReader|fuzz_regression'
#   PLEXUS_SANITIZE=undefined scripts/sanitize.sh   # another sanitizer list
#   PLEXUS_SANITIZE_TARGETS="pose_file_fuzz" scripts/sanitize.sh -R fuzz_regression.pose_file
#                                            # build only those targets (CI's subset)
#
# The whole of it takes about 29 min to build cold and 7 min to test on this 2-core machine
# (ccache makes rebuilds quick); CI runs the subset of scripts/test.sh.
#
# It prints how long the build and the tests took.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
sanitizers="${PLEXUS_SANITIZE:-address,undefined}"

start=$(date +%s)
# RelWithDebInfo: -O2 with line numbers in the reports' stacks. The benchmarks are built too:
# the suite validates their pipelines with their baseline plugins.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLEXUS_SANITIZE="$sanitizers" -DPLEXUS_BUILD_BENCH=ON
# shellcheck disable=SC2086  # a list of target names
cmake --build build-sanitize --parallel "$(nproc)" \
  ${PLEXUS_SANITIZE_TARGETS:+--target $PLEXUS_SANITIZE_TARGETS}
built=$(date +%s)

# detect_leaks: LeakSanitizer at exit (the default on x86-64 Linux, said here to be sure).
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime guesses where a dynamic TLS block
# starts from its address (a block at 16 mod 4096 is taken for glibc 2.19's layout) and, for
# the block libgnutls (through OpenCV's GDAL) touches in its destructor at exit, reads a range
# 0x2668-0x100000376a; LeakSanitizer then dies scanning it ("Tracer caught signal 11",
# GlobalPlane.RemovesTheLargestPlaneEvenWhenSmall). Without the interception those blocks are
# scanned as the heap blocks they are, reached from the thread's DTV.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$root/cmake/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
status=0
ctest --test-dir build-sanitize --output-on-failure --parallel "$(nproc)" --timeout 1200 "$@" ||
  status=$?
done=$(date +%s)
echo "sanitize: $sanitizers; build $((built - start)) s, tests $((done - built)) s"
exit $status
