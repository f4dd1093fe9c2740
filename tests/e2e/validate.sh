# geo-validate end to end: the valid testdata models pass, each broken one is
# rejected naming the right check and surfaces, the JSON report and the problem
# files carry the same findings, bad input exits 2 (the shared real models:
# validate_ring.sh, validate_claudius.sh).
source "$(dirname "$0")/lib.sh"

[ -x "$BIN/geo-validate" ] || fail "$BIN/geo-validate is not built"
[ -e "$TESTDATA/layercake.gtc" ] || skip "testdata/*.gtc are not generated yet"


# --- valid models ---------------------------------------------------------------
for model in layercake faulted lens hardcorner faulted_utm; do
  run 0 geo-validate "$TESTDATA/$model.gtc"
  expect_in out "result: VALID surface complex"
  expect_not_in out "INVALID"
done
# faulted: the fault's tip inside L3 is its only free border (information only).
run 0 geo-validate "$TESTDATA/faulted.gtc"
expect_in out "free-border            info      1 chain"
expect_in out "'fault': open chain of 10 edges, length 80"
run 0 geo-validate --strict "$TESTDATA/layercake.gtc"
# Standard input, as in a pipe.
run 0 sh -c "geo-validate < '$TESTDATA/lens.gtc'"
expect_in out "model: 8 surfaces, 1890 triangles"

# --- broken models ----------------------------------------------------------------
run 1 geo-validate "$TESTDATA/broken_crossing.gtc"
expect_in out "'h1' x 'crossing':"
expect_in out "result: INVALID: surface-intersection"
run 1 geo-validate "$TESTDATA/broken_tjunction.gtc"
expect_in out "t-junction             error     1 problem"
expect_in out "of 'h1' lies inside edge"
expect_in out "of 'west' triangle"
run 1 geo-validate "$TESTDATA/broken_selfintersect.gtc"
expect_in out "self-intersection (16): pairs of triangles of one surface"
expect_in out "  'h2': 16 pairs"
expect_in out "result: INVALID: self-intersection (16 errors"
run 1 geo-validate "$TESTDATA/broken_gap.gtc"
expect_in out "near-gap               error"
expect_in out "'h1' near 'east'"
expect_in out "largest gap 0.0001"
expect_in out "result: INVALID: near-gap"
# A hole in h1 is a leak, which only geo-label can tell from a fault tip: listed, not an error.
run 0 geo-validate --strict "$TESTDATA/broken_hole.gtc"
expect_in out "'h1': closed chain of 6 edges"
# Each error is at a location: surface, triangle and coordinate.
run 1 geo-validate "$TESTDATA/broken_crossing.gtc"
grep -qE "^  1\. 'h1' triangle [0-9]+ x 'crossing' triangle [0-9]+: [a-z]+ at \(" "$WORK/out" || fail "no location in $(cat "$WORK/out")"
# -o FILE: the same report in the file, nothing on standard output, the same exit status.
cp "$WORK/out" crossing_stdout.txt
run 1 geo-validate "$TESTDATA/broken_crossing.gtc" -o crossing.txt
[ ! -s "$WORK/out" ] || fail "geo-validate -o FILE printed on standard output"
cmp -s crossing.txt crossing_stdout.txt || fail "geo-validate -o wrote another report than standard output"
run 0 geo-validate --format json "$TESTDATA/layercake.gtc" --output layercake.json
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["errors"] == 0' layercake.json


# --- JSON ---------------------------------------------------------------------------
run 1 geo-validate --format json "$TESTDATA/broken_selfintersect.gtc"
expect_eq "$(json_get 'd["valid"]')" False "valid"
expect_eq "$(json_get 'd["summary"]["self-intersection"]')" 16 "self-intersection count"
expect_eq "$(json_get 'd["summary"]["surface-intersection"]')" 0 "surface-intersection count"
expect_eq "$(json_get '[c["listed"] for c in d["checks"] if c["name"]=="self-intersection"][0]')" 16 "all listed"
expect_eq "$(json_get '{t["surface"] for p in d["checks"][0]["problems"] for t in p["triangles"]}')" "{'h2'}" "surfaces"
expect_eq "$(json_get 'd["intersections"][0]["pairs"]')" 16 "per-pair summary"
run 1 geo-validate --format json --max-listed 3 "$TESTDATA/broken_selfintersect.gtc"
expect_eq "$(json_get 'len(d["checks"][0]["problems"])')" 3 "--max-listed in JSON"
run 0 geo-validate --format json "$TESTDATA/layercake.gtc"
expect_eq "$(json_get 'd["valid"] and d["errors"] == 0')" True "layercake JSON"

# --- --write-problems ----------------------------------------------------------------
run 1 geo-validate --write-problems "$WORK/problems.obj" "$TESTDATA/broken_selfintersect.gtc"
[ -s "$WORK/problems.obj" ] || fail "no problems.obj"
expect_in "$WORK/problems.obj" "g self-intersection"
faces=$(awk '/^g /{g=$2} /^f /{if (g=="self-intersection") n++} END{print n+0}' "$WORK/problems.obj")
expect_eq "$faces" 32 "two triangles per intersecting pair"
run 1 geo-validate -q --write-problems "$WORK/problems.vtp" "$TESTDATA/broken_tjunction.gtc"
[ -s "$WORK/problems.vtp" ] || fail "no problems.vtp"
expect_in "$WORK/problems.vtp" "check_names"
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
  /usr/bin/python3 - "$WORK/problems.vtp" <<'EOF' || fail "problems.vtp does not hold the T-junction"
import sys, vtk
r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
poly = r.GetOutput()
names = poly.GetFieldData().GetAbstractArray("check_names")
code = [names.GetValue(i) for i in range(names.GetNumberOfValues())].index("t-junction")
check = poly.GetCellData().GetArray("check")
cells = [i for i in range(poly.GetNumberOfCells()) if check.GetValue(i) == code]
kinds = sorted(poly.GetCellType(i) for i in cells)
# the vertex (VTK_VERTEX 1), the edge it lies in (VTK_LINE 3), two triangles (VTK_TRIANGLE 5)
sys.exit(0 if kinds == [1, 3, 5, 5] else 1)
EOF
fi
# No partial file when the report fails, and an unknown extension is a usage error.
run 2 geo-validate --write-problems "$WORK/problems.txt" "$TESTDATA/layercake.gtc"
expect_in err "name the file .vtp"
[ ! -e "$WORK/problems.txt" ] || fail "problems.txt was written"

# --- strict and warnings -------------------------------------------------------------
cat > spike.obj <<'EOF'
v 0 0 0
v 1 0 0
v 1 0.03 0
f 1 2 3
EOF
run 0 geo-validate spike.obj
expect_in out "feature-corner         warning   1 problem"
run 1 geo-validate --strict spike.obj
expect_in out "feature-corner         error     1 problem"
run 0 geo-validate --strict --corner-angle 1 spike.obj
# Close curves: the faulted model's thin layers (2 thick) leave their traces 2 apart.
run 0 geo-validate "$TESTDATA/faulted.gtc"
expect_in out "close-curves           warning   19 problems"
expect_in out "feature curves 2 apart at edges"
run 0 geo-validate --curve-distance 1.5 "$TESTDATA/faulted.gtc"
expect_in out "close-curves           warning   OK"

# --- bad input -------------------------------------------------------------------------
printf 'GEOTET-COMPLEX 1\nVERTICES 2\n0 0 0\n1 x 1\n' > bad.gtc
run 2 geo-validate bad.gtc
expect_in err "geo-validate: error: bad.gtc:4"
run 2 geo-validate "$WORK/missing.gtc"
expect_in err "missing.gtc: cannot open"
run 2 geo-validate --format xml "$TESTDATA/layercake.gtc"
run 2 geo-validate --gap-tolerance -1 "$TESTDATA/layercake.gtc"

echo "validate: all checks passed"
