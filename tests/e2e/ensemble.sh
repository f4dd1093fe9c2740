# The ensemble workflow (examples/ensemble, Snakemake): two testdata models,
# one of them raw (conformed first), at three sizes, with -j2; the summary
# must have a row per model and size with the counts and verdicts of the
# meshes the workflow made, and the plot must exist.
source "$(dirname "$0")/lib.sh"
command -v snakemake >/dev/null || fail "snakemake is not installed (scripts/install-deps.sh installs it)"
cat > config.yaml <<CONFIG
bin: $BIN
threads: 1
mem_mb: 1000
gates: [min_dihedral>=10]
models:
  layercake:
    surfaces: [$TESTDATA/layercake.gtc]
    seeds: $TESTDATA/layercake.seeds
  raw_faulted:
    surfaces: [$TESTDATA/raw_faulted.gtc]
    seeds: $TESTDATA/raw_faulted.seeds
    conform: --box 0,0,0,100,80,60
variants:
  c15: --cell-size 15
  c12: --cell-size 12
  c10: --cell-size 10
CONFIG
run 0 snakemake -j2 -s "$SRC/examples/ensemble/Snakefile" --directory "$WORK" --configfile config.yaml
[ -s results/summary.svg ] || fail "no summary plot"
expect_in results/raw_faulted/conform.txt "box: x 0 .. 100, y 0 .. 80, z 0 .. 60"
python3 - <<'CHECK' || fail "the summary does not match the meshes"
import csv, json
rows = list(csv.DictReader(open("results/summary.tsv"), delimiter="\t"))
assert len(rows) == 6, f"{len(rows)} rows, expected 6"
for r in rows:
    run = f"results/{r['model']}/{r['variant']}"
    mesh = open(f"{run}/model.mesh").read().split()
    count = int(mesh[mesh.index("Tetrahedra") + 1])
    assert int(r["tetrahedra"]) == count, (run, r["tetrahedra"], count)
    assert float(r["min_dihedral"]) >= 10, (run, r["min_dihedral"])
    assert r["result"] == "pass", (run, r["result"])
    assert float(r["worst_volume_error_percent"]) < 1, (run, r["worst_volume_error_percent"])
    assert float(r["seconds"]) > 0, run
counts = {r["variant"]: int(r["tetrahedra"]) for r in rows if r["model"] == "layercake"}
assert counts["c10"] > counts["c15"], counts  # a smaller cell size, more tetrahedra
print(open("results/summary.md").read())
CHECK
# Run again: nothing is out of date, so nothing runs.
run 0 snakemake -j2 -s "$SRC/examples/ensemble/Snakefile" --directory "$WORK" --configfile config.yaml
expect_in err "Nothing to be done"
echo "ensemble: ok"
