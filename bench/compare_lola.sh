#!/usr/bin/env bash
# bench/compare_lola.sh — plexus's Lola pipeline against its plain-PCL version, per frame,
# on the synthetic walk and on the real recording (docs/performance.md).
#
#   bench/compare_lola.sh [FRAMES] [RUNS]
#
# One thread. Prints the median over RUNS runs (default 3) of each run's median and p95
# processing time per frame (sources excluded) and of the segmenter stage alone.
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-60}
runs=${2:-3}
work=$(mktemp -d /tmp/plexus_compare_XXXXXX)
trap 'rm -rf "$work"' EXIT
exe=build/bin/plexus

# The value of "KEY" in the object "SECTION" of a stats file (nlohmann's two-space layout).
field() {  # field FILE SECTION_REGEX KEY
  awk -v section="$2" -v key="\"$3\":" '
    $0 ~ section { inside = 1 }
    inside && $1 == key { gsub(",", "", $2); print $2; exit }' "$1"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

measure() {  # measure NAME PIPELINE
  for i in $(seq 1 "$runs"); do
    "$exe" --plugin-path build/bench/plugins run "$2" --threads 1 --frames "$frames" --quiet \
      --out "$work/$1" --stats "$work/$1_$i.json"
  done
  local med p95 seg
  med=$(for f in "$work/$1"_*.json; do field "$f" '"processing_ms"' median; done | median)
  p95=$(for f in "$work/$1"_*.json; do field "$f" '"processing_ms"' p95; done | median)
  seg=$(for f in "$work/$1"_*.json; do
          awk '/"segmenter": \{/ { s = 1 } s && /"ms": \{/ { m = 1 } s && m && $1 == "\"median\":" { gsub(",", "", $2); print $2; exit }' "$f"
        done | median)
  printf '%-22s %10.2f %10.2f %14.2f\n' "$1" "$med" "$p95" "$seg"
  echo "$med" > "$work/$1.median"
}

printf '%-22s %10s %10s %14s\n' "pipeline" "median ms" "p95 ms" "segmenter ms"
measure lola pipelines/lola.yaml
measure lola_pcl bench/lola_pcl.yaml
if [ -d ../shared/data/lola_recording ]; then
  measure lola_recording pipelines/lola_recording.yaml
  measure lola_recording_pcl bench/lola_recording_pcl.yaml
fi
echo
for name in lola lola_recording; do
  [ -f "$work/$name.median" ] || continue
  awk -v a="$(cat "$work/$name.median")" -v b="$(cat "$work/${name}_pcl.median")" -v n="$name" \
    'BEGIN { printf "%s: plain PCL / plexus = %.1fx\n", n, b / a }'
done
