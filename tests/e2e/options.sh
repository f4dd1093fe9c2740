# Every numeric option of every tool given -1, 0, 1e-300, 1e300, nan, inf and
# a word: a usage error naming the option (or a clean run where the value is
# allowed), never a crash, a hang or a half-written output
# (option_values.py says the rules).
source "$(dirname "$0")/lib.sh"
[ -e "$TESTDATA/layercake.gtc" ] || skip "testdata/layercake.gtc is absent"
python3 "$SRC/tests/e2e/option_values.py" "$BIN" "$TESTDATA" "$WORK" >values.txt || {
  cat values.txt
  fail "an option value was not handled"
}
tail -1 values.txt
expect_in values.txt " 0 failures"
