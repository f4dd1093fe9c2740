# geo-mesh with its defaults on the RING models A1 and A2 (GOCAD Model3d with
# REGIONs, in ../shared/data; skipped when absent), with one thread and with
# every core: each stratum within 1 percent of the volume its surfaces
# enclose, boundary and interfaces on the input surfaces, and every dihedral
# angle of at least 10 degrees (geo-quality --against). A2's flat cells have
# duals that reach 1e20 away: a crossing point computed from that end once
# stopped CGAL on a vertex inserted twice, with one thread only.
source "$(dirname "$0")/lib.sh"
command -v geo-mesh >/dev/null || skip "geo-mesh is not built"
require_ring

for model in $RING_MODELS; do
  name=$(basename "$model")
  for threads in 1 0; do
    run 0 geo-mesh --threads "$threads" "$SHARED/$model.ml" -o "$name.$threads.mesh"
    run 0 geo-quality "$name.$threads.mesh" --against "$SHARED/$model.ml" --require 'min_dihedral>=10'
    expect_in out "PASS"
  done
done
echo "mesh_ring: ok"
