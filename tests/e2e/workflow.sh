# examples/Makefile, the method as a make workflow, on the bundled faulted
# model (copied here, so the source tree is never touched): make -j2 builds
# every output; a second make does nothing; touching the seeds reruns
# labelling and what follows and nothing before (make -n, then timestamps); a
# failing step leaves no target and no temporary file; an invalid model stops
# at geo-validate with its report, before the mesher (testdata/broken_*;
# Claudius in workflow_claudius.sh; broken_hole, a leak in a valid complex,
# stops at geo-label).
source "$(dirname "$0")/lib.sh"
command -v make >/dev/null || skip "make is not installed"
EXAMPLES=$SRC/examples
cp "$EXAMPLES/faulted/faulted.obj" "$EXAMPLES/faulted/faulted.seeds" .
flow() {  # flow OUT [make arguments...]
  local out=$1
  shift
  make -C "$EXAMPLES" BIN="$BIN" MODEL="$WORK/faulted.obj" SEEDS="$WORK/faulted.seeds" OUT="$WORK/$out" "$@"
}
outputs="validate.txt oriented.gtc labelled.gtc model.mesh quality.txt quality.json model.f3grid model.vtu surfaces.vtp model.svg"
no_temporaries() {  # no temporary file of ours or of the tools in OUT
  local left
  left=$(cd "$1" && ls -A | grep -E '\.tmp|^\.' || true)
  [ -z "$left" ] || fail "temporary files left in $1: $left"
}

# The default model of the Makefile is the faulted one, with its seeds.
run 0 make -C "$EXAMPLES" -n BIN="$BIN" OUT="$WORK/defaults"
expect_in out "geo-validate faulted/faulted.obj"
expect_in out "--seeds faulted/faulted.seeds"

# 1. Everything, with two jobs.
start=$SECONDS
run 0 flow main -j2
echo "make -j2: $((SECONDS - start)) s"
cp err make_main.err  # what the tools said, for the README check below
for f in $outputs; do [ -s "main/$f" ] || fail "make did not write $f"; done
ls main/plots/*.svg >/dev/null 2>&1 || fail "no quality plots"
expect_in main/quality.txt "Result: PASS"
# The sliver removal bounds the largest dihedral angle too (two 177-degree
# tetrahedra here when it maximised the smallest angle alone).
run 0 geo-quality main/model.mesh -o /dev/null --require 'max_dihedral<=170' --require 'min_dihedral>=12'
expect_in main/validate.txt "result: VALID surface complex"
expect_in main/model.f3grid 'ZGROUP "thin1" SLOT "Default"'
# The picture: well-formed SVG, triangles drawn, one legend entry per stratum.
python3 - main/model.svg <<'EOF'
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
polygons = root.findall(f".//{ns}polygon")
legend = [t.text for t in root.findall(f"{ns}text")][1:]
assert len(polygons) > 1000, f"only {len(polygons)} triangles drawn"
assert [l.split(" (")[0] for l in legend] == ["L1", "thin1", "L2", "thin2", "L3"], legend
print(f"model.svg: {len(polygons)} triangles, legend {legend}")
EOF
no_temporaries main
# The README quotes this run (the bundled example): its counts, the quality
# summary's rows and mesh2flac3d's line must be this run's; times are the
# machine's and are left out.
run 0 mesh2flac3d -v main/model.mesh -o readme_check.f3grid
cp err mesh2flac3d.err
python3 - "$SRC/README.md" make_main.err main/quality.txt mesh2flac3d.err <<'EOF'
import re, sys
readme, make_err, quality, flac_err = (open(f).read() for f in sys.argv[1:])
def timeless(line):
    return re.sub(r" in [0-9.]+ s;", ";", line)
quoted = [l for l in readme.splitlines() if l.startswith("geo-mesh: ") and " feature edges in " in l]
made = [l for l in make_err.splitlines() if l.startswith("geo-mesh: ") and " feature edges in " in l]
assert len(quoted) == 1 and len(made) == 1, (quoted, made)
assert timeless(quoted[0]) == timeless(made[0]), f"README: {quoted[0]}\nthis run: {made[0]}"
block = readme.split("Quality summary (geo-quality):\n", 1)[1].split("Result: PASS", 1)[0]
rows = [l for l in block.splitlines() if l.strip() and l.strip() != "..."]
assert len(rows) >= 10, rows
for row in rows:
    assert row in quality.splitlines(), f"README's quality row is not this run's: {row!r}"
wrote = re.search(r"`mesh2flac3d -v` prints `(wrote [^`]*)`", readme)
assert wrote, "README no longer quotes mesh2flac3d -v"
assert f"mesh2flac3d: {wrote.group(1)}" in flac_err.splitlines(), f"README: {wrote.group(1)}\nthis run: {flac_err}"
print(f"README's example: {len(rows)} quality rows, the geo-mesh and mesh2flac3d lines are this run's")
EOF
# Every group the FLAC3D snippet of mesh2flac3d(1) names is in the example's grid.
sed -n 's/.*range group "\([^"]*\)" slot "\([^"]*\)".*/\1 \2/p' "$SRC/man/mesh2flac3d.1" | sort -u > snippet_groups.txt
[ "$(grep -c . snippet_groups.txt)" -ge 8 ] || fail "the man page's FLAC3D snippet names fewer groups than expected"
while read -r group slot; do
  grep -qE "^[ZF]GROUP \"$group\" SLOT \"$slot\"$" main/model.f3grid ||
    fail "mesh2flac3d(1)'s FLAC3D snippet uses group '$group' slot '$slot', which the example's grid does not have"
done < snippet_groups.txt
run 0 flow main -q  # up to date

# 2. Touching the seeds: labelling and everything after it, nothing before.
touch faulted.seeds
run 0 flow main -n
expect_not_in out "geo-validate"
expect_not_in out "geo-orient"
for step in geo-label geo-mesh geo-quality mesh2flac3d mesh2vtu render_mesh.py; do expect_in out "$step"; done
stamp() { stat -c '%n %y' "$WORK"/main/{validate.txt,oriented.gtc,labelled.gtc,model.mesh,model.f3grid}; }
stamp > before.txt
sleep 1  # timestamps one second apart at least, whatever the file system
run 0 flow main -j2
stamp > after.txt
for f in validate.txt oriented.gtc; do
  [ "$(grep "/$f " before.txt)" = "$(grep "/$f " after.txt)" ] || fail "touching the seeds rebuilt $f"
done
for f in labelled.gtc model.mesh model.f3grid; do
  [ "$(grep "/$f " before.txt)" != "$(grep "/$f " after.txt)" ] || fail "touching the seeds did not rebuild $f"
done

# 3. A failing step leaves no target: a seed outside the model (geo-label),
#    a vertex limit (geo-mesh). The targets before it stay, nothing after it.
failed_at() {  # failed_at DIR TOOL KEPT GONE...: TOOL's step failed in DIR; KEPT is from before
  local dir=$1 tool=$2 kept=$3 f
  shift 3
  expect_in err "$tool: error:"
  [ -s "$dir/$kept" ] || fail "$dir: $kept, made before the failed step, should be there"
  for f in "$@"; do [ ! -e "$dir/$f" ] || fail "$dir: a failed $tool left $f"; done
  no_temporaries "$dir"
}
printf 'L1 20 40 10\nnowhere 500 500 500\n' > bad.seeds
run 2 make -C "$EXAMPLES" BIN="$BIN" MODEL="$WORK/faulted.obj" SEEDS="$WORK/bad.seeds" OUT="$WORK/bad_label"
failed_at bad_label geo-label oriented.gtc labelled.gtc model.mesh quality.txt model.f3grid model.vtu
run 2 flow bad_mesh MESH_OPTIONS="--threads 1 --max-vertices 300"
failed_at bad_mesh geo-mesh labelled.gtc model.mesh quality.txt model.f3grid model.vtu model.svg
# ...and the next make starts again from the failed step.
run 0 flow bad_mesh -n
expect_not_in out "geo-label"
expect_in out "geo-mesh"

# 4. Invalid models stop at geo-validate, with its report, never in the mesher.
for name in broken_crossing broken_gap broken_selfintersect broken_tjunction; do
  stops_at_validation "$name" "$TESTDATA/$name.seeds" "$TESTDATA/$name.gtc"
  echo "$name: stopped at geo-validate"
done
# broken_hole is a valid complex (a hole in a horizon is a free border, as a
# fault tip is): the leak it makes between two strata stops geo-label, still
# before the mesher, and geo-validate's report lists the hole's border.
run 2 make -C "$EXAMPLES" BIN="$BIN" MODEL="$TESTDATA/broken_hole.gtc" SEEDS="$TESTDATA/broken_hole.seeds" OUT="$WORK/hole"
expect_in hole/validate.txt "free-border (1): chains of edges with one triangle (a fault tip, or a leak between strata)"
expect_in err "geo-label: error:"
expect_in err "leak"
expect_not_in out "geo-mesh"
[ ! -e hole/labelled.gtc ] || fail "broken_hole: a failed geo-label left labelled.gtc"
no_temporaries hole
echo "broken_hole: stopped at geo-label (a leak)"
echo "workflow: ok"
