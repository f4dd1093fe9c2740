# geo-validate on Claudius (../shared/data; skipped when absent): GemPy
# surfaces that cross each other, every crossing pair found and counted,
# with and without the fault.
source "$(dirname "$0")/lib.sh"
require_shared claudius/Fault.ts
C=$SHARED/claudius
run 1 geo-validate --format json "$C"/Claudius_surfaces_{0,1,2,3,4}.vtp "$C/Fault.ts"
expect_eq "$(json_get 'd["summary"]["surface-intersection"]')" 1535 "Claudius intersecting pairs"
expect_eq "$(json_get 'd["summary"]["self-intersection"]')" 0 "Claudius self-intersections"
expect_eq "$(json_get 'sorted((i["surfaces"][0], i["surfaces"][1], i["pairs"]) for i in d["intersections"])')" \
  "[('Claudius_surfaces_0', 'Claudius_surfaces_3', 303), ('Claudius_surfaces_1', 'Claudius_surfaces_3', 307), ('Claudius_surfaces_2', 'Claudius_surfaces_3', 316), ('Claudius_surfaces_3', 'Claudius_surfaces_4', 529), ('Claudius_surfaces_4', 'SmallFault', 80)]" \
  "Claudius pairs of surfaces"
run 1 geo-validate "$C"/Claudius_surfaces_{0,1,2,3,4}.vtp
expect_in out "surface-intersection   error     1455 problems"
echo "validate_claudius: ok"
