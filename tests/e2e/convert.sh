# mesh2flac3d and mesh2vtu on the box model: what they write, their errors and
# exit statuses. (meshio's view of the same files: convert_meshio.sh; Gmsh
# inputs: convert_gmsh.sh.)
source "$(dirname "$0")/lib.sh"
DATA=$SRC/tests/data/convert

# The grid: strata as zone groups, the surfaces and six skin sides as face groups.
run 0 mesh2flac3d -v "$DATA/box.mesh" -o box.f3grid
[ -s box.f3grid ] || fail "no box.f3grid"
[ ! -s out ] || fail "mesh2flac3d printed data on stdout with -o FILE"
for header in 'ZGROUP "sandstone" SLOT "Default"' 'ZGROUP "clay cap" SLOT "Default"' \
  'FGROUP "horizon_1" SLOT "Default"' 'FGROUP "box" SLOT "Default"' 'FGROUP "East" SLOT "Skin"' \
  'FGROUP "West" SLOT "Skin"' 'FGROUP "North" SLOT "Skin"' 'FGROUP "South" SLOT "Skin"' \
  'FGROUP "Top" SLOT "Skin"' 'FGROUP "Bottom" SLOT "Skin"'; do
  expect_in box.f3grid "$header"
done
[ "$(grep -c '^ZGROUP' box.f3grid)" = 2 ] || fail "expected 2 zone groups"
[ "$(grep -c '^FGROUP' box.f3grid)" = 8 ] || fail "expected 8 face groups"
[ "$(grep -c '^G ' box.f3grid)" = 125 ] || fail "expected 125 gridpoints"
[ "$(grep -c '^Z T4 ' box.f3grid)" = 384 ] || fail "expected 384 zones"
[ "$(grep -c '^F T3 ' box.f3grid)" = 224 ] || fail "expected 224 faces (32 horizon, 192 boundary)"
! grep -q '^$' box.f3grid || fail "blank line in the grid"
expect_in err "zones reordered to be right-handed"
expect_in err "face group 'Top' (slot Skin): 32 faces"

# Every zone right-handed (plain Python: no meshio needed), although half the
# input tetrahedra are left-handed.
python3 - box.f3grid <<'EOF'
import sys
g, bad, zones = {}, 0, 0
for line in open(sys.argv[1]):
    w = line.split()
    if w and w[0] == "G":
        g[w[1]] = [float(x) for x in w[2:5]]
    elif w and w[0] == "Z":
        p = [g[i] for i in w[3:7]]
        a, b, c = ([p[k][i] - p[0][i] for i in range(3)] for k in (1, 2, 3))
        det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
        zones += 1
        bad += det <= 0
if zones != 384 or bad:
    sys.exit(f"{bad} of {zones} zones are not right-handed")
EOF

# Same input, same bytes; standard output gives the same grid.
run 0 mesh2flac3d "$DATA/box.mesh" -o -
cmp -s out box.f3grid || fail "stdout output differs from the file output"
# Without -o, standard output, as every tool: a pipe's end.
run 0 bash -c "cat '$DATA/box.mesh' | mesh2flac3d"
cmp -s out box.f3grid || fail "mesh2flac3d without -o did not write the grid to standard output"
run 0 mesh2flac3d --slot Strata --break-angle 180 "$DATA/box.mesh" -o one_side.f3grid
expect_in one_side.f3grid 'ZGROUP "sandstone" SLOT "Strata"'
[ "$(grep -c 'SLOT "Skin"' one_side.f3grid)" = 1 ] || fail "--break-angle 180 should make one skin side"

# FLAC3D 5: zones and zone groups only.
run 0 mesh2flac3d --legacy "$DATA/box.mesh" -o box.flac3d
expect_in box.flac3d 'ZGROUP "sandstone" SLOT 1'
expect_not_in box.flac3d 'FGROUP'
run 2 mesh2flac3d --legacy --slot Strata "$DATA/box.mesh" -o bad.flac3d
expect_in err "mesh2flac3d: error: --slot: FLAC3D 5 slots are numbers"
[ ! -e bad.flac3d ] || fail "a failed run left bad.flac3d"

# Errors: where and what, the shared format, no partial output.
run 2 mesh2flac3d nonexistent.mesh -o x.f3grid
expect_in err "mesh2flac3d: error: nonexistent.mesh: cannot open the file"
run 2 mesh2flac3d "$DATA/box.mesh" --slot
expect_in err "mesh2flac3d: error:"
expect_in err "--slot"
head -c 2000 "$DATA/box.mesh" > truncated.mesh
run 2 mesh2flac3d truncated.mesh -o t.f3grid
expect_in err "mesh2flac3d: error: truncated.mesh:"
[ ! -e t.f3grid ] || fail "a failed run left t.f3grid"
cat > flat.mesh <<'EOF'
MeshVersionFormatted 2
Dimension 3
Vertices
5
0 0 0 0
1 0 0 0
0 1 0 0
0 0 1 0
0.25 0.25 0.5 0
Tetrahedra
2
1 2 3 4 1
2 3 4 5 1
End
EOF
run 1 mesh2flac3d flat.mesh -o flat.f3grid
expect_in err "mesh2flac3d: error: flat.mesh: zone 2: the tetrahedron has zero volume"
[ ! -e flat.f3grid ] || fail "a rejected mesh left flat.f3grid"

# The .vtu and the surfaces.
run 0 mesh2vtu -v "$DATA/box.mesh" -o box.vtu --surfaces box.vtp --quality
head -c 200 box.vtu | grep -q 'compressor="vtkZLibDataCompressor"' || fail "box.vtu is not zlib-compressed"
expect_in box.vtu '<AppendedData encoding="raw">'
expect_in box.vtu 'Name="MaterialIDs"'
expect_in box.vtu 'Name="SubdomainNames" NumberOfComponents="2" ComponentName0="sandstone" ComponentName1="clay cap"'
expect_not_in box.vtu 'type="String"'
expect_in box.vtu 'Name="min_dihedral"'
expect_in box.vtp 'Name="SurfaceIDs"'
expect_in err "wrote 125 points and 384 cells"
run 2 mesh2vtu "$DATA/box.mesh" -o -
expect_in err "mesh2vtu: error: -o: VTK writes files"
run 2 mesh2vtu nonexistent.msh -o x.vtu
expect_in err "mesh2vtu: error: nonexistent.msh: cannot open the file"
[ ! -e x.vtu ] || fail "a failed run left x.vtu"
# mesh2flac3d reads what mesh2vtu wrote: the same groups.
run 0 mesh2flac3d box.vtu -o from_vtu.f3grid
expect_in from_vtu.f3grid 'ZGROUP "clay cap" SLOT "Default"'
[ "$(grep -c '^Z T4 ' from_vtu.f3grid)" = 384 ] || fail "expected 384 zones from the .vtu"
# --compression and --compression-level: each grid names its compressor and
# reads back (through VTK, into mesh2flac3d) as the same zones and groups.
grep -v '^\*' from_vtu.f3grid >from_vtu.body
for c in "none" "lz4 vtkLZ4DataCompressor" "lzma vtkLZMADataCompressor" "zlib vtkZLibDataCompressor"; do
  set -- $c
  run 0 mesh2vtu --compression "$1" --compression-level 1 "$DATA/box.mesh" -o "c_$1.vtu" --surfaces "c_$1.vtp"
  if [ "$1" = none ]; then
    expect_not_in "c_$1.vtu" 'compressor='
  else
    head -c 300 "c_$1.vtu" | grep -q "compressor=\"$2\"" || fail "c_$1.vtu does not name $2"
  fi
  run 0 mesh2flac3d "c_$1.vtu" -o "c_$1.f3grid"
  grep -v '^\*' "c_$1.f3grid" | cmp -s - from_vtu.body || fail "the grid written with --compression $1 reads back otherwise"
done
run 2 mesh2vtu --compression zstd "$DATA/box.mesh" -o bad.vtu
expect_in err "--compression"
run 2 mesh2vtu --compression-level 0 "$DATA/box.mesh" -o bad.vtu
expect_in err "--compression-level"
[ ! -e bad.vtu ] || fail "a rejected option left bad.vtu"
echo "convert: ok"
