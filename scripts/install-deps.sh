#!/usr/bin/env bash
# Installs the Debian 12 packages GeoTet needs to build and test. Idempotent and
# non-interactive: it runs apt-get only when a package is missing.
set -euo pipefail

packages=(
  g++ make cmake pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev  # CGAL and its number types
  libtbb-dev            # parallel meshing
  libvtk9-dev           # .vtp/.vtk readers, .vtu writer, vtkMeshQuality cross-check
  libcli11-dev          # command lines
  libgtest-dev libgmock-dev googletest  # unit tests
  python3 python3-numpy python3-meshio python3-vtk9  # independent readers in the end-to-end tests
  gmsh                  # makes the Gmsh meshes mesh2flac3d is tested on
  time                  # /usr/bin/time -v: peak memory in bench/*.sh
  librsvg2-bin          # rsvg-convert: the README picture, PNG from scripts/render_mesh.py's SVG
  clang libclang-rt-14-dev  # libFuzzer harnesses of the readers (scripts/fuzz.sh)
  clang-format          # the style the tree follows (.clang-format; CTest style.clang_format)
  dpkg-dev file man-db  # cpack -G DEB's dependency list (dpkg-shlibdeps, file), man -l in e2e.install
  snakemake             # examples/ensemble, the workflow over many models (e2e.ensemble)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: error: run as root or install sudo" >&2; exit 2; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
