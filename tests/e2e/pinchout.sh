# A lens that thins to nothing (testdata/raw_pinchout: a dome on h1 that
# crosses it at about 2.7 degrees, at most 0.6 thick over 50 m) from the raw
# surfaces: geo-conform trims the dome's skirt, and geo-mesh's sizes follow
# the lens's thickness down to what --thin-budget allows. The lens keeps its
# volume within 1 percent with the defaults; a small budget says where it
# stops and what budget resolves it.
source "$(dirname "$0")/lib.sh"

run 0 geo-conform "$TESTDATA/raw_pinchout.gtc" --box 0,0,0,100,80,60 -o conformed.gtc --report report.txt
expect_in report.txt "dangling pieces removed"
run 0 bash -c "set -o pipefail; geo-orient --up conformed.gtc | geo-label --seeds '$TESTDATA/raw_pinchout.seeds' -o labelled.gtc"
expect_in err "subdomain 2 'lens'"

# The defaults (the sliver removal off: the volumes are the refinement's).
run 0 geo-mesh -v --threads 2 --no-improve labelled.gtc -o lens.mesh
expect_in err "stratum 'lens' (2) thins out"
expect_in err "the facet sizes of its surfaces follow its thickness"
run 0 geo-quality lens.mesh --against labelled.gtc --format json -o quality.json
python3 - quality.json <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
strata = {s["name"]: s for s in report["fidelity"]["strata"]}
lens = strata["lens"]
error = abs(lens["mesh_volume"] - lens["model_volume"]) / lens["model_volume"]
if not 0 < lens["model_volume"] or error > 0.01:
    sys.exit(f"lens: mesh volume {lens['mesh_volume']}, enclosed {lens['model_volume']}: {100 * error:.2f} percent off")
print(f"lens volume {lens['mesh_volume']:.3f} of {lens['model_volume']:.3f}")
PY

# A budget too small for the rim: a warning with the place and the budget that resolves it.
run 0 geo-mesh --threads 2 --no-improve --thin-budget 20000 labelled.gtc -o small.mesh
expect_in err "thin budget of 20000 tetrahedra goes"
expect_in err "the mesh cannot follow it; --thin-budget"
expect_in err "resolves it all"
run 2 geo-mesh --thin-budget -5 labelled.gtc -o bad.mesh
expect_in err "geo-mesh: error: --thin-budget"
[ ! -e bad.mesh ] || fail "a bad --thin-budget left bad.mesh"
