#!/usr/bin/env bash
# scripts/test.sh — sets up, builds and runs every test. This is the test command of README.md
# and the whole of what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 600
# The readers' fuzz regressions again under AddressSanitizer and UndefinedBehaviorSanitizer:
# the hostile inputs of fuzz/corpus must give errors, not reports. Only these: the whole suite
# under the sanitizers (scripts/sanitize.sh) would take CI past 30 minutes.
PLEXUS_SANITIZE_TARGETS="pcd_reader_fuzz pose_file_fuzz oni_check_fuzz" scripts/sanitize.sh \
  -R '^fuzz_regression[.](pcd_reader|pose_file|oni_check)_fuzz$'
