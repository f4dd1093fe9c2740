#!/usr/bin/env bash
# One thread, two of CGAL's refinements: its sequential one (geo-mesh's
# --threads 1) and its parallel one on one TBB thread (GEOTET_CGAL_TAG=
# parallel), side by side in ROUNDS interleaved rounds (default 3; fastest
# kept), on the faulted bench model at cell size 2.2 and on RING A1 at sizes
# 250 (../shared/data; left out where absent). Prints tetrahedra, the
# refinement's and the whole run's seconds, peak memory, the dihedral range,
# and the whole run's ratio sequential / parallel.
#   bash bench/bench_one_thread.sh [BUILD_BIN]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
rounds=${ROUNDS:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A inputs sizes
inputs[faulted]=$root/testdata/faulted.gtc
sizes[faulted]="--cell-size 2.2"
a1=$root/../shared/data/ringmesh_modelA1/modelA1.ml
if [ -e "$a1" ]; then
  inputs[A1]=$a1
  sizes[A1]="--cell-size 250 --facet-size 250 --edge-size 250 --facet-distance 25"
fi
models=(faulted)
[ -e "$a1" ] && models+=(A1)
echo "geo-mesh --threads 1, $rounds interleaved rounds (fastest), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date +%F)"
printf '| %-7s | %-10s | %10s | %12s | %8s | %8s | %-13s |\n' model refinement tetrahedra "refine s" "total s" "peak MB" dihedral
printf '|%s|%s|%s|%s|%s|%s|%s|\n' --------- ------------ ------------ -------------- ---------- ---------- ---------------
for model in "${models[@]}"; do
  declare -A best_total=() best_refine=() row=()
  for round in $(seq 1 "$rounds"); do
    for tag in sequential parallel; do
      # shellcheck disable=SC2086
      GEOTET_CGAL_TAG=$tag /usr/bin/time -f '%e %M' -o "$work/time" \
        "$bin/geo-mesh" ${sizes[$model]} --threads 1 -v "${inputs[$model]}" -o "$work/m.mesh" 2>"$work/log"
      read -r total kb <"$work/time"
      refine=$(sed -n 's/^geo-mesh: refinement: \([0-9.]*\) s.*/\1/p' "$work/log")
      summary=$(grep -E '^geo-mesh: [0-9]+ vertices' "$work/log")
      tets=$(sed -E 's/.* ([0-9]+) tetrahedra,.*/\1/' <<<"$summary")
      range=$(sed -E 's/.*dihedral angles ([0-9.]+) to ([0-9.]+) degrees.*/\1-\2/' <<<"$summary")
      if [ -z "${best_total[$tag]:-}" ] || awk "BEGIN{exit !($total < ${best_total[$tag]})}"; then
        best_total[$tag]=$total
        best_refine[$tag]=$refine
        row[$tag]=$(printf '| %-7s | %-10s | %10s | %12s | %8s | %8d | %-13s |' "$model" "$tag" "$tets" "$refine" "$total" $((kb / 1024)) "$range")
      fi
    done
  done
  echo "${row[sequential]}"
  echo "${row[parallel]}"
  echo "  $model: whole run sequential / parallel $(awk "BEGIN{printf \"%.2f\", ${best_total[sequential]} / ${best_total[parallel]}}"), refinement $(awk "BEGIN{printf \"%.2f\", ${best_refine[sequential]} / ${best_refine[parallel]}}")"
done
