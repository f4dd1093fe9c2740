#!/usr/bin/env bash
# The Debian package on a clean Debian 12 (run it in a fresh chroot:
# ../shared/tools/fresh-machine-check . 'bash scripts/check-deb.sh'): builds
# GeoTet, makes the .deb, removes the build dependencies and every library
# they brought, installs the .deb with apt (which must bring back what the
# tools need), and runs the installed example with /usr/bin's tools.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
(cd "$root/build" && cpack -G DEB)
deb=$(ls "$root"/build/geotet_*_*.deb)
export DEBIAN_FRONTEND=noninteractive
# Everything install-deps.sh installed goes, with what it pulled in (the test
# suite's python3-vtk9 would keep libvtk9.1); make and python3 stay for the
# example (the package recommends them).
apt-get purge -y -q $(dpkg-query -W -f='${Package}\n' |
  grep -E -- '-dev$|^gmsh$|^googletest$|^clang|^python3-(vtk9|meshio|numpy)$|^snakemake$') >/dev/null
apt-get autoremove -y -q >/dev/null
if dpkg-query -W -f='${Status}' libvtk9.1 2>/dev/null | grep -q 'install ok installed'; then
  echo "check-deb: error: libvtk9.1 is still installed after the purge, so apt cannot show it brings it;" \
    "kept by: $(apt-cache rdepends --installed libvtk9.1 | tail -n +3 | tr -d ' ' | tr '\n' ' ')" >&2
  exit 1
fi
apt-get install -y -q "$deb" make python3 >/dev/null
for tool in /usr/bin/geo-* /usr/bin/mesh2*; do
  if ldd "$tool" | grep -q 'not found'; then
    echo "check-deb: error: $tool misses libraries:" >&2
    ldd "$tool" | grep 'not found' >&2
    exit 1
  fi
done
out=$(mktemp -d)
make -C /usr/share/geotet/examples -j2 BIN=/usr/bin OUT="$out"
grep -q "Result: PASS" "$out/quality.txt"
man -w geo-mesh geotet-complex
echo "check-deb: $(basename "$deb") installed with apt; the installed example passed ($out)"
