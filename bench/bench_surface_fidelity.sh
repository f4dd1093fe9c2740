#!/usr/bin/env bash
# geo-quality --against's surface check on geo-mesh's default meshes: for
# each model, RUNS meshes with THREADS threads (defaults 12 and 2), and per
# run the largest distance of a surface triangle's point from its own
# surface (relative to the diagonal) and the surface where it is. Prints a
# table; the numbers in man/geo-quality.1 (FIDELITY) come from it.
#   bash bench/bench_surface_fidelity.sh [BUILD_BIN]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
runs=${RUNS:-12}
threads=${THREADS:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "geo-mesh defaults, $threads threads, $runs runs per model, $(nproc) cores, $(date +%F)"
printf '| %-10s | %3s | %-10s | %-10s |\n' model run "max dist" surface
printf '|%s|%s|%s|%s|\n' ------------ ----- ------------ ------------
for model in hardcorner faulted; do
  for run in $(seq 1 "$runs"); do
    "$bin/geo-mesh" -q --threads "$threads" "$root/testdata/$model.gtc" -o "$work/m.mesh"
    "$bin/geo-quality" "$work/m.mesh" --against "$root/testdata/$model.gtc" --format json -o "$work/q.json"
    python3 - "$work/q.json" "$model" "$run" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["fidelity"]["surfaces"]
worst = max(s, key=lambda x: x["max_distance"])
print(f"| {sys.argv[2]:<10} | {sys.argv[3]:>3} | {worst['max_distance']:<10.3g} | {worst['name']:<10} |")
PY
  done
done
