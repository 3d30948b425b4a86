#!/usr/bin/env bash
# scripts/test.sh — sets up, builds and runs every test. This is the test command of README.md
# and the whole of what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 600
