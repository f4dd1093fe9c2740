# geo-quality end to end: the report, JSON, gates, plots, and --against on a
# unit cube split at z = 0.5 into two boxes ('lower' 1, 'upper' 2) of six
# tetrahedra each, with the labelled complex it comes from.
source "$(dirname "$0")/lib.sh"

cat > cube.mesh <<'EOF'
MeshVersionFormatted 2
# subdomain 1 lower
# subdomain 2 upper
Dimension 3
Vertices
12
0 0 0 0
1 0 0 0
1 1 0 0
0 1 0 0
0 0 0.5 0
1 0 0.5 0
1 1 0.5 0
0 1 0.5 0
0 0 1 0
1 0 1 0
1 1 1 0
0 1 1 0
Triangles
22
1 2 3 1
1 2 6 1
1 3 4 1
1 4 8 1
1 5 6 1
1 5 8 1
2 3 7 1
2 6 7 1
3 4 7 1
4 7 8 1
5 6 7 3
5 6 10 1
5 7 8 3
5 8 12 1
5 9 10 1
5 9 12 1
6 7 11 1
6 10 11 1
7 8 11 1
8 11 12 1
9 10 11 1
9 11 12 1
Tetrahedra
12
1 2 3 7 1
1 2 7 6 1
1 4 7 3 1
1 4 8 7 1
1 5 6 7 1
1 5 7 8 1
5 6 7 11 2
5 6 11 10 2
5 8 11 7 2
5 8 12 11 2
5 9 10 11 2
5 9 11 12 2
End
EOF

# Normals (b-a)x(c-a) point out of the cube, and up on the interface.
cat > cube.gtc <<'EOF'
GEOTET-COMPLEX 1
VERTICES 12
0 0 0
1 0 0
1 1 0
0 1 0
0 0 0.5
1 0 0.5
1 1 0.5
0 1 0.5
0 0 1
1 0 1
1 1 1
0 1 1
SUBDOMAINS 2
SUBDOMAIN 1 "lower"
SUBDOMAIN 2 "upper"
SURFACES 4
SURFACE "bottom" KIND boundary PARTS 1
PART 2 FRONT 0 BACK 1
0 2 1
0 3 2
SURFACE "top" KIND boundary PARTS 1
PART 2 FRONT 0 BACK 2
8 9 10
8 10 11
SURFACE "interface" KIND horizon PARTS 1
PART 2 FRONT 2 BACK 1
4 5 6
4 6 7
SURFACE "sides" KIND boundary PARTS 2
PART 8 FRONT 0 BACK 1
0 1 5
0 5 4
1 2 6
1 6 5
2 3 7
2 7 6
3 0 4
3 4 7
PART 8 FRONT 0 BACK 2
4 5 9
4 9 8
5 6 10
5 10 9
6 7 11
6 11 10
7 4 8
7 8 11
END
EOF

# The text report: tables for the whole mesh and per named subdomain, bands, histograms.
run 0 geo-quality cube.mesh
expect_in out "Whole mesh: 12 tetrahedra, volume 1, 0 negative, 0 zero"
expect_in out "Subdomain 1 'lower': 6 tetrahedra, volume 0.5"
expect_in out "Subdomain 2 'upper'"
for word in min_dihedral radius_ratio mmg_q ortho_skew b_normalized excellent "<=0.2" "####" "Result: PASS"; do
  expect_in out "$word"
done
expect_in out "Structure: 0 isolated vertices, 0 triangles on no tetrahedron, 0 faces of three or more tetrahedra, 0 boundary and interface faces with no triangle"
[ ! -s err ] || fail "unexpected messages: $(cat err)"

# Structure: a triangle on no tetrahedron (FLAC3D face groups need zone faces)
# and an unused vertex fail; an interface face without its triangle is reported.
awk '/^Vertices$/ { print; getline; print $1 + 1; next }
     /^Triangles$/ { print "13 13 13 0"; print; getline; print; print "1 3 11 1"; next }
     /^5 6 7 3$/ { next } { print }' cube.mesh > broken.mesh
python3 - broken.mesh <<'PY'
import sys  # the edit above: 13 vertices, 22 triangles (one stray, one interface face dropped)
t = open(sys.argv[1]).read().split()
assert t[t.index("Vertices") + 1] == "13" and t[t.index("Triangles") + 1] == "22", "broken.mesh is not as meant"
PY
run 1 geo-quality broken.mesh
expect_in out "Structure: 1 isolated vertices, 1 triangles on no tetrahedron, 0 faces of three or more tetrahedra, 1 boundary and interface faces with no triangle (their surfaces' face groups have holes there)"
expect_in err "geo-quality: error: broken.mesh: 1 vertices are used by no tetrahedron; first: 13"
expect_in err "geo-quality: error: broken.mesh: 1 triangles are not a face of any tetrahedron (FLAC3D face groups must be zone faces); first: 1"
expect_not_in err "face groups have holes"

# Standard input, and -o writes the report to a file instead of stdout.
run 0 geo-quality -o report.txt - < cube.mesh
[ -s report.txt ] && [ ! -s out ] || fail "-o report.txt did not take the report"
expect_in report.txt "geo-quality report: <stdin>"

# JSON: valid (no NaN or Infinity), complete, the same bytes on every run.
run 0 geo-quality --format json cube.mesh
cp out first.json
python3 - out <<'EOF'
import json, sys
def bad(c): sys.exit("non-JSON constant " + c)
d = json.load(open(sys.argv[1]), parse_constant=bad)
assert d["passed"] is True and d["failures"] == [], d["failures"]
assert d["tetrahedra"] == 12 and d["vertices"] == 12 and d["triangles"] == 22
assert d["structure"] == {"isolated_vertices": 0, "stray_triangles": 0, "crowded_faces": 0, "uncovered_faces": 0}, d["structure"]
assert [s["name"] for s in d["subdomains"]] == ["lower", "upper"]
w = d["whole_mesh"]["metrics"]
for m in ("volume", "b", "b_normalized", "skew", "aspect_ratio", "orthogonality", "ortho_skew",
          "radius_ratio", "min_dihedral", "max_dihedral", "radius_edge", "mmg_q"):
    for s in ("min", "p1", "p5", "median", "mean", "p99", "max"):
        assert isinstance(w[m][s], float) or isinstance(w[m][s], int), (m, s)
    h = w[m]["histogram"]
    assert sum(h["counts"]) + h["below"] + h["above"] == 12, (m, h)
assert abs(w["volume"]["mean"] - 1 / 12) < 1e-15
assert set(w["skew"]["ansys_bands"]) == {"excellent", "good", "fair", "poor", "bad"}
EOF
run 0 geo-quality --format json cube.mesh
cmp -s out first.json || fail "JSON differs between two runs"

# Gates: passing, failing (exit 1, each failure on stderr), malformed (exit 2).
run 0 geo-quality -q -o /dev/null --require 'min_dihedral>=10' --require 'negative_volumes==0' \
  --require 'lower:skew.p99<0.9' --require '2:tetrahedra==6' cube.mesh
run 1 geo-quality -o /dev/null --require 'min_dihedral>=60' --require 'upper:aspect_ratio<1.5' \
  --require 'skew.median<1' cube.mesh
expect_in err "geo-quality: error: --require 'min_dihedral>=60': min_dihedral min is"
expect_in err "--require 'upper:aspect_ratio<1.5': aspect_ratio max is"
expect_not_in err "skew.median<1"
# Any percentile, as a gate and in the JSON report.
run 0 geo-quality --format json --require 'radius_ratio.p10>=0.1' --require 'lower:min_dihedral.p90>0' cube.mesh
python3 - out <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
w = d["whole_mesh"]["metrics"]["radius_ratio"]
assert w["p5"] <= w["p10"] <= w["median"], w
assert "p90" in d["subdomains"][0]["metrics"]["min_dihedral"], d["subdomains"][0]["metrics"]["min_dihedral"].keys()
assert all(r["passed"] for r in d["requirements"]), d["requirements"]
EOF
run 1 geo-quality -o /dev/null --require 'radius_ratio.p10>=0.999' cube.mesh
expect_in err "--require 'radius_ratio.p10>=0.999': radius_ratio p10 is"
run 2 geo-quality --require 'radius_ratio.p101>=0.5' cube.mesh
expect_in err "or pN for another percentile"
run 2 geo-quality --require 'min_dihedral>>10' cube.mesh
expect_in err "expected a finite number"
run 2 geo-quality --require 'min_angle>=10' cube.mesh
expect_in err "unknown metric 'min_angle'; expected one of"
run 2 geo-quality --require 'shale:skew<1' cube.mesh
expect_in err "no subdomain 'shale'; it has 1 'lower', 2 'upper'"

# Plots: one SVG per metric, well-formed XML, renderable.
run 0 geo-quality -o /dev/null --plot plots cube.mesh
for m in volume b b_normalized skew aspect_ratio orthogonality ortho_skew radius_ratio min_dihedral max_dihedral \
  radius_edge mmg_q; do
  [ -s "plots/$m.svg" ] || fail "plots/$m.svg is missing"
done
python3 -c 'import sys, xml.etree.ElementTree as E; [E.parse(f) for f in sys.argv[1:]]' plots/*.svg
expect_in plots/skew.svg "Equivolume skew"
if command -v rsvg-convert >/dev/null; then
  rsvg-convert plots/min_dihedral.svg -o min_dihedral.png
  [ -s min_dihedral.png ] || fail "rsvg-convert made no PNG"
fi
: > notadir
run 2 geo-quality -o /dev/null --plot notadir cube.mesh
expect_in err "--plot needs a folder"

# Fidelity: the mesh of the model passes...
run 0 geo-quality --against cube.gtc cube.mesh
expect_in out "Fidelity against the model"
expect_in out "1 'lower'"

# ...a mislabelled tetrahedron fails both strata...
sed 's/^5 6 7 11 2$/5 6 7 11 1/' cube.mesh > mislabelled.mesh
run 1 geo-quality -o /dev/null --against cube.gtc mislabelled.mesh
expect_in err "stratum 1 'lower': mesh volume 0.5833333333 against 0.5"
expect_in err "stratum 2 'upper': mesh volume 0.4166666667 against 0.5"
run 0 geo-quality -o /dev/null --against cube.gtc --max-volume-error 0.2 mislabelled.mesh

# ...a removed stratum fails and is named...
awk '/^Tetrahedra$/ {t = 1; print; getline; print 6; next} t && / 2$/ {next} {print}' cube.mesh > removed.mesh
run 1 geo-quality -o /dev/null --against cube.gtc removed.mesh
expect_in err "stratum 2 'upper': mesh volume 0 against 0.5"
expect_in err "missing from the mesh"
expect_not_in err "stratum 1"

# ...a shifted mesh keeps its volumes but fails on distance...
awk 'f && n < 12 {$1 += 0.05; n++} /^12$/ && !f {f = 1} {print}' cube.mesh > shifted.mesh
run 1 geo-quality -o /dev/null --against cube.gtc shifted.mesh
expect_in err "--max-distance 0.01"
expect_not_in err "--max-volume-error"
run 0 geo-quality -o /dev/null --against cube.gtc --max-distance 0.05 shifted.mesh

# ...surfaces are measured against their own: the cube's are on them; the
# hardcorner model's 1-degree wedge between its faults, which geo-mesh's
# defaults do not resolve, puts triangles of fault_a off fault_a (on
# fault_b, where the vertex check against any surface sees nothing)...
# The cube's mesh names no surfaces: measured by its vertices only, and a note says so.
run 0 geo-quality --against cube.gtc cube.mesh --max-surface-distance 1e-9 --format json -o cube.json
python3 - cube.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["fidelity"]
assert f["max_surface_distance_limit"] == 1e-9, f["max_surface_distance_limit"]
assert f["surfaces"] == [], f["surfaces"]
assert [n for n in f["notes"] if "without a name (1, 3)" in n], f["notes"]
PY
run 0 geo-mesh "$TESTDATA/hardcorner.gtc" -o wedge.mesh
run 0 geo-quality --against "$TESTDATA/hardcorner.gtc" wedge.mesh -o wedge.txt
expect_in wedge.txt "Surfaces against their own (vertices, centroids, edge midpoints; limit none"
python3 - wedge.txt <<'PY'
import re, sys
rows = {m.group(1): float(m.group(2)) for m in re.finditer(r"^  \d+ '(\w+)'\s+\d+\s+(\S+)", open(sys.argv[1]).read(), re.M)}
assert rows["fault_a"] > 0.002 and rows["fault_b"] > 0.002, rows
assert rows["top"] < 1e-9 and rows["bottom"] < 1e-9, rows  # planes, on them
PY
run 1 geo-quality --against "$TESTDATA/hardcorner.gtc" wedge.mesh --max-surface-distance 0.002 -o /dev/null
expect_in err "surface 9 'fault_a': its triangles are up to"
expect_in err "away from the model's surface, at ("
expect_in err "more than --max-surface-distance 0.002"
expect_not_in err "'top'"

# Numbers that fill their column stay apart: the cube at the scale of a
# RING model (volumes near 1e10) has every row of its tables in words.
awk 'f == 1 && n < 12 {$1 *= 3001.7; $2 *= 3001.7; $3 *= 3001.7; n++} /^VERTICES 12$/ {f = 1} {print}' cube.gtc > big.gtc
awk 'f == 1 && n < 12 {$1 *= 3001.7; $2 *= 3001.7; $3 *= 3001.7; n++} /^12$/ && !f {f = 1} {print}' cube.mesh > big.mesh
run 0 geo-quality --against big.gtc big.mesh -o big.txt
expect_in big.txt "1.352296301e+10 1.352296301e+10"
python3 - big.txt <<'PY'
import re, sys
for line in open(sys.argv[1]):
    glued = re.search(r"\d[eE][+-]\d+\d\.\d", line) or re.search(r"\de[+-]\d\d\d", line)
    assert not glued, "columns run together: " + line
PY

# ...and a model without labels is a usage error.
sed 's/FRONT 0 BACK 1/FRONT -1 BACK -1/' cube.gtc > unlabelled.gtc
run 2 geo-quality --against unlabelled.gtc cube.mesh
expect_in err "surface 'bottom': part 1 has unknown sides"

# Inverted and flat tetrahedra fail the mesh.
sed 's/^1 2 3 7 1$/1 2 7 3 1/' cube.mesh > inverted.mesh
run 1 geo-quality -o /dev/null inverted.mesh
expect_in err "geo-quality: error: inverted.mesh: 1 tetrahedra with negative volume; first: 1 (subdomain 1)"
sed 's/^1 2 3 7 1$/1 2 3 4 1/' cube.mesh > flat.mesh
run 1 geo-quality -o /dev/null --require 'zero_volumes==1' flat.mesh
expect_in err "1 tetrahedra with zero volume"

# Unreadable input names the file and line.
printf 'MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 x 0\nEnd\n' > broken.mesh
run 2 geo-quality broken.mesh
expect_in err "broken.mesh:5"
run 2 geo-quality missing.mesh
expect_in err "missing.mesh"
run 2 geo-quality --format xml cube.mesh

echo "quality: ok"
