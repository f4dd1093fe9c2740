#!/usr/bin/env bash
# Builds GeoTet with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-asan/ and runs the test suite there (default: everything but the long
# runs; extra arguments go to ctest, e.g. -L unit or -R Regression).
# GEOTET_ASAN_TARGETS limits the build to some targets (the soak needs only
# the tools: GEOTET_ASAN_TARGETS="geo-conform geo-orient geo-label
# geo-validate geo-mesh geo-quality geotet-make-testdata" scripts/sanitize.sh
# -R soak.short), which spares building the unit tests.
# A sanitizer report makes the process exit 86, which no tool uses, so an
# end-to-end test expecting status 1 or 2 cannot mistake it for its own.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GEOTET_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${GEOTET_JOBS:-2}
cmake -S "$root" -B "$build" -DGEOTET_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
targets=()
for t in ${GEOTET_ASAN_TARGETS:-}; do targets+=(--target "$t"); done
nice -n 10 cmake --build "$build" -j "$jobs" "${targets[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-exitcode=86:detect_leaks=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-exitcode=86:print_stacktrace=1:halt_on_error=1:suppressions=$root/tests/sanitizer/ubsan.supp}
[ $# -gt 0 ] || set -- -LE long
nice -n 10 ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
