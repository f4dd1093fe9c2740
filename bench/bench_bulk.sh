#!/usr/bin/env bash
# The bulk of the mesh, not only its worst tetrahedron: radius ratio (3r/R)
# p5, median and minimum, dihedral angles, tetrahedra, wall time and the
# worst stratum volume error, for
#   - geo-mesh's defaults before the bulk work (--grade 0 --smooth 0
#     --improve-max-angle 170 --radius-edge 3: one size per stratum, no bulk
#     stage, what the defaults were) and now, side by side, with the ratio of
#     their wall times; the defaults with --grade 0 (one size per stratum,
#     the bulk stage on) and with --smooth 0 (no bulk stage);
#   - with BASELINE=DIR, the defaults of the geo-mesh in DIR too (an older
#     build), interleaved with the others, and its time ratio;
#   - the same at fixed sizes (cell, facet and edge size SIZE, facet distance
#     SIZE/10; RING A1: 250 and 25, as in facts.md): a cell size given is one
#     size per stratum (no default grading);
#   - --paper (CGAL's ODT, Lloyd, perturb, exude) at those sizes, one run
#     (PAPER=1; it takes minutes: off by default);
#   - TetGen -pq1.414 at a similar count where the model has a .volumes file
#     (testdata) and tetgen is installed.
# Models: the testdata models and RING A1, A2 (../shared/data; skipped when
# absent). Threads: all cores (geo-mesh's default) unless THREADS is set.
# Metrics from geo-quality's JSON report. Timing: the fastest of REPEAT runs
# (default 3) of each configuration, interleaved; never assert on them.
#
#   bash bench/bench_bulk.sh [BIN_DIR] [DATA_DIR]
#   MODELS="faulted A1" BASELINE=/tmp/old/build/bin bash bench/bench_bulk.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
DATA=${2:-$here/../shared/data}
REPEAT=${REPEAT:-3}
PAPER=${PAPER:-0}
BASELINE=${BASELINE:-}
THREADS=${THREADS:-0}
MODELS=${MODELS:-"faulted layercake lens hardcorner faulted_utm A1 A2"}
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-bulk.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
. "$here/bench/lib_mesh.sh"  # tetgen_bound (its run and row are the other benches'; this one has its own)

model_path() {
  case $1 in
    A1 | A2 | A5) echo "$DATA/ringmesh_model$1/model$1.ml" ;;
    *) echo "$here/testdata/$1.gtc" ;;
  esac
}
# Fixed sizes per model: about 250,000 tetrahedra on the bench model, the
# sizes of facts.md on RING A1.
fixed_size() {
  case $1 in
    A1) echo 250 ;; A2) echo 250 ;; faulted | faulted_utm) echo 2.2 ;; *) echo "" ;;
  esac
}

# mesh NAME MODEL ARGS...: the fastest of REPEAT runs of $MESHER (default:
# BIN's geo-mesh); NAME.wall, NAME.err, NAME.mesh.
mesh() {
  local name=$1 model=$2 best="" i t0 t1
  shift 2
  for ((i = 0; i < REPEAT; i++)); do
    t0=$(date +%s.%N)
    if ! "${MESHER:-$BIN/geo-mesh}" -v --threads "$THREADS" "$@" "$model" -o "$WORK/$name.mesh" 2>"$WORK/$name.err"; then
      echo "failed" >"$WORK/$name.wall"
      return
    fi
    t1=$(date +%s.%N)
    best=$(awk -v a="$t0" -v b="$t1" -v best="$best" 'BEGIN { s = b - a; print (best == "" || s < best) ? s : best }')
  done
  echo "$best" >"$WORK/$name.wall"
}

# row MODEL LABEL NAME: one table row from geo-quality's JSON (and geo-mesh's volume errors).
row() {
  local model=$1 label=$2 name=$3 worst
  if [ "$(cat "$WORK/$name.wall")" = failed ]; then
    printf "| %-10s | %-34s | failed: %s |\n" "$model" "$label" "$(tail -1 "$WORK/$name.err")"
    return
  fi
  worst=$(grep -E ": volume .*, error .* percent" "$WORK/$name.err" 2>/dev/null |
    awk '{ e = $(NF - 1); if (e < 0) e = -e; if (e > w) w = e } END { printf "%.3f", w }')
  "$BIN/geo-quality" -q --format json "$WORK/$name.mesh" >"$WORK/$name.json"
  python3 - "$WORK/$name.json" "$model" "$label" "$(cat "$WORK/$name.wall")" "${worst:-}" <<'EOF'
import json, sys
report, model, label, wall, worst = sys.argv[1:6]
m = json.load(open(report))["whole_mesh"]
rr, lo, hi = m["metrics"]["radius_ratio"], m["metrics"]["min_dihedral"], m["metrics"]["max_dihedral"]
print(f"| {model:10} | {label:34} | {m['tetrahedra']:8} | {float(wall):7.2f} | {rr['p5']:.3f} | {rr['median']:.3f} "
      f"| {rr['min']:.3f} | {lo['min']:6.2f} | {hi['max']:6.2f} | {worst or 'n/a':>7} |")
EOF
}

ratio() {
  awk -v a="$(cat "$WORK/$1.wall")" -v b="$(cat "$WORK/$2.wall")" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.2f", b / a; else print "n/a" }'
}

before=(--grade 0 --smooth 0 --improve-max-angle 170 --radius-edge 3)
kinds="before now"
if [ -n "$BASELINE" ]; then
  [ -x "$BASELINE/geo-mesh" ] || { echo "no $BASELINE/geo-mesh" >&2; exit 2; }
  kinds="before now baseline"
fi
header="| model      | run                                | tets     | wall s  | rr p5 | rr med | rr min | min dh | max dh | worst % |"
rule="|------------|------------------------------------|----------|---------|-------|--------|--------|--------|--------|---------|"
rows=()
ratios=()
for model in $MODELS; do
  path=$(model_path "$model")
  if [ ! -e "$path" ]; then
    echo "($model absent: $path)"
    continue
  fi
  # Interleaved: before, now, before, now... so that a slow spell of the machine hits both.
  for ((round = 0; round < REPEAT; round++)); do
    REPEAT=1 mesh "$model.before.$round" "$path" "${before[@]}"
    REPEAT=1 mesh "$model.now.$round" "$path"
    [ -z "$BASELINE" ] || REPEAT=1 MESHER=$BASELINE/geo-mesh mesh "$model.baseline.$round" "$path"
  done
  for kind in $kinds; do
    best=""
    for ((round = 0; round < REPEAT; round++)); do
      w=$(cat "$WORK/$model.$kind.$round.wall")
      if [ "$w" != failed ] && { [ -z "$best" ] || awk -v a="$w" -v b="$(cat "$WORK/$model.$kind.wall")" 'BEGIN { exit !(a < b) }'; }; then
        best=$round
        cp "$WORK/$model.$kind.$round.wall" "$WORK/$model.$kind.wall"
        cp "$WORK/$model.$kind.$round.err" "$WORK/$model.$kind.err"
        cp "$WORK/$model.$kind.$round.mesh" "$WORK/$model.$kind.mesh"
      fi
    done
    [ -n "$best" ] || cp "$WORK/$model.$kind.0.wall" "$WORK/$model.$kind.wall"
  done
  rows+=("$(row "$model" "defaults before the bulk work" "$model.before")")
  [ -z "$BASELINE" ] || rows+=("$(row "$model" "defaults of BASELINE" "$model.baseline")")
  rows+=("$(row "$model" "defaults" "$model.now")")
  ratios+=("$model defaults: now / before $(ratio "$model.before" "$model.now")")
  [ -z "$BASELINE" ] || ratios+=("$model defaults: now / BASELINE $(ratio "$model.baseline" "$model.now")")
  mesh "$model.ungraded" "$path" --grade 0
  rows+=("$(row "$model" "defaults --grade 0" "$model.ungraded")")
  mesh "$model.nobulk" "$path" --smooth 0
  rows+=("$(row "$model" "defaults --smooth 0 (no bulk stage)" "$model.nobulk")")
  size=$(fixed_size "$model")
  if [ -n "$size" ]; then
    fixed=(--cell-size "$size" --facet-size "$size" --edge-size "$size"
      --facet-distance "$(awk -v s="$size" 'BEGIN { print s / 10 }')")
    mesh "$model.fixed_before" "$path" "${fixed[@]}" "${before[@]}"
    mesh "$model.fixed" "$path" "${fixed[@]}"
    rows+=("$(row "$model" "size $size, before the bulk work" "$model.fixed_before")")
    rows+=("$(row "$model" "size $size" "$model.fixed")")
    ratios+=("$model size $size: now / before $(ratio "$model.fixed_before" "$model.fixed")")
    if [ "$PAPER" = 1 ]; then
      REPEAT=1 mesh "$model.paper" "$path" "${fixed[@]}" --paper
      rows+=("$(row "$model" "size $size, --paper" "$model.paper")")
    fi
    if command -v tetgen >/dev/null && [ -e "${path%.gtc}.volumes" ] && [ -e "$WORK/$model.fixed.json" ]; then
      # TetGen's volume bound for about as many tetrahedra as ours at this size (one thread).
      tets=$(python3 -c "import json; print(json.load(open('$WORK/$model.fixed.json'))['whole_mesh']['tetrahedra'])")
      bound=$(MODEL=$path tetgen_bound "$tets")
      t0=$(date +%s.%N)
      tetgen -pq1.414AQ -a"$bound" "$WORK/tg.poly" >/dev/null 2>&1
      t1=$(date +%s.%N)
      awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }' >"$WORK/$model.tetgen.wall"
      python3 "$here/bench/tetgen_compare.py" medit "$WORK/tg.1.node" "$WORK/tg.1.ele" "$WORK/$model.tetgen.mesh"
      worst=$(python3 "$here/bench/tetgen_compare.py" report "$WORK/tg.1.node" "$WORK/tg.1.ele" "${path%.gtc}.volumes" | awk '{ print $5 }')
      echo "geo-mesh: stratum 0 'all': volume 0, enclosed 0, error $worst percent" >"$WORK/$model.tetgen.err"
      rows+=("$(row "$model" "tetgen -pq1.414A (one thread)" "$model.tetgen")")
    fi
  fi
done
echo "Bulk quality: radius ratio 3r/R (1 regular) over all tetrahedra, dihedral angles in degrees;"
echo "geo-mesh threads: ${THREADS/#0/all cores} ($(nproc) cores), fastest of $REPEAT runs; $(uname -m), $(date -u +%Y-%m-%d)"
echo
echo "$header"
echo "$rule"
printf "%s\n" "${rows[@]}"
echo
echo "Wall-time ratios (same model, same machine, same run of this script):"
printf "  %s\n" "${ratios[@]}"
