#!/usr/bin/env bash
# geo-mesh benchmark: the faulted testdata model at a cell size that gives
# about 300,000 tetrahedra, meshed with the defaults on 2 threads and on 1, and
# with the paper's optimisers (--paper --threads 1); sizes graded inside the
# strata (--cell-size 3xSIZE --facet-size SIZE --grade 0.3) beside the uniform
# size; and TetGen (Debian's tetgen, when installed) on the same surfaces and
# regions with a volume bound for a similar count (-pq1.414Aa), and asked for
# our 12-degree minimum dihedral angle as well (-pq1.414/12Aa). Prints one
# table: wall time, tetrahedra per second, peak memory, dihedral angle range,
# tetrahedra under 10 degrees, and the worst stratum volume error (each
# stratum's error below the table).
#
#   [REPEAT=N] bash bench/bench_mesh.sh [BIN_DIR] [SOURCE_DIR] [CELL_SIZE]
#
# Each geo-mesh configuration but the paper's runs REPEAT times (default 3)
# and the fastest run is shown (TetGen likewise, after one run that scales its
# volume bound to a similar count).
# BIN_DIR defaults to build/bin, SOURCE_DIR to this checkout, CELL_SIZE to 2.2
# (m, in the 100 x 80 x 60 m box). Timings vary by about 40 percent from run to
# run on shared machines; never assert on them.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
SRC=${2:-$here}
SIZE=${3:-2.2}
MODEL=$SRC/testdata/faulted.gtc
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
[ -e "$MODEL" ] || { echo "no $MODEL" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

. "$here/bench/lib_mesh.sh"

REPEAT=${REPEAT:-3}
echo "geo-mesh on $(basename "$MODEL"), cell size $SIZE, $(nproc) cores, fastest of $REPEAT runs (the paper's: one)"
run default2 --threads 2
run default1 --threads 1
# Without the voxel grid that answers CGAL's queries away from the surfaces (the same mesh).
GEOTET_VOXELS=0 run novoxels1 --threads 1
REPEAT=1 run paper1 --paper --threads 1
# The paper's settings with CGAL's own queries (no voxel grid): the paper's method as published.
GEOTET_VOXELS=0 REPEAT=1 run paper1cgal --paper --threads 1
# run's --cell-size SIZE comes first; geo-mesh keeps the last plain --cell-size.
run graded1 --threads 1 --cell-size "$(awk -v s="$SIZE" 'BEGIN { print 3 * s }')" --facet-size "$SIZE" --grade 0.3

# TetGen: -a bounds every tetrahedron's volume, scaled from the model's
# volume over geo-mesh's count (one thread) to give about as many.
tetgen_row=""
if command -v tetgen >/dev/null && command -v python3 >/dev/null; then
  bound=$(tetgen_bound "$(awk '/tetrahedra, .* triangles, .* feature edges in/ { print $4 }' "$WORK/default1.err")")
  # The fastest of REPEAT runs with quality switch $1 (as for geo-mesh); prints the table row.
  tetgen_best() {
    local quality=$1 best="" start end t0 t1
    for ((i = 0; i < REPEAT; i++)); do
      t0=$(date +%s.%N)
      if $have_time; then
        /usr/bin/time -v -o "$WORK/tg.time.try" tetgen -p"$quality"AQ -a"$bound" "$WORK/tg.poly"
      else
        tetgen -p"$quality"AQ -a"$bound" "$WORK/tg.poly"; : >"$WORK/tg.time.try"
      fi
      t1=$(date +%s.%N)
      if [ -z "$best" ] || awk -v a="$t0" -v b="$t1" -v best="$best" 'BEGIN { exit !(b - a < best) }'; then
        best=$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')
        start=$t0 end=$t1
        mv "$WORK/tg.time.try" "$WORK/tg.time"
      fi
    done
    read -r t_tets t_lo t_hi t_under t_worst < <(python3 "$here/bench/tetgen_compare.py" report "$WORK/tg.1.node" \
      "$WORK/tg.1.ele" "${MODEL%.gtc}.volumes")
    peak=$(awk '/Maximum resident set size/ { printf "%.0f MB", $NF / 1024 }' "$WORK/tg.time")
    awk -v a="$start" -v b="$end" -v n="$t_tets" -v peak="${peak:-n/a}" -v lo="$t_lo" -v hi="$t_hi" \
      -v u="$t_under" -v w="$t_worst" -v label="tetgen -p${quality}A -a$bound" 'BEGIN {
        printf "| %-34s | %8.1f | %8s | %8.0f | %7s | %6s | %6s | %6s | %8s |", label, b - a, n,
          n / (b - a), peak, lo, hi, u, w }'
  }
  tetgen_row=$(tetgen_best q1.414)
  # TetGen asked for our minimum angle too (-q radius-edge/min dihedral): about as
  # many tetrahedra more as its angle costs it.
  tetgen_row+=$'\n'$(tetgen_best q1.414/12)
fi
echo
header
row default2 "defaults, --threads 2"
row default1 "defaults, --threads 1"
row novoxels1 "defaults, no voxel grid, --threads 1"
row paper1 "--paper --threads 1"
row paper1cgal "--paper, no voxel grid, --threads 1"
row graded1 "graded 3x..1x SIZE, --threads 1"
[ -n "$tetgen_row" ] && echo "$tetgen_row" || echo "(tetgen not installed: apt-get install tetgen)"
echo
volume_errors default2 default1 novoxels1 paper1 paper1cgal graded1
echo
phases default2 default1 novoxels1 paper1 paper1cgal graded1
