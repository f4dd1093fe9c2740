# Atomic outputs: a tool killed at any moment (SIGKILL, SIGINT, SIGTERM) or
# failing late leaves the previous target or the finished one, and after a
# handled signal no temporary file beside it.
source "$(dirname "$0")/lib.sh"
[ -e "$TESTDATA/faulted.gtc" ] || skip "testdata/faulted.gtc is absent"

PREVIOUS="previous contents, not a mesh"
untouched() {  # $1: the target, which held $PREVIOUS before the run
  [ -e "$1" ] || fail "$1 was removed"
  [ "$(cat "$1")" = "$PREVIOUS" ] || fail "$1 was changed: $(head -c 200 "$1")"
  if ls -a "$(dirname "$1")" | grep -q "^\.$(basename "$1")\.tmp"; then fail "a temporary file of $1 was left"; fi
}

# Kills at several moments (tests/e2e/kill_writes.py): during the work, as
# the temporary file appears, at a quarter, half, three quarters and all of
# the finished size; SIGKILL and SIGINT. The target must be the previous
# file or the finished one; SIGINT must leave no temporary file. The meshes
# are big enough (4 and 6 MB) for the kills to meet a file being written;
# the complexes (80 KB) are written too fast to be met reliably, so only
# their kills' outcomes are checked. SIGTERM, handled as SIGINT is, on the
# quick converter only.
kill_writes() { python3 "$SRC/tests/e2e/kill_writes.py" "$@" || fail "a kill of $4 lost or damaged a file"; }
kill_writes --min-write-hits 4 big.mesh -- geo-mesh -q --threads 1 --cell-size 3 "$TESTDATA/faulted.gtc" -o big.mesh
kill_writes --min-write-hits 6 --signals KILL,INT,TERM big.f3grid -- mesh2flac3d -q big.mesh -o big.f3grid
kill_writes --min-write-hits 4 big.vtu -- mesh2vtu -q big.mesh -o big.vtu
kill_writes --min-write-hits 0 big.txt -- geo-quality big.mesh -o big.txt
kill_writes --min-write-hits 0 conformed.gtc -- geo-conform -q --box auto "$TESTDATA/raw_faulted.gtc" -o conformed.gtc
kill_writes --min-write-hits 0 oriented.gtc -- geo-orient -q --up "$TESTDATA/faulted.gtc" -o oriented.gtc
kill_writes --min-write-hits 0 labelled.gtc -- geo-label -q --seeds "$TESTDATA/faulted.seeds" oriented.gtc -o labelled.gtc

# Failing late: the time limit is hit during refinement, after the output was opened
# (geo-mesh opens it before meshing).
echo "$PREVIOUS" > late.mesh
run 1 geo-mesh --threads 1 --cell-size 2 --time-limit 1 "$TESTDATA/faulted.gtc" -o late.mesh
expect_in err "time limit of 1 s was reached"
untouched late.mesh

# Converters given malformed meshes leave their previous output alone.
printf 'MeshVersionFormatted 2\nDimension 3\nVertices 2\n0 0 0 0\n' > truncated.mesh
echo "$PREVIOUS" > late.vtu
run 2 mesh2vtu truncated.mesh -o late.vtu
expect_in err "truncated.mesh:"
untouched late.vtu
echo "$PREVIOUS" > late.f3grid
run 2 mesh2flac3d truncated.mesh -o late.f3grid
expect_in err "truncated.mesh:"
untouched late.f3grid
echo "atomic: ok"
