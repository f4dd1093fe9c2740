# geo-validate on RING A1 and A2 (../shared/data; skipped when absent): GOCAD
# Model3d exports that are valid complexes, with no error and no crossing.
source "$(dirname "$0")/lib.sh"
require_ring
for model in $RING_MODELS; do
  run 0 geo-validate --format json "$SHARED/$model.ml"
  expect_eq "$(json_get 'd["errors"]')" 0 "$model errors"
  expect_eq "$(json_get 'd["summary"]["surface-intersection"] + d["summary"]["self-intersection"]')" 0 "$model pairs"
done
echo "validate_ring: ok"
