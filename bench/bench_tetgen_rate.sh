#!/usr/bin/env bash
# geo-mesh against TetGen, tetrahedra per second, in interleaved rounds: each
# round runs geo-mesh (defaults, --threads THREADS (default 2; THREADS=1 for
# TetGen's one thread against ours), --cell-size SIZE on the faulted
# testdata model), then TetGen with its usual quality switch (-pq1.414A) and
# asked for geo-mesh's 12-degree minimum too (-pq1.414/12A), at a volume bound
# scaled once to about geo-mesh's count. Interleaving puts the three side by
# side under the same machine load (timings on shared machines vary by up to
# 50 percent); the table shows each one's fastest and median rate over the
# rounds and TetGen's ratio to geo-mesh. Needs Debian's tetgen and python3.
#
#   [ROUNDS=8] [THREADS=2] bash bench/bench_tetgen_rate.sh [BIN_DIR] [SOURCE_DIR] [CELL_SIZE]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
SRC=${2:-$here}
SIZE=${3:-2.2}
ROUNDS=${ROUNDS:-8}
THREADS=${THREADS:-2}
MODEL=$SRC/testdata/faulted.gtc
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
command -v tetgen >/dev/null || { echo "tetgen is not installed (apt-get install tetgen)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-rate.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

now() { date +%s.%N; }
count_tets() { awk '/^Tetrahedra/ { getline; print; exit }' "$1"; }

. "$here/bench/lib_mesh.sh"
"$BIN/geo-mesh" "$MODEL" --cell-size "$SIZE" --threads "$THREADS" -q -o "$WORK/gm.mesh"
bound=$(tetgen_bound "$(count_tets "$WORK/gm.mesh")")  # about as many as geo-mesh's

: >"$WORK/rates"
for ((round = 0; round < ROUNDS; round++)); do
  line=""
  t0=$(now); "$BIN/geo-mesh" "$MODEL" --cell-size "$SIZE" --threads "$THREADS" -q -o "$WORK/gm.mesh"; t1=$(now)
  line+=" $(awk -v a="$t0" -v b="$t1" -v n="$(count_tets "$WORK/gm.mesh")" 'BEGIN { printf "%.0f", n / (b - a) }')"
  for quality in q1.414 q1.414/12; do
    t0=$(now); tetgen -p"$quality"AQ -a"$bound" "$WORK/tg.poly" >/dev/null 2>&1; t1=$(now)
    line+=" $(awk -v a="$t0" -v b="$t1" -v n="$(awk 'NR == 1 { print $1 }' "$WORK/tg.1.ele")" 'BEGIN { printf "%.0f", n / (b - a) }')"
  done
  echo "$line" >>"$WORK/rates"
done

echo "tetrahedra per second on $(basename "$MODEL"), cell size $SIZE, TetGen volume bound $bound, $ROUNDS interleaved rounds, $(nproc) cores"
echo
printf '| %-30s | %9s | %9s | %20s | %19s |\n' run fastest median "TetGen/ours, fastest" "TetGen/ours, median"
printf '|%s|%s|%s|%s|%s|\n' "--------------------------------" "-----------" "-----------" "----------------------" "---------------------"
stats() {  # column -> "fastest median"
  sort -n -k"$1" "$WORK/rates" | awk -v k="$1" '{ a[NR] = $k } END { m = NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2; print a[NR], m }'
}
read -r ours_fast ours_median < <(stats 1)
label=("geo-mesh --threads $THREADS" "tetgen -pq1.414A" "tetgen -pq1.414/12A")
for k in 1 2 3; do
  read -r fast median < <(stats "$k")
  awk -v l="${label[k-1]}" -v f="$fast" -v m="$median" -v of="$ours_fast" -v om="$ours_median" \
    'BEGIN { printf "| %-30s | %9.0f | %9.0f | %20.2f | %19.2f |\n", l, f, m, f / of, m / om }'
done
