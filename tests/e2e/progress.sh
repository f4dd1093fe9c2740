# Progress on a terminal: geo-mesh's phases show live counts while they run
# (refinement: vertices and tetrahedra growing; the sliver removal: its
# stage and steps), the converters and geo-quality show their reading and
# writing; lines fit the terminal; and none of it reaches a file or a pipe,
# or changes an output byte.
source "$(dirname "$0")/lib.sh"
# A chroot or container without /dev/pts has no pseudo-terminal to draw on.
python3 -c 'import os, pty; [os.close(fd) for fd in pty.openpty()]' 2>/dev/null ||
  skip "no pseudo-terminal can be opened here (is /dev/pts mounted?): progress on a terminal is not testable"
term() { python3 "$SRC/tests/e2e/on_terminal.py" "$@"; }

# One thread, so that the two meshes can be compared byte for byte.
mesh_args=("$TESTDATA/faulted.gtc" --cell-size 1.8 --threads 1)
term drawn 60 geo-mesh "${mesh_args[@]}" -o on_terminal.mesh || fail "geo-mesh on a terminal exited $?"
run 0 geo-mesh "${mesh_args[@]}" -o in_pipe.mesh
cmp -s on_terminal.mesh in_pipe.mesh || fail "the mesh made on a terminal differs from the one made without"
if grep -q $'\r' "$WORK/err" || grep -q $'\033' "$WORK/err"; then
  fail "progress drawn into a pipe: $(head -c 300 "$WORK/err" | od -c | head -5)"
fi

python3 - drawn 60 <<'PY'
import re, sys
text = open(sys.argv[1], "rb").read().decode("utf-8", "replace")
columns = int(sys.argv[2])
# Each redraw starts with "\r\033[K"; what follows up to the next one is a line as drawn.
lines = [part.split("\n")[0].rstrip("\r") for part in text.split("\r\033[K")[1:]]
def fail(message):
    sys.exit("FAIL: " + message + "\n--- drawn:\n" + "\n".join(lines[:80]))
too_long = [l for l in lines if len(l) >= columns]
if too_long:
    fail(f"{len(too_long)} lines do not fit {columns} columns, such as {too_long[0]!r}")
def counts(phase, word):
    found = []
    for l in lines:
        m = re.match(rf"geo-mesh: {phase} ([0-9.]+)(k|M)? (of ~[0-9.]+[kM]? )?{word}", l)
        if m:
            found.append(float(m.group(1)) * {"k": 1e3, "M": 1e6, None: 1}[m.group(2)])
    return found
refinement = counts("refinement", "vertices")
if len(refinement) < 2:
    fail(f"refinement showed {len(refinement)} live vertex counts, expected at least 2")
if refinement != sorted(refinement) or refinement[0] == refinement[-1]:
    fail(f"refinement's vertex counts do not grow: {refinement}")
stages = [l for l in lines if re.match(r"geo-mesh: improve (bulk flips|smoothing|sliver pass), [0-9.]+[kM]? of [0-9.]+", l)]
if not stages:
    fail("the sliver removal showed no stage with its steps")
print(f"ok: {len(refinement)} refinement counts ({refinement[0]:.0f} to {refinement[-1]:.0f}), {len(stages)} improve lines")
PY

# A mesh of 2M tetrahedra takes long enough to write and read to show it
# (progress shows after 0.2 s): geo-mesh's writing, then the converters'
# and geo-quality's reading and writing, each ending at 100%.
term drawn_big 80 geo-mesh "$TESTDATA/faulted.gtc" --cell-size 1 -o big.mesh || fail "geo-mesh on a terminal exited $?"
expect_in drawn_big "geo-mesh: writing 100%"
term drawn_flac 80 mesh2flac3d big.mesh -o grid.f3grid || fail "mesh2flac3d on a terminal exited $?"
term drawn_vtu 80 mesh2vtu big.mesh -o grid.vtu || fail "mesh2vtu on a terminal exited $?"
term drawn_quality 80 geo-quality big.mesh -o quality.txt || fail "geo-quality on a terminal exited $?"
for pair in "drawn_flac:mesh2flac3d: reading" "drawn_flac:mesh2flac3d: writing 100%" \
            "drawn_vtu:mesh2vtu: reading" "drawn_vtu:mesh2vtu: writing 100%" \
            "drawn_quality:geo-quality: reading" "drawn_quality:geo-quality: metrics 100%"; do
  expect_in "${pair%%:*}" "${pair#*:}"
done
# Without a terminal the same runs draw nothing.
run 0 mesh2flac3d big.mesh -o grid2.f3grid
[ ! -s "$WORK/err" ] || fail "mesh2flac3d wrote to stderr without a terminal: $(head -c 300 "$WORK/err")"
cmp -s grid.f3grid grid2.f3grid || fail "the grid written on a terminal differs from the one written without"
echo "ok: progress on a terminal only, outputs unchanged"
