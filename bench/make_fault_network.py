#!/usr/bin/env python3
"""Writes a fault network as a modeller would export it, for geo-conform's
benchmark: N gently curved fault sheets in a 10 x 8 x 3 km box, each a grid
of about CELLS x CELLS quads (two triangles each) in its own OBJ group. No
two faults share a vertex; they cross each other; their tops stop at
different depths (some short of the top); some stop a little short of
another fault; the ends run past the box or stop short of its sides.
Deterministic (a fixed seed). Prints the number of triangles.

usage: make_fault_network.py [--faults N] [--cells C] OUT.obj
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--faults", type=int, default=19)
    ap.add_argument("--cells", type=int, default=40)
    ap.add_argument("out")
    a = ap.parse_args()
    rng = random.Random(19)
    X, Y, Z = 10000.0, 8000.0, 3000.0
    lines, nv, ntri = [], 0, 0
    for f in range(a.faults):
        # A vertical-ish sheet along a strike line through the box, dipping 60-85 degrees.
        cx, cy = rng.uniform(0.15, 0.85) * X, rng.uniform(0.15, 0.85) * Y
        strike = rng.uniform(0, math.pi)
        dip = math.radians(rng.uniform(60, 85))
        half = rng.uniform(0.35, 0.8) * math.hypot(X, Y)  # some run past the box, some stop short
        top = Z - rng.choice([0.0, 0.0, rng.uniform(20, 300)])  # some tops short of the top
        bottom = -rng.uniform(0, 100)
        sx, sy = math.cos(strike), math.sin(strike)
        nx, ny = -sy, sx  # horizontal normal
        bend = rng.uniform(-0.05, 0.05)
        lines.append(f"g fault_{f + 1:02d}")
        n = a.cells
        for i in range(n + 1):
            u = -half + 2 * half * i / n
            for j in range(n + 1):
                z = bottom + (top - bottom) * j / n
                w = (Z - z) / math.tan(dip) + bend * u * u / half  # dip and a gentle curvature
                lines.append(f"v {cx + u * sx + w * nx:.3f} {cy + u * sy + w * ny:.3f} {z:.3f}")
        for i in range(n):
            for j in range(n):
                k = nv + i * (n + 1) + j + 1
                lines.append(f"f {k} {k + n + 1} {k + n + 2}")
                lines.append(f"f {k} {k + n + 2} {k + 1}")
                ntri += 2
        nv += (n + 1) * (n + 1)
    with open(a.out, "w") as out:
        out.write("\n".join(lines) + "\n")
    print(ntri)


if __name__ == "__main__":
    main()
