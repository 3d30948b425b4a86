#!/usr/bin/env bash
# Installs this build into a temporary prefix, builds examples/range_filter against the
# installed package (outside the source tree), and runs it in a pipeline with the installed
# plexus. Usage: out_of_tree_plugin.sh SOURCE_DIR BINARY_DIR
set -euo pipefail
src=$1
bin=$2
work=$(mktemp -d /tmp/plexus_out_of_tree_XXXXXX)
trap 'rm -rf "$work"' EXIT

cmake --install "$bin" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/examples/range_filter" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
test -f "$work/build/plugins/libplexus_range_filter.so"

# The installed plexus finds its own plugins next to itself and ours through --plugin-path.
env -u PLEXUS_PLUGIN_PATH "$work/prefix/bin/plexus" --plugin-path "$work/build/plugins" \
  run "$src/examples/range_filter/range_demo.yaml" --out "$work/out" --stats "$work/stats.json" \
  > "$work/run.log"
cat "$work/run.log"
grep -q '"type": "range_filter"' "$work/stats.json"
# Five frames, each keeping over a thousand points: the filter saw the camera's points.
grep -Eq '^  near\.kept: mean [0-9]{4,}\.[0-9]+, .* \(5 frames\)$' "$work/run.log"
grep -q '^5 frames' "$work/run.log"
echo "out-of-tree plugin ok"
