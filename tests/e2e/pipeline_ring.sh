# The whole method as one shell pipeline on the RING models A1 and A2 (GOCAD
# Model3d with REGIONs, in ../shared/data; skipped when absent), as
# pipeline_models.sh does it on testdata/: labels from the REGIONs and from
# seeds give the same subdomains and volumes, each stratum within 1 percent
# (geo-quality --against), one zone group per stratum in the .f3grid.
source "$(dirname "$0")/lib.sh"
command -v geo-mesh >/dev/null || skip "geo-mesh is not built"
require_ring

# RING A1 and A2 (GOCAD Model3d with REGIONs). Labels from the REGIONs
# (geo-label without seeds, then geo-mesh), and from seeds through the
# pipeline: one point per region, the centroid of the region's largest
# tetrahedron in the regions' mesh (inside the region, off every surface).
# Sizes: geo-mesh's defaults spend many minutes in the sequential perturber on
# these models, so the runs use a coarse cell size (A1: 400 m, about a fortieth
# of its 16 km box; A2, whose thin strata make refinement slow: 800 m) and no
# perturber, which keeps each geo-mesh run to about a minute on a loaded
# 2-core machine; mesh quality is not what this test is about.
for model in $RING_MODELS; do
  name=$(basename "$model")
  case $name in
    modelA1) ring_sizes="--cell-size 400 --no-perturb" ;;
    *) ring_sizes="--cell-size 800 --no-perturb" ;;
  esac
  run 0 geo-label "$SHARED/$model.ml" -o "$name.regions.gtc"
  start=$SECONDS
  run 0 geo-mesh --threads 1 $ring_sizes "$name.regions.gtc" -o "$name.regions.mesh"
  echo "$name: mesh from the regions $((SECONDS - start)) s"
  mesh_tools seeds "$name.regions.mesh" > "$name.seeds"
  [ "$(grep -c . "$name.seeds")" = "$(grep -c '^SUBDOMAIN ' "$name.regions.gtc")" ] || fail "$name: not one seed per region"
  pipeline "$name" "$SHARED/$model.ml" "$name.seeds" $ring_sizes
  mesh_tools volumes "$name.regions.mesh" > "$name.regions.volumes"
  mesh_tools compare "$name.seeds.volumes" "$name.regions.volumes" 0.005 "$name: seeds against the Model3d REGIONs"
  check_grid "$name.f3grid" "$name.seeds.volumes"
done
echo "pipeline_ring: ok"
