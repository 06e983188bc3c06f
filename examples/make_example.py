#!/usr/bin/env python3
"""Writes the bundled example: an ellipsoidal object (semi-axes 6 x 4 x 3 cm, an icosphere with
3 subdivisions, 642 vertices) and a handful of grasps on it, with contacts on the exact ellipsoid
surface and its exact outward normals. Plain Python, deterministic; rerun to regenerate."""
import math
import json
import random

A, B, C = 0.06, 0.04, 0.03


def icosphere(subdivisions):
    t = (1 + math.sqrt(5)) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    norm = lambda p: tuple(x / math.sqrt(sum(y * y for y in p)) for x in p)
    v = [norm(p) for p in v]
    for _ in range(subdivisions):
        mid = {}
        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                v.append(norm(tuple((v[a][k] + v[b][k]) / 2 for k in range(3))))
                mid[key] = len(v) - 1
            return mid[key]
        nf = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def surface(theta, phi):
    """Point and outward unit normal of the ellipsoid at spherical angles (theta from +z)."""
    d = (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta))
    p = (A * d[0], B * d[1], C * d[2])
    g = (p[0] / A**2, p[1] / B**2, p[2] / C**2)
    n = math.sqrt(sum(x * x for x in g))
    return [round(x, 12) for x in p], [x / n for x in g]


def grasp(gid, angles, **extra):
    contacts = []
    for theta, phi in angles:
        p, n = surface(math.radians(theta), math.radians(phi))
        contacts.append({"position": p, "normal": n})
    return {"id": gid, "contacts": contacts, **extra}


if __name__ == "__main__":
    v, f = icosphere(3)
    with open("ellipsoid.off", "w") as out:
        out.write("OFF\n# graspq example: ellipsoid 0.06 x 0.04 x 0.03 m (examples/make_example.py)\n")
        out.write(f"{len(v)} {len(f)} 0\n")
        for x, y, z in v:
            out.write(f"{A * x:.17g} {B * y:.17g} {C * z:.17g}\n")
        for a, b, c in f:
            out.write(f"3 {a} {b} {c}\n")
    grasps = [
        grasp("pinch", [(90, 90), (90, 270)]),  # two fingers: never force closure
        grasp("tripod", [(90, 0), (90, 120), (90, 240)]),
        grasp("tripod-high-friction", [(90, 0), (90, 120), (90, 240)], friction=1.0),
        grasp("four-finger", [(60, 0), (120, 90), (60, 180), (120, 270)]),
        grasp("four-finger-d16", [(60, 0), (120, 90), (60, 180), (120, 270)], cone_edges=16),
        grasp("power", [(90, 0), (90, 180), (30, 90), (150, 90), (90, 45)]),
        grasp("one-sided", [(80, 10), (85, 20), (90, 30), (95, 40)]),
    ]
    rng = random.Random(5)
    for i in range(3):
        grasps.append(grasp(f"random-{i}", [(math.degrees(math.acos(rng.uniform(-1, 1))), rng.uniform(0, 360))
                                            for _ in range(4)]))
    with open("ellipsoid.grasps.jsonl", "w") as out:
        for g in grasps:
            out.write(json.dumps(g) + "\n")
