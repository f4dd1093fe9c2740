# geo-conform on a real model: Claudius (Loop3D's implicit benchmark, GemPy's
# five sheets: the fault crosses the four horizons without shared edges, the
# sheets stop a grid cell short of the box on two sides, degenerate
# triangles, marching-cubes bubbles), with the benchmark's box, through the
# whole method to a FLAC3D grid. Skipped without ../shared/data.
source "$(dirname "$0")/lib.sh"
C=$SHARED/claudius
require_shared claudius/Claudius_surfaces_4.vtp
BOX=548800,7816600,-11010,552500,7822000,-8400

run 1 geo-validate "$C"/Claudius_surfaces_{0,1,2,3,4}.vtp
run 0 geo-conform "$C"/Claudius_surfaces_{0,1,2,3,4}.vtp --box $BOX --format json --report report.json -o conformed.gtc
python3 - report.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
s = {x["name"]: x for x in r["surfaces"]}
assert r["input_precision"] == 0.5, r["input_precision"]       # Float32 northings
assert s["Claudius_surfaces_3"]["clean"]["degenerate_removed"] == 4
assert s["Claudius_surfaces_3"]["clean"]["holes_filled"] > 0    # marching-cubes holes
assert "top" in s["Claudius_surfaces_3"]["extend"]["to"]         # the fault stopped 87 m below the top
for h in ("Claudius_surfaces_0", "Claudius_surfaces_1", "Claudius_surfaces_2"):
    assert {"east", "north"} <= set(s[h]["extend"]["to"]), h   # a grid cell short of x and y max
    assert s[h]["free_borders"]["chains"] == 0, h
assert s["Claudius_surfaces_4"]["clean"]["bubbles_removed"] > 0
pairs = {frozenset((c["a"], c["b"])) for c in r["crossings"]}
for h in ("Claudius_surfaces_0", "Claudius_surfaces_1", "Claudius_surfaces_2", "Claudius_surfaces_4"):
    assert frozenset((h, "Claudius_surfaces_3")) in pairs, h
PY
run 0 geo-validate conformed.gtc
expect_in out "result: VALID"
expect_in out "free-border            info      OK"
run 0 bash -c "set -o pipefail; geo-orient --up --outward conformed.gtc |
  geo-label --seeds '$SRC/examples/claudius/claudius.seeds' --auto-name -o labelled.gtc"
for s in above_A A_B B_C C_D; do expect_in err "'$s'"; done
run 0 bash -c "set -o pipefail; geo-mesh labelled.gtc --cell-size 150 --facet-size 150 --facet-distance 20 \
  --edge-size 150 --edge-min-size 10 | tee model.mesh | mesh2flac3d -o model.f3grid"
for s in above_A A_B B_C C_D; do expect_in model.f3grid "ZGROUP \"$s\""; done
expect_in model.f3grid 'FGROUP "Claudius_surfaces_3"'
# The mesh fills the box (within 0.1 percent); the four seeded strata within
# 1 percent of what their conformed surfaces enclose.
mesh_tools volumes model.mesh > volumes.txt
python3 - volumes.txt labelled.gtc <<'PY'
import sys
mesh = {k: float(v) for k, v in (line.split() for line in open(sys.argv[1]))}
box = 3700.0 * 5400.0 * 2610.0
total = sum(mesh.values())
assert abs(total - box) <= 1e-3 * box, f"mesh volume {total} against the box's {box}"
PY
# (geo-quality's own verdict is not asked for: the small build-up cells below
# horizon D miss 1 percent at these sizes, see the man page of geo-mesh.)
geo-quality model.mesh --against labelled.gtc --format json -o quality.json > /dev/null 2>&1 || true
python3 - quality.json <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))
strata = {s["name"]: s for s in q["fidelity"]["strata"]}
for name in ("above_A", "A_B", "B_C", "C_D"):
    e = strata[name]["relative_error"]
    assert e <= 0.01, f"{name}: volume error {e}"
PY
echo "conform_claudius: ok"
