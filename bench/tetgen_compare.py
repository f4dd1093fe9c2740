#!/usr/bin/env python3
"""TetGen beside geo-mesh, for bench_mesh.sh: the same surfaces and regions.

    tetgen_compare.py poly   MODEL.gtc OUT.poly         # PLC with one region point per subdomain seed
    tetgen_compare.py report OUT.1.node OUT.1.ele MODEL.volumes
                                                        # tets, min/max dihedral, under 10, worst volume error
    tetgen_compare.py medit  OUT.1.node OUT.1.ele OUT.mesh
                                                        # TetGen's mesh as Medit, for geo-quality

The .gtc parser follows man/geotet-complex.5 (comments and blank lines
skipped; counts before lists). TetGen's region attribute is our subdomain id.
"""
import math
import sys


def read_gtc(path):
    lines = [l.strip() for l in open(path) if l.strip() and not l.lstrip().startswith("#")]
    pos = 0

    def take():
        nonlocal pos
        pos += 1
        return lines[pos - 1]

    assert take().startswith("GEOTET-COMPLEX")
    vertices = [tuple(float(x) for x in take().split()) for _ in range(int(take().split()[1]))]
    seeds = []
    for _ in range(int(take().split()[1])):
        line = take()
        words = line.rsplit('"', 1)[-1].split()
        if "SEED" in words:
            i = words.index("SEED")
            seeds.append((int(line.split()[1]), tuple(float(x) for x in words[i + 1:i + 4])))
    # Region points: TetGen wants one in every connected region, and a
    # stratum cut by a fault is two; so a point just in front of and behind
    # the largest triangle of every part, labelled by the part's pair.
    triangles = []
    diagonal = math.dist(*(tuple(f(v[k] for v in vertices) for k in range(3)) for f in (min, max)))
    for _ in range(int(take().split()[1])):
        parts = int(take().split("PARTS")[1].split()[0])
        for _ in range(parts):
            words = take().split()
            front, back = int(words[words.index("FRONT") + 1]), int(words[words.index("BACK") + 1])
            part = [tuple(int(x) for x in take().split()[:3]) for _ in range(int(words[1]))]
            triangles += part
            a, b, c = max(((vertices[t[0]], vertices[t[1]], vertices[t[2]]) for t in part),
                          key=lambda q: math.sqrt(dot(cross(sub(q[1], q[0]), sub(q[2], q[0])),
                                                      cross(sub(q[1], q[0]), sub(q[2], q[0])))))
            n = cross(sub(b, a), sub(c, a))
            length = math.sqrt(dot(n, n))
            centre = tuple((a[k] + b[k] + c[k]) / 3 for k in range(3))
            for sid, sign in ((front, 1), (back, -1)):
                if sid > 0:
                    seeds.append((sid, tuple(centre[k] + sign * 1e-4 * diagonal * n[k] / length for k in range(3))))
    return vertices, triangles, seeds


def write_poly(model, out):
    vertices, triangles, seeds = read_gtc(model)
    with open(out, "w") as f:
        f.write(f"{len(vertices)} 3 0 0\n")
        for i, v in enumerate(vertices):
            f.write(f"{i} {v[0]!r} {v[1]!r} {v[2]!r}\n")
        f.write(f"{len(triangles)} 0\n")
        for t in triangles:
            f.write(f"1\n3 {t[0]} {t[1]} {t[2]}\n")
        f.write("0\n")  # holes
        f.write(f"{len(seeds)}\n")
        for k, (sid, p) in enumerate(seeds):
            f.write(f"{k} {p[0]!r} {p[1]!r} {p[2]!r} {sid} -1\n")


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def dihedrals(p):
    normals = []
    for i in range(4):
        a, b, c = (p[(i + k) % 4] for k in (1, 2, 3))
        n = cross(sub(b, a), sub(c, a))
        if dot(n, sub(p[i], a)) > 0:
            n = (-n[0], -n[1], -n[2])
        length = math.sqrt(dot(n, n))
        normals.append((n[0] / length, n[1] / length, n[2] / length))
    return [math.degrees(math.acos(max(-1.0, min(1.0, -dot(normals[i], normals[j])))))
            for i in range(4) for j in range(i + 1, 4)]


def rows(path):
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                yield line


def write_medit(node_path, ele_path, out):
    nodes = rows(node_path)
    count = int(next(nodes)[0])
    index, points = {}, []
    for _ in range(count):
        r = next(nodes)
        index[int(r[0])] = len(points) + 1
        points.append(r[1:4])
    eles = rows(ele_path)
    tets = int(next(eles)[0])
    with open(out, "w") as f:
        f.write(f"MeshVersionFormatted 2\nDimension 3\nVertices\n{count}\n")
        for p in points:
            f.write(f"{p[0]} {p[1]} {p[2]} 0\n")
        f.write(f"Tetrahedra\n{tets}\n")
        for _ in range(tets):
            r = next(eles)
            region = int(float(r[5])) if len(r) > 5 else 0
            f.write(" ".join(str(index[int(x)]) for x in r[1:5]) + f" {region}\n")
        f.write("End\n")


def report(node_path, ele_path, volumes_path):
    nodes = rows(node_path)
    count = int(next(nodes)[0])
    points = {}
    for _ in range(count):
        r = next(nodes)
        points[int(r[0])] = tuple(float(x) for x in r[1:4])
    eles = rows(ele_path)
    header = next(eles)
    tets, lo, hi, under, volume = int(header[0]), 180.0, 0.0, 0, {}
    for _ in range(tets):
        r = next(eles)
        p = [points[int(x)] for x in r[1:5]]
        region = int(float(r[5])) if len(r) > 5 else 0
        d = dihedrals(p)
        lo, hi = min(lo, min(d)), max(hi, max(d))
        under += min(d) < 10
        volume[region] = volume.get(region, 0.0) + abs(dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0])))) / 6
    # NAME.volumes lists the strata in id order (testdata/README.md).
    expected = [float(l.split()[1]) for l in open(volumes_path) if l.strip()]
    errors = [abs(volume.get(i + 1, 0.0) - v) / v * 100 for i, v in enumerate(expected)]
    print(f"{tets} {lo:.2f} {hi:.2f} {under} {max(errors):.3f}")


if __name__ == "__main__":
    if sys.argv[1] == "poly":
        write_poly(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "medit":
        write_medit(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        report(sys.argv[2], sys.argv[3], sys.argv[4])
