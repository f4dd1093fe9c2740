#!/usr/bin/env bash
# geo-mesh on a lens that thins to nothing (testdata/raw_pinchout, through
# geo-conform, geo-orient and geo-label): the defaults, smaller thin budgets
# (--thin-budget, the tetrahedra the lens's refinement may add, about) and,
# with BASELINE=DIR, a baseline build's defaults in the same run (a build from
# before the thinning strata's sizes: one facet size from the 10th-percentile
# thickness). Prints time, count, peak memory, dihedral range and the worst
# stratum volume error (the lens's), per stratum below.
#
#   bash bench/bench_pinchout.sh [BIN_DIR]
#
# BIN_DIR defaults to build/bin; THREADS (default 2) and IMPROVE=0 (the
# sliver removal off) apply to every run. Runs take minutes each.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
THREADS=${THREADS:-2}
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-pinchout.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
. "$here/bench/lib_mesh.sh"
SIZE=""
"$BIN/geo-conform" -q --box 0,0,0,100,80,60 "$here/testdata/raw_pinchout.gtc" -o "$WORK/conformed.gtc"
"$BIN/geo-orient" -q --up "$WORK/conformed.gtc" |
  "$BIN/geo-label" -q --seeds "$here/testdata/raw_pinchout.seeds" -o "$WORK/labelled.gtc"
MODEL=$WORK/labelled.gtc
extra=(--threads "$THREADS")
[ "${IMPROVE:-1}" = 0 ] && extra+=(--no-improve)

names=()
if [ -n "${BASELINE:-}" ]; then
  BIN=$BASELINE run baseline "${extra[@]}"
  names+=(baseline)
fi
run defaults "${extra[@]}"
names+=(defaults)
for budget in 50000 20000; do
  run "budget$budget" "${extra[@]}" --thin-budget $budget
  names+=("budget$budget")
done
echo "geo-mesh on testdata/raw_pinchout (a 0.6 m lens, 50 m across), $THREADS threads, $(nproc) cores"
echo
header
for name in "${names[@]}"; do
  case $name in
    baseline) label="baseline build, defaults" ;;
    defaults) label="defaults" ;;
    budget*) label="--thin-budget ${name#budget}" ;;
  esac
  row "$name" "$label"
done
echo
volume_errors "${names[@]}"
