#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer for a bounded time, from a seed corpus of
# the project's own files, and prints a table: reader, seconds, executions,
# corpus size, crashes. Exits 1 when any reader crashed (the inputs are kept in
# build-fuzz/artifacts/<reader>/; turn them into tests/regression/ files).
#
#   bash scripts/fuzz.sh 0               # CI: replay the seed corpus and the regression inputs only
#   bash scripts/fuzz.sh                 # smoke: 5 s of fuzzing per reader
#   bash scripts/fuzz.sh 600 ply stl     # longer, by hand, for some readers
#
# CI replays instead of fuzzing: a time-bounded run mutates at random, so it
# can turn CI red on a new VTK crash in a change that touched no reader (a 5 s
# run found one). New findings come from the timed runs and bench/bench_fuzz.sh.
#
# Environment: GEOTET_FUZZ_BUILD_DIR (build-fuzz/), GEOTET_JOBS (2),
# GEOTET_FUZZ_MAX_LEN (8192 bytes per input).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GEOTET_FUZZ_BUILD_DIR:-$root/build-fuzz}
# Invalid enum loads are built recoverable (CMakeLists.txt): still stop on them.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$root/tests/sanitizer/ubsan.supp}
seconds=${1:-5}
shift || true
formats=("$@")
[ ${#formats[@]} -gt 0 ] || formats=(gtc ts ml off obj stl ply vtp vtk mesh msh vtu)

command -v clang++ >/dev/null || { echo "fuzz: error: clang++ is missing; run scripts/install-deps.sh" >&2; exit 2; }
mkdir -p "$build"
{
  [ -e "$build/CMakeCache.txt" ] ||
    cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DGEOTET_FUZZ=ON -DGEOTET_BUILD_TESTS=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo
  nice -n 10 cmake --build "$build" -j "${GEOTET_JOBS:-2}" --target geotet_fuzz
} >"$build/build.log" 2>&1 || { echo "fuzz: error: building geotet_fuzz failed; see $build/build.log" >&2; exit 2; }

# Keywords of the text formats help the mutator past the first lines.
dictionary() {
  case $1 in
    ts | ml) echo "$root/tests/fuzz/dict/gocad.dict" ;;
    vtp | vtu) echo "$root/tests/fuzz/dict/vtk_xml.dict" ;;
    *) echo "$root/tests/fuzz/dict/$1.dict" ;;
  esac
}

crashed=0
printf '%-5s %8s %12s %8s %8s\n' reader seconds executions corpus crashes
for format in "${formats[@]}"; do
  corpus=$build/corpus/$format
  artifacts=$build/artifacts/$format
  mkdir -p "$corpus" "$artifacts"
  # Seeds: every file of the project in this format (testdata, test inputs,
  # examples, small generated ones and the regression inputs).
  find "$root/testdata" "$root/tests" "$root/examples" -type f -name "*.$format" -exec cp -n {} "$corpus/" \;
  if [ "$seconds" = 0 ]; then budget=(-runs=0); else budget=(-max_total_time="$seconds"); fi
  args=("${budget[@]}" -max_len="${GEOTET_FUZZ_MAX_LEN:-8192}" -rss_limit_mb=2048 -timeout=10
        -print_final_stats=1 -artifact_prefix="$artifacts/")
  dict=$(dictionary "$format")
  [ -e "$dict" ] && args+=(-dict="$dict")
  log=$build/fuzz-$format.log
  status=0
  nice -n 10 "$build/bin/geotet_fuzz" --format="$format" "${args[@]}" "$corpus" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  found=$(find "$artifacts" -type f | wc -l)
  printf '%-5s %8s %12s %8s %8s\n' "$format" "$seconds" "${runs:-?}" "$(ls "$corpus" | wc -l)" "$found"
  if [ "$status" -ne 0 ] || [ "$found" -gt 0 ]; then
    crashed=1
    grep -m1 -E 'ERROR: |runtime error|terminate called|SUMMARY' "$log" | sed "s/^/  $format: /" >&2 || true
  fi
done
exit "$crashed"
