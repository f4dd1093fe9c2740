# Installed like a Debian tool: cmake --install into a temporary prefix puts
# the eight tools, their man pages, the format's page, the bash completion
# and the examples in place; the installed tools run the installed example;
# man finds the pages; the completion completes; cpack -G DEB makes a package
# whose dependencies are Debian 12's runtime packages.
source "$(dirname "$0")/lib.sh"
BUILD=$(cd "$BIN/.." && pwd)
[ -e "$BUILD/cmake_install.cmake" ] || fail "no cmake_install.cmake in $BUILD"
PREFIX=$WORK/prefix
run 0 cmake --install "$BUILD" --prefix "$PREFIX"
TOOLS="geo-validate geo-conform geo-orient geo-label geo-mesh geo-quality mesh2flac3d mesh2vtu"
for tool in $TOOLS; do
  [ -x "$PREFIX/bin/$tool" ] || fail "$tool was not installed in $PREFIX/bin"
  [ -f "$PREFIX/share/man/man1/$tool.1" ] || fail "$tool.1 was not installed"
  [ -f "$PREFIX/share/bash-completion/completions/$tool" ] || fail "no bash completion for $tool"
  run 0 "$PREFIX/bin/$tool" --version
  expect_in out "$tool (GeoTet)"
done
[ -f "$PREFIX/share/man/man5/geotet-complex.5" ] || fail "geotet-complex.5 was not installed"
grep -q "GNU GENERAL PUBLIC LICENSE" "$PREFIX/share/doc/geotet/copyright" || fail "no license in share/doc/geotet/copyright"

# The installed example, with the installed tools only (not the build's).
run 0 env PATH="$PREFIX/bin:/usr/bin:/bin" make -C "$PREFIX/share/geotet/examples" -j2 BIN="$PREFIX/bin" OUT="$WORK/example"
for f in model.mesh model.f3grid model.vtu quality.txt model.svg; do
  [ -s "$WORK/example/$f" ] || fail "the installed example made no $f"
done
expect_in "$WORK/example/quality.txt" "Result: PASS"

# man finds the pages where the prefix puts them.
command -v man >/dev/null || fail "man is not installed (scripts/install-deps.sh installs man-db)"
run 0 env MANPAGER=cat MANWIDTH=80 man -l "$PREFIX/share/man/man1/geo-mesh.1"
expect_in out "mesh a labelled geological surface complex"
run 0 env MANPATH="$PREFIX/share/man" man -w geo-mesh geotet-complex
expect_in out "$PREFIX/share/man/man1/geo-mesh.1"
expect_in out "$PREFIX/share/man/man5/geotet-complex.5"

# The completion, as bash-completion loads it: options from --help, values by kind.
mkdir -p comp && touch comp/a.mesh comp/b.gtc comp/c.vtu
cat > complete.sh <<'SCRIPT'
source "$1"
cd comp
complete_line() { COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=(); _geotet; echo "$*: ${COMPREPLY[*]}"; }
complete_line geo-mesh --cell
complete_line geo-mesh -o ''
complete_line geo-quality --format ''
complete_line mesh2vtu ''
complete_line geo-validate ''
complete_line geo-quality --input-format ''
complete_line geo-validate --input-format o
SCRIPT
run 0 env PATH="$PREFIX/bin:$PATH" bash complete.sh "$PREFIX/share/bash-completion/completions/geo-mesh"
expect_in out "geo-mesh --cell: --cell-size"
expect_in out "geo-mesh -o : a.mesh"
expect_in out "geo-quality --format : text json"
expect_in out "mesh2vtu : a.mesh c.vtu"
expect_in out "geo-validate : b.gtc"
expect_in out "geo-quality --input-format : auto mesh msh vtu"
expect_in out "geo-validate --input-format o: off obj"

# The Debian package: its files and the dependencies dpkg-shlibdeps found.
command -v dpkg-shlibdeps >/dev/null || fail "dpkg-shlibdeps is missing (scripts/install-deps.sh installs dpkg-dev)"
run 0 cpack --config "$BUILD/CPackConfig.cmake" -G DEB -B "$WORK/package"
deb=$(ls "$WORK"/package/geotet_*_*.deb)
dpkg-deb -f "$deb" Depends > depends.txt
for lib in libvtk9.1 libtbb12 libgmp10 libmpfr6 libstdc++6; do expect_in depends.txt "$lib"; done
dpkg-deb -c "$deb" > contents.txt
for path in ./usr/bin/geo-mesh ./usr/share/man/man1/geo-mesh.1 ./usr/share/bash-completion/completions/mesh2vtu \
  ./usr/share/geotet/examples/Makefile ./usr/share/man/man5/geotet-complex.5; do
  expect_in contents.txt "$path"
done
echo "install: ok ($(basename "$deb"): $(cat depends.txt))"
