#!/usr/bin/env bash
# The vertex budget's scale: the vertices geo-mesh's sizes call for
# (expected_vertex_count, printed by -v) against the vertices of the finished
# mesh, with the default sizes and with uniform sizes, and the margin the
# default --vertex-budget (100 times the count, taken as at least 2000)
# leaves over the finished mesh. A margin below 1 would stop a run that
# converges.
# Models: the testdata models and RING A1, A2, A5 (../shared/data; skipped
# when absent). Two threads unless THREADS is set. No timing.
#
#   bash bench/bench_budget.sh [BIN_DIR] [DATA_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
DATA=${2:-$here/../shared/data}
THREADS=${THREADS:-2}
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-budget.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

# row MODEL_NAME GTC SIZES_LABEL ARGS...
row() {
  local name=$1 model=$2 label=$3
  shift 3
  if ! "$BIN/geo-mesh" -v --threads "$THREADS" "$@" "$model" -o "$WORK/m.mesh" 2>"$WORK/err"; then
    printf "| %-10s | %-22s | failed: %s |\n" "$name" "$label" "$(grep error "$WORK/err" | head -1)"
    return
  fi
  local expected limit vertices
  expected=$(sed -n 's/.*the sizes call for about \([0-9]*\) vertices.*/\1/p' "$WORK/err")
  limit=$(sed -n 's/.*meshing stops at \([0-9]*\) .*/\1/p' "$WORK/err")
  vertices=$(sed -n 's/^geo-mesh: \([0-9]*\) vertices,.*/\1/p' "$WORK/err")
  awk -v n="$name" -v l="$label" -v e="$expected" -v v="$vertices" -v b="$limit" 'BEGIN {
    printf "| %-10s | %-22s | %9d | %9d | %6.2f | %9d | %6.1f |\n", n, l, e, v, e / v, b, b / v }'
}

echo "geo-mesh $("$BIN/geo-mesh" --version | head -1), $THREADS threads, $(nproc) cores, $(date -u +%F)"
printf "| %-10s | %-22s | %9s | %9s | %6s | %9s | %6s |\n" model sizes "called for" vertices ratio budget margin
printf "|%s|%s|%s|%s|%s|%s|%s|\n" ------------ ------------------------ ----------- ----------- -------- ----------- --------
for m in faulted faulted_utm layercake lens hardcorner; do
  row "$m" "$here/testdata/$m.gtc" defaults
  row "$m" "$here/testdata/$m.gtc" "cell size 3" --cell-size 3
done
for m in A1 A2 A5; do
  src="$DATA/ringmesh_model$m/model$m.ml"
  if [ ! -e "$src" ]; then
    echo "| $m | skipped: $src is absent |"
    continue
  fi
  "$BIN/geo-label" -q "$src" -o "$WORK/$m.gtc"
  row "$m" "$WORK/$m.gtc" defaults
  row "$m" "$WORK/$m.gtc" "sizes 250, distance 25" --cell-size 250 --facet-size 250 --edge-size 250 \
    --facet-distance 25
done
echo "ratio: called for / vertices; margin: budget / vertices (the default budget)."
