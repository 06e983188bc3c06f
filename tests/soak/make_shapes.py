#!/usr/bin/env python3
"""Writes two closed convex test shapes for the soak and the benchmarks (plain Python,
deterministic): box.off, a 10 x 6 x 4 cm box whose faces are split into grids (sharp edges and
corners, large flat regions), and closed-cylinder.off, a cylinder of radius 3 cm and height 12 cm
with capped ends (a smooth side, two flat caps, two circular edges).

    python3 tests/soak/make_shapes.py OUTPUT_DIR
"""
import math
import os
import sys


def write_off(path, vertices, faces, comment, source="tests/soak/make_shapes.py"):
    """Writes an OFF file of triangles, its comment naming the script that made it (`source`)."""
    with open(path, "w") as out:
        out.write(f"OFF\n# {comment} ({source})\n{len(vertices)} {len(faces)} 0\n")
        for v in vertices:
            out.write(" ".join(f"{x:.17g}" for x in v) + "\n")
        for f in faces:
            out.write("3 " + " ".join(str(i) for i in f) + "\n")


class Welder:
    """Merges vertices that coincide (grid points on shared edges)."""

    def __init__(self):
        self.index, self.vertices = {}, []

    def add(self, p):
        key = tuple(round(x, 12) for x in p)
        if key not in self.index:
            self.index[key] = len(self.vertices)
            self.vertices.append(p)
        return self.index[key]


def box(size=(0.10, 0.06, 0.04), cells=(10, 6, 4)):
    w = Welder()
    faces = []
    h = [s / 2 for s in size]
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for sign in (-1, 1):
            grid = {}
            for i in range(cells[u] + 1):
                for j in range(cells[v] + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = sign * h[axis]
                    p[u] = -h[u] + size[u] * i / cells[u]
                    p[v] = -h[v] + size[v] * j / cells[v]
                    grid[i, j] = w.add(p)
            for i in range(cells[u]):
                for j in range(cells[v]):
                    a, b, c, d = grid[i, j], grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]
                    # Outward orientation: (u, v, axis) is right-handed, so u x v = +axis.
                    faces += [(a, b, c), (a, c, d)] if sign > 0 else [(a, c, b), (a, d, c)]
    return w.vertices, faces


def closed_cylinder(radius=0.03, height=0.12, around=48, along=16, rings=6):
    w = Welder()
    faces = []
    ring = lambda r, z: [w.add((r * math.cos(2 * math.pi * k / around), r * math.sin(2 * math.pi * k / around), z))
                         for k in range(around)]
    side = [ring(radius, -height / 2 + height * i / along) for i in range(along + 1)]
    for i in range(along):
        for k in range(around):
            a, b = side[i][k], side[i][(k + 1) % around]
            c, d = side[i + 1][(k + 1) % around], side[i + 1][k]
            faces += [(a, b, c), (a, c, d)]
    for z, sign in ((height / 2, 1), (-height / 2, -1)):
        rs = [ring(radius * (rings - i) / rings, z) for i in range(rings)]  # rs[0] is the rim
        centre = w.add((0.0, 0.0, z))
        for i in range(rings - 1):
            for k in range(around):
                a, b = rs[i][k], rs[i][(k + 1) % around]
                c, d = rs[i + 1][(k + 1) % around], rs[i + 1][k]
                faces += [(a, b, c), (a, c, d)] if sign > 0 else [(a, c, b), (a, d, c)]
        inner = rs[-1]
        for k in range(around):
            a, b = inner[k], inner[(k + 1) % around]
            faces.append((centre, a, b) if sign > 0 else (centre, b, a))
    return w.vertices, faces


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    v, f = box()
    write_off(os.path.join(out, "box.off"), v, f, "closed box 0.10 x 0.06 x 0.04 m")
    v, f = closed_cylinder()
    write_off(os.path.join(out, "closed-cylinder.off"), v, f, "closed cylinder r 0.03 m, h 0.12 m")
