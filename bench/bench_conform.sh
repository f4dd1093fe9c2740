#!/usr/bin/env bash
# geo-conform's time and peak memory, step by step, on Claudius (GemPy's five
# sheets and the benchmark's box, from ../shared/data when it is there) and on
# generated fault networks (bench/make_fault_network.py: 19 faults of 40 x 40
# and 80 x 80 cells, no box, no horizons). One thread (geo-conform has no
# parallel step). Prints a table; never asserts timings.
#
# usage: bench/bench_conform.sh [BUILD_DIR]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=${1:-$HERE/../build}
SHARED=${GEOTET_SHARED_DATA:-$HERE/../../shared/data}
TOOL=$BUILD/bin/geo-conform
[ -x "$TOOL" ] || { echo "bench_conform: $TOOL is not built" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "bench_conform: /usr/bin/time is needed (apt-get install time)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

echo "# $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-22s %9s %9s %7s %7s %7s %7s %7s %7s %7s %7s %8s %8s\n' model tri_in tri_out clean extend clip intersect walls trim cells check wall_s peak_MB
row() {  # NAME TOOL-ARGS...
  local name=$1; shift
  /usr/bin/time -v "$TOOL" -v "$@" -o "$WORK/out.gtc" 2>"$WORK/err" >/dev/null ||
    { tail -3 "$WORK/err"; echo "bench_conform: $name failed" >&2; return 1; }
  local tin tout wall peak
  tin=$(awk '/geo-conform: read/{print $7}' "$WORK/err")
  tout=$(awk '/^result: /{print $2}' "$WORK/err")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/{n=split($2,t,":"); s=0; for(i=1;i<=n;i++) s=s*60+t[i]; print s}' "$WORK/err")
  peak=$(awk -F': ' '/Maximum resident set size/{printf "%.0f", $2/1024}' "$WORK/err")
  step() { awk -v s="$1" -F': ' '$0 ~ "^geo-conform: " s ": " {sub(/ s$/, "", $3); print $3}' "$WORK/err"; }
  printf '%-22s %9s %9s %7s %7s %7s %7s %7s %7s %7s %7s %8s %8s\n' "$name" "$tin" "$tout" "$(step clean)" \
    "$(step extend)" "$(step clip)" "$(step intersect)" "$(step walls)" "$(step trim)" "$(step cells)" \
    "$(step check)" "$wall" "$peak"
}
C=$SHARED/claudius
if [ -e "$C/Claudius_surfaces_0.vtp" ]; then
  row claudius-gempy "$C"/Claudius_surfaces_{0,1,2,3,4}.vtp --box 548800,7816600,-11010,552500,7822000,-8400
  row claudius-fault.ts "$C"/Claudius_surfaces_{0,1,2,4}.vtp "$C/Fault.ts" --box 548800,7816600,-11010,552500,7822000,-8400
else
  echo "# claudius: $C is absent"
fi
for cells in 40 80; do
  python3 "$HERE/make_fault_network.py" --cells "$cells" "$WORK/faults.obj" > /dev/null
  row "faults-19x${cells}x${cells}" "$WORK/faults.obj" --box 0,0,0,10000,8000,3000
done
