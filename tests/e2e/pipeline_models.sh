# The whole method as one shell pipeline, on every valid model of testdata/:
#   geo-validate M && geo-orient --up M | geo-label --seeds S | geo-mesh ... | mesh2flac3d -o M.f3grid
# (RING A1 and A2: pipeline_ring.sh.) Checks, per model:
# - labels from seeds and the labels the model already carries (the
#   generator's FRONT/BACK) give the same mesh subdomains: the same names and
#   per-subdomain volumes within 0.5 percent;
# - every stratum's mesh volume is within 1 percent of what the model's surfaces
#   enclose (geo-quality --against, which fails otherwise) and of the analytic
#   volume in NAME.volumes;
# - the .f3grid that came out of the pipeline is read by meshio (when
#   installed) with exactly one zone group per stratum, holding all zones.
source "$(dirname "$0")/lib.sh"
command -v geo-mesh >/dev/null || skip "geo-mesh is not built"

for model in layercake faulted lens hardcorner faulted_utm; do
  case $model in
    faulted | faulted_utm) sizes="--cell-size 12" ;;
    *) sizes="--cell-size 10" ;;
  esac
  pipeline "$model" "$TESTDATA/$model.gtc" "$TESTDATA/$model.seeds" $sizes
  # The labels the model carries (the generator's FRONT/BACK), without orienting or labelling.
  run 0 geo-mesh --threads 1 $sizes "$TESTDATA/$model.gtc" -o "$model.own.mesh"
  mesh_tools volumes "$model.own.mesh" > "$model.own.volumes"
  mesh_tools compare "$model.seeds.volumes" "$model.own.volumes" 0.005 "$model: seeds against the model's own labels"
  mesh_tools compare "$model.seeds.volumes" "$TESTDATA/$model.volumes" 0.01 "$model: mesh against the analytic volumes"
  check_grid "$model.f3grid" "$TESTDATA/$model.volumes"
done

echo "pipeline_models: ok"
