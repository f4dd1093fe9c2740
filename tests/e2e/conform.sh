# geo-conform end to end: modellers' surfaces (testdata/raw_*: crossing,
# short of the box, overshooting, degenerate) through the whole method to a
# FLAC3D grid; the report, --dry-run, JSON, pipes, bad options, determinism.
source "$(dirname "$0")/lib.sh"
BOX=0,0,0,100,80,60

# raw_faulted: the pipeline, from the raw surfaces to the grid.
run 1 geo-validate "$TESTDATA/raw_faulted.gtc"
expect_in out "surface-intersection"
run 0 geo-conform "$TESTDATA/raw_faulted.gtc" --box $BOX -o faulted.gtc --report report.txt
[ ! -s out ] || fail "geo-conform wrote to standard output with -o"
expect_in report.txt "surface 'h1'"
expect_in report.txt "1 degenerate and 0 duplicated triangles removed"
expect_in report.txt "0 degenerate and 1 duplicated triangles removed"
expect_in report.txt "extended to"
expect_in report.txt "dangling pieces removed"
expect_in report.txt "'fault' x 'h1'"
run 0 geo-validate faulted.gtc
expect_in out "result: VALID"
expect_not_in out "free-border            info      1"
run 0 bash -c "set -o pipefail; geo-orient --up faulted.gtc | geo-label --seeds '$TESTDATA/raw_faulted.seeds' |
  tee labelled.gtc | geo-mesh --threads 1 | tee model.mesh | mesh2flac3d -o model.f3grid"
run 0 geo-quality model.mesh --against labelled.gtc -o quality.txt
expect_in quality.txt "Result: PASS"
# The volumes the generator's planes enclose (the fault at x = 50).
mesh_tools volumes model.mesh > volumes.txt
python3 - volumes.txt <<'EOF'
import sys
got = {k: float(v) for k, v in (line.split() for line in open(sys.argv[1]))}
lower = 80 * (20 * 50 + 0.025 * 2500) + 80 * (26 * 50 + 0.025 * 7500)
middle = (160000 - 4800) + (180000 - 4800) - lower
want = {"lower": lower, "middle": middle, "upper": 480000 - lower - middle}
for k, v in want.items():
    if abs(got[k] - v) > 1e-6 * v:
        sys.exit(f"stratum {k}: mesh volume {got[k]}, the planes enclose {v}")
EOF
expect_in model.f3grid 'ZGROUP "lower"'
expect_in model.f3grid 'FGROUP "fault"'
check_grid model.f3grid <(printf 'lower\nmiddle\nupper\n')

# raw_faults: a fault network and a box; geo-label --auto-name names the blocks.
run 0 bash -c "set -o pipefail; geo-conform -q --box $BOX '$TESTDATA/raw_faults.gtc' | geo-orient --up |
  geo-label --auto-name -o blocks.gtc"
[ "$(grep -c "subdomain .* 'cell_" err)" = 5 ] || { cat err; fail "raw_faults: not five fault blocks"; }
run 0 bash -c "set -o pipefail; geo-mesh --threads 1 blocks.gtc | mesh2flac3d -o blocks.f3grid"
for n in 1 2 3 4 5; do expect_in blocks.f3grid "ZGROUP \"cell_$n\""; done

# --dry-run: the report on standard output, nothing written; JSON parses.
run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX --dry-run -o never.gtc
[ ! -e never.gtc ] || fail "--dry-run wrote the complex"
expect_in out "surface 'f3'"
run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX --dry-run --format json
python3 -c "import json,sys; d=json.load(open('out')); assert [s['name'] for s in d['surfaces']][:3]==['f1','f2','f3']; assert any('f2' in s['extend']['to'] for s in d['surfaces'])"

# Standard input, and the same bytes twice (one process each).
run 0 bash -c "geo-conform --box $BOX -q < '$TESTDATA/raw_faults.gtc' > a.gtc"
run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX -q -o b.gtc
cmp a.gtc b.gtc || fail "geo-conform is not deterministic"

# Each distance option changes what it says. --extend 0: f3 stays 2 m short
# of f2, a free border left and reported; --trim 0 and --min-cell 0 still
# give a valid complex; --snap welds two surfaces' vertices 0.05 m apart.
run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX --extend 0 --dry-run --format json
python3 -c "import json; s={x['name']: x for x in json.load(open('out'))['surfaces']}; assert s['f3']['extend']['border_edges']==0; assert s['f3']['free_borders']['chains']>=1"
for opt in "--trim 0" "--min-cell 0"; do
  # shellcheck disable=SC2086
  run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX $opt -q -o opt.gtc
  run 0 geo-validate opt.gtc
  expect_in out "result: VALID"
done
printf 'g a\nv -5 -5 30\nv 105 -5 30\nv 105 85 30\nv -5 85 30\nv 40 40 30\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\ng b\nv 40 40 30.05\nv 60 40 45\nv 40 60 45\nf 6 7 8\n' > near.obj
run 0 geo-conform near.obj --box $BOX --snap 0.1 --dry-run
expect_in out "1 vertices welded"
run 0 geo-conform near.obj --box $BOX --dry-run
expect_not_in out "vertices welded"
# --top: a tilted topography under the box's top; the top wall is gone.
python3 - <<'PY'
with open("topo.obj", "w") as f:
    f.write("g topo\nv -5 -5 49.75\nv 105 -5 55.25\nv 105 85 55.25\nv -5 85 49.75\nf 1 2 3\nf 1 3 4\n")
    f.write("g h\nv -5 -5 20\nv 105 -5 20\nv 105 85 20\nv -5 85 20\nf 5 6 7\nf 5 7 8\n")
PY
run 0 geo-conform topo.obj --box $BOX --top topo -o topo.gtc --report topo.txt
expect_in topo.txt "surface 'top' (box): 0 -> 0 triangles"
run 0 bash -c "set -o pipefail; geo-orient --up topo.gtc | geo-label --auto-name -o topo_labelled.gtc"
expect_in err "volume 160000,"    # under h: 100 x 80 x 20
expect_in err "volume 260000,"    # h to the topography: 100 x 80 x (52.5 - 20)

# The box as a closed surface: the same complex as --box; not a box: rejected.
python3 - <<'PY'
c = [(x, y, z) for z in (0, 60) for y in (0, 80) for x in (0, 100)]
quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
with open("box.obj", "w") as f:
    f.writelines("v %g %g %g\n" % p for p in c)
    for a, b, d, e in quads:
        f.write(f"f {a+1} {b+1} {d+1}\nf {a+1} {d+1} {e+1}\n")
PY
run 0 geo-conform "$TESTDATA/raw_faults.gtc" --box-surface box.obj -q -o from_surface.gtc
cmp from_surface.gtc b.gtc || fail "--box-surface and --box give different complexes"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 1\nf 1 2 3\n' > notabox.obj
run 1 geo-conform "$TESTDATA/raw_faults.gtc" --box-surface notabox.obj -o bad.gtc
expect_in err "notabox.obj"
[ ! -e bad.gtc ] || fail "a rejected box wrote an output"

# Bad input and options: a message naming the option, no output file.
for bad in "--box 1,2,3" "--box 0,0,0,1,x,1" "--box 0,0,0,1,0,1" "--extend -1" "--trim nan" "--snap inf" \
           "--min-cell word" "--top nothing --box $BOX" "--format xml --box $BOX"; do
  got=0
  # shellcheck disable=SC2086
  geo-conform "$TESTDATA/raw_faults.gtc" $bad -o bad.gtc > out 2> err || got=$?
  [ "$got" = 1 ] || [ "$got" = 2 ] || fail "geo-conform $bad exited $got"
  [ -s err ] || fail "geo-conform $bad said nothing"
  [ ! -e bad.gtc ] || fail "geo-conform $bad wrote an output"
done
run 2 geo-conform "$TESTDATA/raw_faults.gtc" -o bad.gtc
expect_in err "--box"
run 2 geo-conform "$TESTDATA/raw_faults.gtc" --box $BOX --extend -1
expect_in err "--extend"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > top.obj
run 1 geo-conform top.obj --box $BOX -o bad.gtc
expect_in err "surface 'top'"
[ ! -e bad.gtc ] || fail "a rejected model wrote an output"
echo "conform: ok"
