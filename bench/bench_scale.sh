#!/usr/bin/env bash
# geo-mesh at millions of tetrahedra: RING A1 (../shared/data) at one size
# SIZE for cells, facets and edges (default 110: about 2.6M tetrahedra), facet
# distance SIZE/10, with 1 and 2 threads, beside a BASELINE build when given,
# in ROUNDS interleaved rounds (default 1; fastest kept). Prints each run's
# phases from geo-mesh -v (refinement, output, the improvement and its steps,
# the self-check), the whole run, peak memory and bytes per tetrahedron at the
# peak, and the two-thread run's speed-up over the one-thread run of the
# same program. Never assert on these in tests.
#
#   [SIZE=110] [ROUNDS=1] [BASELINE=old/bin/geo-mesh] bash bench/bench_scale.sh [BIN_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
size=${SIZE:-110}
rounds=${ROUNDS:-1}
baseline=${BASELINE:-}
model=$root/../shared/data/ringmesh_modelA1/modelA1.ml
[ -x "$bin/geo-mesh" ] || { echo "bench_scale: no $bin/geo-mesh; build it first" >&2; exit 2; }
[ -e "$model" ] || { echo "bench_scale: RING A1 is absent ($model); nothing to measure" >&2; exit 77; }
[ -x /usr/bin/time ] || { echo "bench_scale: /usr/bin/time is missing (Debian: time)" >&2; exit 2; }
[ -z "$baseline" ] || [ -x "$baseline" ] || { echo "bench_scale: BASELINE=$baseline is not a program" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-scale.XXXXXX")
trap 'rm -rf "$work"' EXIT

"$bin/geo-label" -q "$model" -o "$work/a1.gtc"
distance=$(awk -v s="$size" 'BEGIN { print s / 10 }')
programs=(now)
[ -n "$baseline" ] && programs=(baseline now)

# one PROGRAM THREADS: prints "total MB tets refinement output improve setup flips smoothing slivers check"
one() {
  local program=$bin/geo-mesh
  [ "$1" = baseline ] && program=$baseline
  /usr/bin/time -f '%e %M' -o "$work/time" "$program" -v --threads "$2" --cell-size "$size" --facet-size "$size" \
    --edge-size "$size" --facet-distance "$distance" "$work/a1.gtc" -o "$work/m.mesh" 2>"$work/log" ||
    { echo failed; return; }
  awk -v timefile="$work/time" '
    BEGIN { getline line < timefile; split(line, t, " "); total = t[1]; mb = t[2] / 1024 }
    function phase(name) { return (name in p) ? p[name] : "-" }
    /^geo-mesh: (refinement|output|improve|check): [0-9.]+ s, / { name = $2; sub(":", "", name); p[name] = $3 }
    /^geo-mesh: improve steps:/ {
      for (i = 1; i <= NF; ++i) {
        if ($i == "setup") p["setup"] = $(i + 1)
        if ($i == "flips") p["flips"] = $(i + 1)
        if ($i == "smoothing") p["smoothing"] = $(i + 1)
        if ($i == "passes") p["slivers"] = $(i + 1)
      }
    }
    /tetrahedra, .* triangles, .* feature edges in/ { tets = $4 }
    END {
      printf "%s %.0f %s %s %s %s %s %s %s %s %s\n", total, mb, tets, phase("refinement"), phase("output"),
        phase("improve"), phase("setup"), phase("flips"), phase("smoothing"), phase("slivers"), phase("check")
    }' "$work/log"
}

echo "RING A1 at size $size (facet distance $distance), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
  "fastest of $rounds round(s), $(date +%F)"
declare -A best=()
for round in $(seq 1 "$rounds"); do
  for program in "${programs[@]}"; do
    for threads in 1 2; do
      line=$(one "$program" "$threads")
      key=$program/$threads
      [ "$line" = failed ] && { best[$key]=failed; continue; }
      if [ -z "${best[$key]:-}" ] || [ "${best[$key]}" = failed ] ||
        awk "BEGIN{exit !(${line%% *} < ${best[$key]%% *})}"; then best[$key]=$line; fi
    done
  done
done
printf '| %-8s | %7s | %10s | %7s | %7s | %5s | %7s | %6s | %6s | %5s | %6s | %6s | %7s | %7s | %8s |\n' program \
  threads tetrahedra "total s" "refine" output improve setup flips smooth slivers check "peak MB" "B/tet" speed-up
printf '|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n' ---------- --------- ------------ --------- --------- \
  ------- --------- -------- -------- ------- -------- -------- --------- --------- ----------
for program in "${programs[@]}"; do
  for threads in 1 2; do
    line=${best[$program/$threads]}
    if [ "$line" = failed ]; then
      printf '| %-8s | %7s | failed (see geo-mesh -v) |\n' "$program" "$threads"
      continue
    fi
    read -r total mb tets refine output improve setup flips smoothing slivers check <<<"$line"
    speedup=-
    if [ "$threads" = 2 ] && [ "${best[$program/1]}" != failed ]; then
      speedup=$(awk "BEGIN{printf \"%.2f\", ${best[$program/1]%% *} / $total}")
    fi
    printf '| %-8s | %7s | %10s | %7s | %7s | %5s | %7s | %6s | %6s | %5s | %6s | %6s | %7s | %7s | %8s |\n' \
      "$program" "$threads" "$tets" "$total" "$refine" "$output" "$improve" "$setup" "$flips" "$smoothing" \
      "$slivers" "$check" "$mb" "$(awk "BEGIN{printf \"%.0f\", $mb * 1048576 / $tets}")" "$speedup"
  done
done
