# geo-label on RING A1 and A2 (../shared/data; skipped when absent): the
# subdomains the GOCAD Model3d REGIONs carry are checked and completed.
source "$(dirname "$0")/lib.sh"
require_ring
for model in $RING_MODELS; do
  run 0 geo-label "$SHARED/$model.ml" -o regions.gtc
  expect_in err "checked and completed"
  [ -s regions.gtc ] || fail "geo-label wrote no regions.gtc for $model"
done
echo "label_ring: ok"
