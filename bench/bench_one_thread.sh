#!/usr/bin/env bash
# One thread, side by side in ROUNDS interleaved rounds (default 3; fastest
# kept), with the mesh's quality:
#   baseline    BASELINE's geo-mesh with its defaults (optional: a build of an
#               earlier commit, e.g. BASELINE=/tmp/old/bin/geo-mesh)
#   default     geo-mesh --threads 1 (CGAL's parallel refinement on one TBB
#               thread, mesh_cgal.hpp's parallel_refinement)
#   sequential  CGAL's sequential refinement (GEOTET_CGAL_TAG=sequential, a
#               benchmark switch; what --threads 1 was before)
#   --exude     with CGAL's sequential exuder (which takes the sequential refinement)
# Models (MODELS, default all): the faulted bench model at cell size 2.2
# (faulted@2.2) and at its defaults, layercake, lens, hardcorner, and RING A1
# at sizes 250 (A1@250) and RING A1, A2, A5 at their defaults (../shared/data;
# left out where absent). Prints tetrahedra, the refinement's and the whole
# run's seconds, peak memory, radius ratio p5 / median, the dihedral range and
# the worst stratum volume error (geo-mesh -v), then each row's whole-run time
# over the default's. Never assert on these in tests.
#   bash bench/bench_one_thread.sh [BUILD_BIN]
#   MODELS="faulted@2.2 A1@250" ROUNDS=2 BASELINE=old/geo-mesh bash bench/bench_one_thread.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
rounds=${ROUNDS:-3}
baseline=${BASELINE:-}
data=$root/../shared/data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -x /usr/bin/time ] || { echo "bench_one_thread: /usr/bin/time is missing (Debian: time)" >&2; exit 2; }
[ -z "$baseline" ] || [ -x "$baseline" ] || { echo "bench_one_thread: BASELINE=$baseline is not a program" >&2; exit 2; }

fixed250="--cell-size 250 --facet-size 250 --edge-size 250 --facet-distance 25"
model_input() {
  case $1 in
    faulted* | layercake | lens | hardcorner) echo "$root/testdata/${1%@*}.gtc" ;;
    A1* | A2 | A5) echo "$data/ringmesh_model${1%@*}/model${1%@*}.ml" ;;
    *) echo "bench_one_thread: unknown model $1" >&2; exit 2 ;;
  esac
}
model_sizes() {
  case $1 in
    faulted@2.2) echo "--cell-size 2.2" ;;
    A1@250) echo "$fixed250" ;;
    *) echo "" ;;
  esac
}
configs=(default sequential --exude)
[ -n "$baseline" ] && configs=(baseline "${configs[@]}")

# run CONFIG MODEL: one run; prints "total refine MB tets p5 median mindh maxdh worst"
run() {
  local config=$1 model=$2 program=$bin/geo-mesh tag="" extra=()
  case $config in
    baseline) program=$baseline ;;
    --exude) extra=(--exude) ;;
    sequential) tag=sequential ;;
  esac
  # shellcheck disable=SC2046
  env ${tag:+GEOTET_CGAL_TAG=$tag} /usr/bin/time -f '%e %M' -o "$work/time" \
    "$program" $(model_sizes "$model") "${extra[@]}" --threads 1 -v "$(model_input "$model")" -o "$work/m.mesh" \
    2>"$work/log" || { echo "failed"; return; }
  local total kb refine worst
  read -r total kb <"$work/time"
  refine=$(sed -n 's/^geo-mesh: refinement: \([0-9.]*\) s.*/\1/p' "$work/log" | tail -1)
  worst=$(grep -E ": volume .*, error .* percent" "$work/log" |
    awk '{ e = $(NF - 1); if (e < 0) e = -e; if (e > w) w = e } END { printf "%.3f", w }')
  "$bin/geo-quality" -q --format json "$work/m.mesh" >"$work/q.json"
  python3 - "$work/q.json" "$total" "$refine" "$((kb / 1024))" "$worst" <<'EOF'
import json, sys
report, total, refine, mb, worst = sys.argv[1:6]
m = json.load(open(report))["whole_mesh"]
rr, lo, hi = m["metrics"]["radius_ratio"], m["metrics"]["min_dihedral"], m["metrics"]["max_dihedral"]
print(total, refine, mb, m["tetrahedra"], f"{rr['p5']:.3f}", f"{rr['median']:.3f}", f"{lo['min']:.2f}",
      f"{hi['max']:.2f}", worst)
EOF
}

all_models="faulted@2.2 faulted layercake lens hardcorner A1@250 A1 A2 A5"
models=()
for model in ${MODELS:-$all_models}; do
  if [ -e "$(model_input "$model")" ]; then models+=("$model"); else echo "($model absent: $(model_input "$model"))"; fi
done
echo "geo-mesh --threads 1, $rounds interleaved rounds (fastest), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date +%F)"
printf '| %-11s | %-10s | %10s | %8s | %8s | %7s | %5s | %6s | %13s | %7s | %5s |\n' model run tetrahedra "refine s" \
  "total s" "peak MB" "rr p5" "rr med" dihedral "worst %" ratio
printf '|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n' ------------- ------------ ------------ ---------- ---------- --------- \
  ------- -------- --------------- --------- -------
for model in "${models[@]}"; do
  declare -A best=()
  for round in $(seq 1 "$rounds"); do
    for config in "${configs[@]}"; do
      line=$(run "$config" "$model")
      [ "$line" = failed ] && { best[$config]=failed; continue; }
      total=${line%% *}
      if [ -z "${best[$config]:-}" ] || awk "BEGIN{exit !($total < ${best[$config]%% *})}"; then best[$config]=$line; fi
    done
  done
  reference=${best[default]%% *}
  for config in "${configs[@]}"; do
    if [ "${best[$config]}" = failed ]; then
      printf '| %-11s | %-10s | failed |\n' "$model" "$config"
      continue
    fi
    read -r total refine mb tets p5 median lo hi worst <<<"${best[$config]}"
    printf '| %-11s | %-10s | %10s | %8s | %8s | %7s | %5s | %6s | %13s | %7s | %5s |\n' "$model" "$config" "$tets" \
      "$refine" "$total" "$mb" "$p5" "$median" "$lo-$hi" "$worst" \
      "$(awk "BEGIN{printf \"%.2f\", $total / $reference}")"
  done
  unset best
done
