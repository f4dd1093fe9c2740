# geo-quality reads the mesh formats mesh2vtu and mesh2flac3d read: the same
# mesh as Medit .mesh, Gmsh .msh (written here, independently of GeoTet) and
# VTK .vtu (from mesh2vtu) gives the same tetrahedra and the same metrics, per
# subdomain and by name; by extension, by content on standard input, and as
# --input-format says.
source "$(dirname "$0")/lib.sh"

run 0 geo-mesh --threads 1 "$TESTDATA/layercake.gtc" -o layercake.mesh
run 0 mesh2vtu layercake.mesh -o layercake.vtu
# Gmsh 2.2 ASCII: tetrahedra (type 4) and triangles (type 2), the ref as the
# physical and elementary tag, the Medit names as $PhysicalNames.
python3 - layercake.mesh layercake.msh <<'PY'
import sys
words, names = [], []
for line in open(sys.argv[1]):
    text, _, comment = line.partition("#")
    c = comment.split(None, 2)
    if len(c) == 3 and c[0] in ("subdomain", "surface"):
        names.append((3 if c[0] == "subdomain" else 2, int(c[1]), c[2].strip()))
    words += text.split()
def section(name, width):
    i = words.index(name)
    n = int(words[i + 1])
    return [words[i + 2 + k * width:i + 2 + (k + 1) * width] for k in range(n)]
vertices = section("Vertices", 4)
elements = [(2, t) for t in section("Triangles", 4)] + [(4, t) for t in section("Tetrahedra", 5)]
with open(sys.argv[2], "w") as out:
    out.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n%d\n" % len(names))
    for dim, tag, name in names:
        out.write('%d %d "%s"\n' % (dim, tag, name))
    out.write("$EndPhysicalNames\n$Nodes\n%d\n" % len(vertices))
    for k, v in enumerate(vertices):
        out.write("%d %s %s %s\n" % (k + 1, v[0], v[1], v[2]))
    out.write("$EndNodes\n$Elements\n%d\n" % len(elements))
    for k, (kind, e) in enumerate(elements):
        out.write("%d %d 2 %s %s %s\n" % (k + 1, kind, e[-1], e[-1], " ".join(e[:-1])))
    out.write("$EndElements\n")
PY

run 0 geo-quality --format json layercake.mesh
cp out mesh.json
run 0 geo-quality --format json layercake.msh
cp out msh.json
run 0 geo-quality --format json layercake.vtu
cp out vtu.json
run 0 geo-quality --format json - < layercake.vtu
cp out stdin_vtu.json
cp layercake.msh layercake.txt
run 0 geo-quality --format json --input-format msh layercake.txt
cp out named_msh.json
python3 - mesh.json msh.json vtu.json stdin_vtu.json named_msh.json <<'PY'
import json, sys
reports = [json.load(open(p)) for p in sys.argv[1:]]
medit = reports[0]
assert medit["tetrahedra"] > 100 and len(medit["subdomains"]) >= 2, "the mesh is too small to tell"
assert all(s["name"] for s in medit["subdomains"]), "the Medit mesh has unnamed subdomains"
for path, r in zip(sys.argv[2:], reports[1:]):
    assert r["tetrahedra"] == medit["tetrahedra"], (path, r["tetrahedra"], medit["tetrahedra"])
    assert r["whole_mesh"] == medit["whole_mesh"], path + ": whole-mesh metrics differ"
    assert r["subdomains"] == medit["subdomains"], path + ": subdomain metrics or names differ"
PY

# A format it cannot tell is an error that says what it reads.
printf 'solid x\n' > unknown.dat
run 2 geo-quality unknown.dat
expect_in err "geo-quality: error: unknown.dat: cannot tell the mesh format"
run 2 geo-quality --input-format stl layercake.mesh
expect_in err 'geo-quality: error: --input-format: unknown mesh format "stl"; expected auto, mesh, msh or vtu'
