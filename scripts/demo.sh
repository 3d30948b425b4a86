#!/usr/bin/env bash
# scripts/demo.sh — sets up, builds and runs the main demo: Lola's obstacle pipeline
# (pipelines/lola.yaml) on the embedded synthetic walk (no sensor, nothing to download).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/bin/plexus run pipelines/lola.yaml "$@"
