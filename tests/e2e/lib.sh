# Shared helpers for the end-to-end tests. A test script is run as
#   bash test.sh BIN_DIR SOURCE_DIR SHARED_DATA_DIR
# and sources this file. Exit 0 passes, 77 skips, anything else fails.
set -euo pipefail
BIN=$1
SRC=$2
SHARED=${3:-$SRC/../shared/data}
TESTDATA=$SRC/testdata
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-e2e.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
export PATH="$BIN:$PATH"
cd "$WORK"

fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*" >&2; exit 77; }

# run STATUS CMD...: runs CMD, keeps stdout in $WORK/out and stderr in $WORK/err,
# and fails unless it exits with STATUS.
run() {
  local want=$1; shift
  local got=0
  "$@" >"$WORK/out" 2>"$WORK/err" || got=$?
  if [ "$got" != "$want" ]; then
    echo "--- stdout"; head -c 3000 "$WORK/out"; echo "--- stderr"; head -c 3000 "$WORK/err"
    fail "'$*' exited $got, expected $want"
  fi
}

# expect_in FILE TEXT: FILE contains TEXT (fixed string).
expect_in() {
  grep -qF -- "$2" "$1" || { echo "--- $1:"; head -c 3000 "$1"; fail "'$2' not found in $1"; }
}
expect_not_in() {
  if grep -qF -- "$2" "$1"; then echo "--- $1:"; head -c 3000 "$1"; fail "'$2' unexpectedly found in $1"; fi
}
require_shared() { [ -e "$SHARED/$1" ] || skip "$SHARED/$1 is absent"; }
# json_get EXPR: evaluates EXPR on the JSON report in $WORK/out (d is the parsed object).
json_get() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$WORK/out" "$1"; }
expect_eq() { [ "$1" = "$2" ] || fail "expected '$2', got '$1' ($3)"; }
# stops_at_validation NAME SEEDS MODEL...: examples/Makefile on MODEL fails at
# geo-validate with its report, runs nothing after it and leaves OUT empty.
stops_at_validation() {
  local name=$1 seeds=$2
  shift 2
  run 2 make -C "$SRC/examples" BIN="$BIN" MODEL="$*" SEEDS="$seeds" OUT="$WORK/$name"
  expect_in out "result: INVALID"
  expect_in out "check                  severity  result"
  expect_in err "the model is not a valid surface complex"
  expect_not_in out "geo-orient"
  expect_not_in out "geo-mesh"
  [ -z "$(ls -A "$WORK/$name")" ] || fail "$name: an invalid model left $(ls -A "$WORK/$name")"
}
# The RING models A1 and A2 (GOCAD Model3d with REGIONs) under $SHARED, as
# paths without .ml; require_ring skips the test when either is absent.
RING_MODELS="ringmesh_modelA1/modelA1 ringmesh_modelA2/modelA2"
require_ring() {
  local model
  for model in $RING_MODELS; do require_shared "$model.ml"; done
}

# A Python that has meshio (Debian's python3-meshio belongs to /usr/bin/python3;
# the python3 on PATH may be another one), or "" when there is none.
meshio_python() {
  local p
  for p in python3 /usr/bin/python3; do
    if "$p" -c 'import meshio' 2>/dev/null; then echo "$p"; return; fi
  done
}
# mesh_tools COMMAND ARGS...: the small mesh readers of tests/e2e/mesh_tools.py.
mesh_tools() { python3 "$SRC/tests/e2e/mesh_tools.py" "$@"; }

# ---- the method as a pipeline (pipeline_models.sh, pipeline_ring.sh)

# The f3grid: one zone group per stratum (slot Default), together all the zones.
check_grid() {  # GRID STRATA_FILE
  local py
  py=$(meshio_python)
  [ -n "$py" ] || { echo "note: meshio is not installed; $1 not read by meshio"; return 0; }
  "$py" "$SRC/tests/e2e/mesh_tools.py" grid "$1" "$2"
}

# pipeline NAME MODEL SEEDS SIZES...: the pipeline into NAME.f3grid, with the
# labelled complex and the mesh kept on the way (tee) for the checks.
pipeline() {
  local name=$1 model=$2 seeds=$3
  shift 3
  run 0 geo-validate "$model"
  expect_in out "result: VALID"
  local start=$SECONDS
  run 0 bash -c "set -o pipefail; geo-orient --up '$model' | geo-label --seeds '$seeds' | tee '$name.seeds.gtc' |
    geo-mesh --threads 1 $* | tee '$name.seeds.mesh' | mesh2flac3d -o '$name.f3grid'"
  echo "$name: pipeline $((SECONDS - start)) s"
  [ -s "$name.f3grid" ] || fail "$name: no grid"
  run 0 geo-quality "$name.seeds.mesh" --against "$name.seeds.gtc" -o "$name.quality.txt"
  expect_in "$name.quality.txt" "Fidelity against the model"
  expect_in "$name.quality.txt" "Result: PASS"
  mesh_tools volumes "$name.seeds.mesh" > "$name.seeds.volumes"
}
