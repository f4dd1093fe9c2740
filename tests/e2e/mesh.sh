# geo-mesh end to end: output contents, standard input, byte-identical
# sequential runs, the thin-layer rule (warning, --strict-sizes), the guards
# (--max-vertices, --vertex-budget, --time-limit) writing nothing, unlabelled input,
# the default grading and the bulk it gives.
source "$(dirname "$0")/lib.sh"
[ -e "$TESTDATA/layercake.gtc" ] || skip "testdata/layercake.gtc is absent"

no_leftovers() {  # no output, no temporary file beside it
  [ ! -e "$1" ] || fail "$1 was written"
  if ls -a "$(dirname "$1")" | grep -q "^\.$(basename "$1")\.tmp"; then fail "a temporary file of $1 was left"; fi
}

# A coarse mesh of the layer cake, from a file and from standard input.
run 0 geo-mesh --threads 1 --cell-size 20 "$TESTDATA/layercake.gtc" -o cake.mesh
expect_in cake.mesh "MeshVersionFormatted"
expect_in cake.mesh "# subdomain 2 middle"
expect_in cake.mesh "# surface 1 h1"
expect_in cake.mesh "Tetrahedra"
expect_in cake.mesh "Triangles"
expect_in cake.mesh "Edges"
expect_in err "tetrahedra"
run 0 geo-mesh --threads 1 --cell-size 20 --input-format gtc < "$TESTDATA/layercake.gtc"
cp out stdin.mesh
expect_in stdin.mesh "Tetrahedra"
# The bulk with default sizes: cells graded from the surface triangles (a
# -v note per stratum), radius ratio p5 0.6 and median 0.85 in geo-quality's
# gates, more tetrahedra than one size per stratum (--grade 0), which misses
# the median. A cell size given is one size, the same bytes as with --grade 0.
run 0 geo-mesh -v --threads 1 "$TESTDATA/lens.gtc" -o lens_graded.mesh
expect_in err "graded from the surface triangles at 0.1"
run 0 geo-quality lens_graded.mesh --require 'radius_ratio.p5>=0.6' --require 'radius_ratio.median>=0.85'
run 0 geo-mesh -v --threads 1 --grade 0 "$TESTDATA/lens.gtc" -o lens_one_size.mesh
expect_in err ", one size"
run 1 geo-quality lens_one_size.mesh --require 'radius_ratio.median>=0.85'
python3 - lens_graded.mesh lens_one_size.mesh <<'PY'
import sys
def tets(path):
    lines = open(path).read().split("\n")
    return int(lines[lines.index("Tetrahedra") + 1])
graded, one_size = tets(sys.argv[1]), tets(sys.argv[2])
assert graded > 2 * one_size, f"graded {graded} tetrahedra, one size {one_size}"
PY
run 0 geo-mesh --threads 1 --cell-size 7 "$TESTDATA/lens.gtc" -o lens_sized.mesh
run 0 geo-mesh --threads 1 --cell-size 7 --grade 0 "$TESTDATA/lens.gtc" -o lens_sized_one.mesh
cmp lens_sized.mesh lens_sized_one.mesh || fail "a given cell size was graded"

# CGAL's exuder: off by default, run with --exude (its step count a -v note).
run 0 geo-mesh -v --threads 1 --cell-size 20 "$TESTDATA/layercake.gtc" -o noexude.mesh
expect_not_in err "geo-mesh: exude"
run 0 geo-mesh -v --threads 1 --cell-size 20 --exude "$TESTDATA/layercake.gtc" -o exude.mesh
expect_in err "geo-mesh: exude: "
expect_in err " steps of at most "
expect_in exude.mesh "Tetrahedra"
# Byte-identical output with one thread: e2e.determinism (the whole pipeline).
# Two threads: a valid mesh (not necessarily the same).
run 0 geo-mesh --threads 2 --cell-size 20 "$TESTDATA/layercake.gtc" -o parallel.mesh
expect_in parallel.mesh "Tetrahedra"
# Every option at its default (every core, CGAL's parallel mesher): the faulted
# model with its thin layers keeps 10 degrees and every stratum's volume.
run 0 geo-mesh "$TESTDATA/faulted.gtc" -o defaults.mesh
run 0 geo-quality defaults.mesh --against "$TESTDATA/faulted.gtc" --require 'min_dihedral>=10'
expect_in out "Result: PASS"
expect_in out " 0 boundary and interface faces with no triangle"
# At the bench's size CGAL's parallel mesher leaves surface facets with no
# cell of the model on either side (8-20 of them): none may reach the file as
# a triangle on no tetrahedron, which mesh2flac3d refuses.
run 0 geo-mesh --threads 2 --cell-size 2.2 "$TESTDATA/faulted.gtc" -o parallel-fine.mesh
run 0 geo-quality parallel-fine.mesh
expect_in out "Structure: 0 isolated vertices, 0 triangles on no tetrahedron, 0 faces of three or more tetrahedra, 0 boundary and interface faces with no triangle"
run 0 mesh2flac3d parallel-fine.mesh -o parallel-fine.f3grid

# The sliver removal reports what it did; --no-improve leaves CGAL's mesh.
run 0 geo-mesh -v --cell-size 12 --improve-angle 14 --improve-passes 5 "$TESTDATA/layercake.gtc" -o improved.mesh
expect_in err "improve: "
expect_in err "below 14.0 or above 160.0 deg"
run 0 geo-mesh -v --cell-size 12 --no-improve "$TESTDATA/layercake.gtc" -o raw.mesh
expect_not_in err "improve: "
# The bulk stage (on by default) raises the radius ratio's p5 and median over
# the sliver removal alone (--smooth 0), and the largest angle stays under
# --improve-max-angle; with two threads the same mesh as with one.
run 0 geo-mesh -v --threads 1 --cell-size 4 --smooth 0 "$TESTDATA/lens.gtc" -o alone.mesh
run 0 geo-mesh -v --threads 1 --cell-size 4 "$TESTDATA/lens.gtc" -o bulk.mesh
expect_in err "sweeps)"
for f in alone bulk; do
  run 0 geo-quality --format json "$f.mesh"
  cp out "$f.json"
done
python3 - alone.json bulk.json <<'EOF'
import json, sys
a, b = (json.load(open(f))["whole_mesh"]["metrics"] for f in sys.argv[1:3])
print("lens at cell size 4: radius ratio p5 %.3f -> %.3f, median %.3f -> %.3f, largest angle %.1f -> %.1f"
      % (a["radius_ratio"]["p5"], b["radius_ratio"]["p5"], a["radius_ratio"]["median"], b["radius_ratio"]["median"],
         a["max_dihedral"]["max"], b["max_dihedral"]["max"]))
assert b["radius_ratio"]["p5"] > a["radius_ratio"]["p5"] + 0.02, "p5 not raised"
assert b["radius_ratio"]["median"] > a["radius_ratio"]["median"], "median not raised"
assert b["min_dihedral"]["min"] >= 12 and b["max_dihedral"]["max"] <= 160, (b["min_dihedral"]["min"], b["max_dihedral"]["max"])
EOF
run 0 geo-quality bulk.mesh --against "$TESTDATA/lens.gtc" --require 'radius_ratio.p5>=0.5'
run 0 geo-mesh --threads 1 --cell-size 4 --improve-max-angle 150 "$TESTDATA/lens.gtc" -o max150.mesh
run 0 geo-quality max150.mesh --require 'max_dihedral<=150'
# Grading: fewer tetrahedra than the uniform size at the surfaces.
run 0 geo-mesh --cell-size 5 "$TESTDATA/layercake.gtc" -o uniform.mesh
run 0 geo-mesh --cell-size 25 --facet-size 5 --grade 0.3 "$TESTDATA/layercake.gtc" -o graded.mesh
uniform=$(awk '/^Tetrahedra/ { getline; print; exit }' uniform.mesh)
graded=$(awk '/^Tetrahedra/ { getline; print; exit }' graded.mesh)
[ "$graded" -lt "$uniform" ] || fail "graded mesh has $graded tetrahedra, uniform $uniform"
for bad in "--grade -1" "--improve-angle 0" "--improve-angle 80" "--improve-passes -1" "--improve-max-angle 70" \
  "--improve-max-angle 180" "--smooth -1"; do
  # shellcheck disable=SC2086
  run 2 geo-mesh $bad --cell-size 12 "$TESTDATA/layercake.gtc" -o bad.mesh
  expect_in err "geo-mesh: error: ${bad%% *}: "
  no_leftovers bad.mesh
done

# A memory budget below what the process holds before meshing is named as such.
run 2 geo-mesh --max-memory 1K --cell-size 12 "$TESTDATA/layercake.gtc" -o small-budget.mesh
expect_in err "geo-mesh: error: --max-memory: 0.0009766 MB is below the "
no_leftovers small-budget.mesh

# Paper-like sizes on the faulted model: the thin layers' rule says what it refines.
run 0 geo-mesh -v --threads 1 --cell-size 20 --facet-distance 2 "$TESTDATA/faulted.gtc" -o faulted.mesh
expect_in err "stratum 'thin1' (2) is 2 thick"
expect_in err "the requested facet distance 2 cannot resolve it; using 0.4"
expect_not_in err "differs from the volume its surfaces enclose"
expect_in err "'thin2': volume"
expect_in err "voxel locator: "
# The voxel grid answers CGAL's queries with CGAL's own answers: without it, and
# with a coarse one, the same bytes (faulted: thin layers, a fault ending inside
# a stratum; hardcorner: two faults at 1 degree).
GEOTET_VOXELS=0 run 0 geo-mesh --threads 1 --cell-size 20 --facet-distance 2 "$TESTDATA/faulted.gtc" -o faulted-novoxels.mesh
cmp -s faulted.mesh faulted-novoxels.mesh || fail "the voxel grid changed the faulted mesh"
for voxels in 0 20000; do
  GEOTET_VOXELS=$voxels run 0 geo-mesh --threads 1 "$TESTDATA/hardcorner.gtc" -o hardcorner-$voxels.mesh
done
run 0 geo-mesh --threads 1 "$TESTDATA/hardcorner.gtc" -o hardcorner-default.mesh
cmp -s hardcorner-0.mesh hardcorner-default.mesh || fail "the voxel grid changed the hardcorner mesh"
cmp -s hardcorner-0.mesh hardcorner-20000.mesh || fail "a coarse voxel grid changed the hardcorner mesh"
run 1 geo-mesh --strict-sizes --threads 1 --cell-size 20 --facet-distance 2 "$TESTDATA/faulted.gtc" -o strict.mesh
expect_in err "geo-mesh: error: stratum 'thin1' (2): "
expect_in err "--strict-sizes"
no_leftovers strict.mesh
run 1 geo-mesh --cell-size nonesuch=3 "$TESTDATA/faulted.gtc" -o bad.mesh
expect_in err "no stratum is named 'nonesuch'"
run 2 geo-mesh --cell-size abc "$TESTDATA/faulted.gtc" -o bad.mesh
expect_in err "expected a number"

# Guards write nothing.
run 1 geo-mesh --threads 1 --max-vertices 300 "$TESTDATA/faulted.gtc" -o max.mesh
expect_in err "reached --max-vertices 300"
no_leftovers max.mesh
# The default budget comes from the model: the faulted model's sizes call for
# about 2,800 vertices (its mesh has 11,600), so a budget of 1 stops there.
run 0 geo-mesh -v --threads 1 "$TESTDATA/faulted.gtc" -o budget.mesh
expect_in err "the sizes call for about 2825 vertices; meshing stops at 282483 (--vertex-budget)"
run 1 geo-mesh --threads 1 --vertex-budget 1 "$TESTDATA/faulted.gtc" -o budget.mesh
expect_in err "meshing stopped during refinement: it reached 2825 vertices, its budget of 1 times the 2825 its sizes call for (--vertex-budget)"
expect_in err "raise --vertex-budget; nothing was written"
[ "$(cat budget.mesh | head -c 20)" = "MeshVersionFormatted" ] || fail "the finished budget.mesh was changed"
run 1 geo-mesh --threads 1 --vertex-budget 1 --max-vertices 1000 "$TESTDATA/faulted.gtc" -o small.mesh
expect_in err "reached --max-vertices 1000"
no_leftovers small.mesh
run 1 geo-mesh --threads 1 --cell-size 2 --time-limit 1 "$TESTDATA/faulted.gtc" -o slow.mesh
expect_in err "time limit of 1 s was reached"
no_leftovers slow.mesh
run 1 geo-mesh --threads 1 --time-limit improve=0.001 "$TESTDATA/faulted.gtc" -o improve.mesh
expect_in err "meshing stopped during improve: it ran past its time limit of 0.001 s (--time-limit improve=0.001)"
no_leftovers improve.mesh
run 1 geo-mesh --threads 1 --time-limit protection=0.001 "$TESTDATA/faulted.gtc" -o protect.mesh
expect_in err "meshing stopped during protection: it ran past its time limit of 0.001 s (--time-limit protection=0.001)"
expect_in err "pairs of close curves (closest 2 apart"
expect_in err "--edge-min-size"
no_leftovers protect.mesh
run 1 geo-mesh --threads 1 --cell-size 2 --max-memory 60M "$TESTDATA/faulted.gtc" -o memory.mesh
expect_in err "memory use passed 0.06 GB (--max-memory)"
no_leftovers memory.mesh
run 2 geo-mesh --time-limit lloyd=3 "$TESTDATA/faulted.gtc" -o bad.mesh
expect_in err "--time-limit lloyd: no such phase"
run 2 geo-mesh --max-memory 4X "$TESTDATA/faulted.gtc" -o bad.mesh
expect_in err "expected a size such as 4G"
# Two faults at 1 degree (testdata/hardcorner): defaults finish, the 1-degree places are reported
# before meshing and the slivers left are attributed to them; a protection stop names the corner.
run 0 geo-mesh "$TESTDATA/hardcorner.gtc" -o hardcorner.mesh
# One warning per kind of hard place, with its count and the worst three; each place at -v.
expect_in err "geo-mesh: warning: hard places: 4 feature corners where curves meet under 5 degrees (the worst 3: 1.00 degrees at"
expect_in err "geo-mesh: warning: hard places: 9 junctions where surfaces meet at small angles (the worst 3: 1.00 degrees at"
expect_in err "(-v lists them all)"
[ "$(grep -c 'warning: hard places:' "$WORK/err")" = 3 ] || fail "expected one warning per kind of hard place: $(grep 'hard place' "$WORK/err")"
expect_not_in err "geo-mesh: hard place at"
expect_in err "of them where the hard places above (small-angle corners, near-tangent surfaces) bound the angles"
expect_in err "stratum 'middle' (2) is only about 0.342 thick between 'fault_a' and 'fault_b'"
[ -s hardcorner.mesh ] || fail "no hardcorner.mesh"
run 0 geo-mesh -v "$TESTDATA/hardcorner.gtc" -o hardcorner-listed.mesh
[ "$(grep -c 'geo-mesh: hard place at .*feature curves meet at 1.00 degrees' "$WORK/err")" = 4 ] ||
  fail "-v did not list the 4 corners: $(grep 'hard place' "$WORK/err" | head -5)"
# The worst tetrahedra by place (a note at -v unless some are elsewhere): the 1-degree places, with
# their angle, the worst tetrahedron and where.
expect_in err "tetrahedra under 10 or over 170 degrees: "
expect_in err "where the input's own angles bound them ("
expect_in err "'fault_a', 'fault_b', 1.00 degrees, the worst "
run 1 geo-mesh --time-limit protection=0.001 "$TESTDATA/hardcorner.gtc" -o hardcorner-stopped.mesh
expect_in err "4 feature corners under 5 degrees (smallest 1.00 at (50, 40,"
no_leftovers hardcorner-stopped.mesh
# The hard places of the faulted model: its thin layers' traces run 2 apart.
run 0 geo-mesh -v --threads 1 --cell-size 12 --no-exude --no-improve "$TESTDATA/faulted.gtc" -o hard.mesh
expect_in err "pairs of feature curves run closer than the curve size (closest 2 apart at"
expect_in err "geo-mesh: hard place at (10.54285714, 0, 21) ('h1', 'south', 'h2'): feature curves run 2 apart, closer than the curve size 8"
# Unlabelled input is rejected with the surface's name.
run 1 geo-mesh "$TESTDATA/broken_crossing.gtc" -o crossing.mesh
expect_in err "surface 'crossing'"
expect_in err "geo-label"
no_leftovers crossing.mesh
echo "mesh: ok"
