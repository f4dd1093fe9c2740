#!/usr/bin/env bash
# geo-mesh on the RING benchmark models A1, A2 and A5 (../shared/data, GOCAD
# Model3d with regions; skipped when absent): the defaults beside the paper's
# optimisers (--paper: ODT, Lloyd, perturb, exude), one thread, the model's
# default sizes. Issues 10 and 23 ask for a minimum dihedral angle of 10
# degrees on them (23: outside the wedges and corners the input's angles
# bound) in at most about twice the time of CGAL's defaults; this prints
# time, count, peak memory, dihedral range, tetrahedra under 10 degrees, those
# under 10 or over 170 away from such hard places ("off hard", from geo-mesh's
# count by place) and the worst region volume error (each region's below).
#
#   bash bench/bench_ring.sh [BIN_DIR] [DATA_DIR]
#
# BIN_DIR defaults to build/bin, DATA_DIR to ../shared/data beside this
# checkout. Also the defaults with two threads and without the voxel grid
# (GEOTET_VOXELS=0: the same mesh, CGAL's AABB trees answer every query).
# The paper's settings take many minutes on A2: PAPER=0 leaves them out. Timings vary by about 40
# percent from run to run on shared machines; never assert on them.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$here/build/bin}
DATA=${2:-$here/../shared/data}
SIZE=""
PAPER=${PAPER:-1}
REPEAT=${REPEAT:-3}  # the fastest of REPEAT runs of each configuration but the paper's (lib_mesh.sh)
[ -x "$BIN/geo-mesh" ] || { echo "no $BIN/geo-mesh; build it first" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/geotet-bench-ring.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
. "$here/bench/lib_mesh.sh"

names=()
for model in A1 A2 A5; do
  MODEL=$DATA/ringmesh_model$model/model$model.ml
  if [ ! -e "$MODEL" ]; then
    echo "(RING model $model absent: $MODEL)"
    continue
  fi
  run "${model}_default" --threads 1
  run "${model}_threads2" --threads 2
  GEOTET_VOXELS=0 run "${model}_novoxels" --threads 1
  names+=("${model}_default" "${model}_threads2" "${model}_novoxels")
  if [ "$PAPER" != 0 ]; then
    REPEAT=1 run "${model}_paper" --threads 1 --paper
    names+=("${model}_paper")
  fi
  # The defaults with CGAL's optimisers only (no sliver removal of ours): what CGAL alone reaches.
  run "${model}_cgal" --threads 1 --no-improve
  names+=("${model}_cgal")
done
[ ${#names[@]} -gt 0 ] || exit 0
echo "geo-mesh on RING models A1, A2 and A5, default sizes, one thread unless said, $(nproc) cores"
echo
header
for name in "${names[@]}"; do
  case $name in
    *_default) label="${name%%_*} defaults --threads 1" ;;
    *_threads2) label="${name%%_*} defaults --threads 2" ;;
    *_novoxels) label="${name%%_*} defaults, no voxel grid" ;;
    *_paper) label="${name%%_*} --paper" ;;
    *_cgal) label="${name%%_*} defaults --no-improve" ;;
  esac
  row "$name" "$label"
done
echo
volume_errors "${names[@]}"
echo
phases "${names[@]}"
