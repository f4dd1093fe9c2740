# geo-orient on the project's models: orientation rules, pipes, errors.
source "$(dirname "$0")/lib.sh"

# --up: every horizon triangle faces +z afterwards; the output is a complex that reads back.
run 0 geo-orient --up "$TESTDATA/layercake.gtc" -o up.gtc
python3 - up.gtc <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
assert lines[0] == "GEOTET-COMPLEX 1", lines[0]
i = lines.index(next(l for l in lines if l.startswith("VERTICES")))
n = int(lines[i].split()[1]); V = [tuple(map(float, l.split())) for l in lines[i + 1:i + 1 + n]]
surface, checked = None, 0
for l in lines[i + 1 + n:]:
    w = l.split()
    if not w: continue
    if w[0] == "SURFACE": surface = l.split('"')[1]; continue
    if w[0] in ("PART", "SUBDOMAINS", "SUBDOMAIN", "SURFACES", "END"): continue
    if surface in ("h1", "h2"):
        a, b, c = (V[int(x)] for x in w)
        nz = (b[0]-a[0])*(c[1]-a[1]) - (b[1]-a[1])*(c[0]-a[0])
        assert nz > 0, (surface, w)
        checked += 1
assert checked > 10, checked
PY

# Pipes: stdin to stdout, and labels stay true when orientation flips labelled parts.
run 0 bash -c "cat '$TESTDATA/faulted.gtc' | geo-orient --point=50,40,-10 | geo-orient --up > piped.gtc"
expect_in piped.gtc "GEOTET-COMPLEX 1"
run 0 geo-label piped.gtc --seeds "$TESTDATA/faulted.seeds" -o relabelled.gtc
run 0 geo-label "$TESTDATA/faulted.gtc" --seeds "$TESTDATA/faulted.seeds" -o direct.gtc
# Flipping swapped the pairs with the triangles: the no-seed check of the flipped file agrees with the geometry.
run 0 geo-label piped.gtc -o checked.gtc
expect_in err "checked and completed"
# The three labellings name the same stratum on each geometric side of every
# triangle: where orienting flipped a triangle, its part's FRONT and BACK swapped.
python3 - direct.gtc relabelled.gtc checked.gtc <<'PY'
import sys
def sides(path):
    """{(sorted vertex coordinates): (subdomain on the side its normal points to, the other)}."""
    lines = open(path).read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.startswith("VERTICES"))
    n = int(lines[i].split()[1])
    V = [tuple(map(float, l.split())) for l in lines[i + 1:i + 1 + n]]
    out, pair, k = {}, None, i + 1 + n
    while k < len(lines):
        w = lines[k].split()
        k += 1
        if w and w[0] == "PART":
            front, back = int(w[w.index("FRONT") + 1]), int(w[w.index("BACK") + 1])
            for _ in range(int(w[1])):
                t = [V[int(x)] for x in lines[k].split()]
                k += 1
                key = tuple(sorted(t))
                # Orientation against the sorted order: an even permutation keeps it.
                order = [key.index(p) for p in t]
                even = sum(order[a] > order[b] for a in range(3) for b in range(a + 1, 3)) % 2 == 0
                out[key] = (front, back) if even else (back, front)
    return out
direct, relabelled, checked = (sides(p) for p in sys.argv[1:])
assert len(direct) > 1000 and direct.keys() == relabelled.keys() == checked.keys(), "the triangles differ"
for name, other in (("relabelled", relabelled), ("checked", checked)):
    wrong = [t for t in direct if direct[t] != other[t]]
    assert not wrong, f"{name}: {len(wrong)} triangles with other strata on their sides, such as {wrong[0]}"
PY

# A reference point on a surface is rejected (exit 1), with the surface named; nothing is written.
run 1 geo-orient --point=50,40,22.5 "$TESTDATA/lens.gtc" -o never.gtc
expect_in err "geo-orient: error:"
expect_in err "lies on surface 'h1'"
[ ! -e never.gtc ] || fail "a failed run left never.gtc"

# Usage and input errors: exit 2 with the file and line.
run 2 geo-orient --point 1,2 "$TESTDATA/lens.gtc"
expect_in err "expected X,Y,Z or NAME=X,Y,Z"
printf 'GEOTET-COMPLEX 1\nVERTICES 2\n0 0 0\n' > truncated.gtc
run 2 geo-orient truncated.gtc
expect_in err "truncated.gtc:3: unexpected end of file"
run 2 geo-orient missing.gtc
expect_in err "missing.gtc: cannot open the file"
run 0 geo-orient --version
expect_in out "geo-orient (GeoTet)"
