# geo-label on the project's models: seeds, reports, leaks, pipes.
source "$(dirname "$0")/lib.sh"

for model in layercake faulted lens hardcorner faulted_utm; do
  run 0 geo-label "$TESTDATA/$model.gtc" --seeds "$TESTDATA/$model.seeds" -o "$model.gtc"
  # Every stratum's reported volume equals the analytic one.
  while read -r name volume; do
    python3 - "$WORK/err" "$name" "$volume" <<'PY'
import re, sys
text, name, want = open(sys.argv[1]).read(), sys.argv[2], float(sys.argv[3])
m = re.search(r"subdomain \d+ '%s': volume ([0-9.eE+-]+)" % re.escape(name), text)
assert m, (name, text)
got = float(m.group(1))
assert abs(got - want) <= 1e-8 * want, (name, got, want)
PY
  done < "$TESTDATA/$model.volumes"
  expect_in "$model.gtc" "SUBDOMAIN 1"
done

# Seeds on the command line, from a pipe: the same output bytes as from the file.
seeds=()
while read -r name x y z; do case $name in \#*|"") continue;; esac; seeds+=(--seed "$name=$x,$y,$z"); done < "$TESTDATA/layercake.seeds"
run 0 bash -c "cat '$TESTDATA/layercake.gtc' | geo-label ${seeds[*]} > piped.gtc"
cmp piped.gtc layercake.gtc || fail "seeds on the command line and in a file gave different output"

# The hole lets two strata touch: a leak naming the holed surface, exit 1, no output.
run 1 geo-label "$TESTDATA/broken_hole.gtc" --seeds "$TESTDATA/broken_hole.seeds" -o leak.gtc
expect_in err "geo-label: error:"
expect_in err "leak"
expect_in err "'h1'"
[ ! -e leak.gtc ] || fail "a rejected run left leak.gtc"

# A missing seed names the cell's volume and a point; --auto-name names it instead.
grep -v '^upper' "$TESTDATA/layercake.seeds" > partial.seeds
run 1 geo-label "$TESTDATA/layercake.gtc" --seeds partial.seeds
expect_in err "has no seed"
run 0 geo-label "$TESTDATA/layercake.gtc" --seeds partial.seeds --auto-name -o auto.gtc
expect_in auto.gtc '"cell_3"'

# A bad seeds file: exit 2 with file:line.
printf 'lower 1 2\n' > bad.seeds
run 2 geo-label "$TESTDATA/layercake.gtc" --seeds bad.seeds
expect_in err "bad.seeds:1: expected 'name x y z'"

