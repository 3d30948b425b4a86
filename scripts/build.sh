#!/usr/bin/env bash
# scripts/build.sh — configures and builds plexus into ./build (Release, Ninja, ccache when
# installed). Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build --parallel "$(nproc)"
