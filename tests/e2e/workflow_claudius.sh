# examples/Makefile on Claudius (../shared/data; skipped when absent): GemPy
# surfaces that cross each other stop the workflow at geo-validate, with its
# report, before anything after it runs.
source "$(dirname "$0")/lib.sh"
command -v make >/dev/null || skip "make is not installed"
require_shared claudius/Fault.ts
: > none.seeds
stops_at_validation claudius "$WORK/none.seeds" "$SHARED"/claudius/Claudius_surfaces_{0,1,2,4}.vtp "$SHARED/claudius/Fault.ts"
expect_in out "surface-intersection   error"
echo "workflow_claudius: ok"
