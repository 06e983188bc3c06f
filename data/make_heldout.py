#!/usr/bin/env python3
"""Writes data/heldout/: eight convex objects and symmetric grasps on each, made after the speed
work on data/meshes/ was done, to check its ratios on shapes and grasps it was not tuned on
(docs/benchmarks.md, "Held-out shapes and symmetric grasps"). Plain Python, deterministic:
rerunning it rewrites the same bytes.

    python3 data/make_heldout.py

Each object is centred on the origin with its axes of symmetry on the coordinate axes (but
tilted-ellipsoid, turned by a fixed rotation), in metres:

- soap: a superellipsoid with exponents 0.4, semi-axes 4.5 x 3 x 1.5 cm (a rounded bar);
- can: a superquadric of revolution, radius 3.3 cm, height 12.2 cm, rounded rims (exponent 0.25);
- capsule: radius 2 cm, a cylinder 8 cm long between two hemispheres;
- geosphere: an icosphere of 3 subdivisions, radius 4 cm (sphere.off is a latitude-longitude one);
- frustum: a capped truncated cone, radii 4 and 2.5 cm, height 14 cm (a bottle's shoulder);
- hexprism: a hexagonal prism, circumradius 3 cm, length 10 cm (flat faces, sharp edges);
- bipyramid: an octahedron 10 x 6 x 6 cm, flat faces split into strips;
- tilted-ellipsoid: an icosphere ellipsoid 5 x 3.5 x 2 cm, turned 40 degrees about (1, 2, 3).

The grasps of NAME.grasps.jsonl place contacts where rays from the centre in symmetric sets of
directions leave the mesh: opposite pairs, tripods and rings of four about each axis, an antiprism
of six, and the tripod again with friction 1 and the ring with 16 cone edges. Each normal is the
shape's exact outward normal where the shape is smooth (the gradient of its implicit function)
and the hit triangle's where it is flat, so that the grasps are as symmetric as the shape.
"""
import importlib.util
import json
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "data", "heldout")


def load(relative, name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, relative))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def unit(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n)


def lathe(rings, bottom, top):
    """A closed mesh from rings of points (each the same length, bottom to top) between two pole
    points; every face oriented away from the origin (the shapes are convex around it)."""
    vertices = [bottom]
    for ring in rings:
        vertices += ring
    vertices.append(top)
    around = len(rings[0])
    index = lambda i, k: 1 + i * around + k % around
    faces = [(0, index(0, k + 1), index(0, k)) for k in range(around)]
    for i in range(len(rings) - 1):
        for k in range(around):
            a, b, c, d = index(i, k), index(i, k + 1), index(i + 1, k + 1), index(i + 1, k)
            faces += [(a, b, c), (a, c, d)]
    last = len(vertices) - 1
    faces += [(last, index(len(rings) - 1, k), index(len(rings) - 1, k + 1)) for k in range(around)]
    return vertices, [outward(vertices, f) for f in faces]


def outward(vertices, face):
    a, b, c = (vertices[i] for i in face)
    n = cross(sub(b, a), sub(c, a))
    centre = tuple((a[k] + b[k] + c[k]) / 3 for k in range(3))
    return face if dot(n, centre) > 0 else (face[0], face[2], face[1])


def signed_power(x, e):
    return math.copysign(abs(x) ** e, x)


# ---- the shapes: (vertices, faces, normal(p) or None for the hit face's) ----------------------

def superquadric(a, b, c, e1, e2, rings=40, around=64):
    """x = a C(eta)^e1 C(w)^e2, y = b C(eta)^e1 S(w)^e2, z = c S(eta)^e1."""
    ring_points = []
    for i in range(1, rings):
        eta = -math.pi / 2 + math.pi * i / rings
        ring = []
        for k in range(around):
            w = 2 * math.pi * k / around
            ce, se = signed_power(math.cos(eta), e1), signed_power(math.sin(eta), e1)
            ring.append((a * ce * signed_power(math.cos(w), e2), b * ce * signed_power(math.sin(w), e2), c * se))
        ring_points.append(ring)
    v, f = lathe(ring_points, (0.0, 0.0, -c), (0.0, 0.0, c))

    def normal(p):
        # gradient of F = ((x/a)^(2/e2) + (y/b)^(2/e2))^(e2/e1) + (z/c)^(2/e1)
        x, y, z = abs(p[0]) / a, abs(p[1]) / b, abs(p[2]) / c
        s = x ** (2 / e2) + y ** (2 / e2)
        outer = (e2 / e1) * s ** (e2 / e1 - 1) if s > 0 else 0.0
        gx = outer * (2 / e2) * x ** (2 / e2 - 1) / a if x > 0 else 0.0
        gy = outer * (2 / e2) * y ** (2 / e2 - 1) / b if y > 0 else 0.0
        gz = (2 / e1) * z ** (2 / e1 - 1) / c if z > 0 else 0.0
        return unit((math.copysign(gx, p[0]), math.copysign(gy, p[1]), math.copysign(gz, p[2])))

    return v, f, normal


def capsule(radius=0.02, length=0.08, cap_rings=12, side_rings=16, around=48):
    profile = []  # (r, z) from bottom to top, the poles excluded
    for i in range(1, cap_rings + 1):
        t = -math.pi / 2 + (math.pi / 2) * i / cap_rings
        profile.append((radius * math.cos(t), -length / 2 + radius * math.sin(t)))
    for i in range(1, side_rings):
        profile.append((radius, -length / 2 + length * i / side_rings))
    for i in range(cap_rings):
        t = (math.pi / 2) * i / cap_rings
        profile.append((radius * math.cos(t), length / 2 + radius * math.sin(t)))
    rings = [[(r * math.cos(2 * math.pi * k / around), r * math.sin(2 * math.pi * k / around), z) for k in range(around)]
             for r, z in profile]
    v, f = lathe(rings, (0.0, 0.0, -length / 2 - radius), (0.0, 0.0, length / 2 + radius))

    def normal(p):
        z = max(-length / 2, min(length / 2, p[2]))
        return unit((p[0], p[1], p[2] - z))

    return v, f, normal


def revolved(profile, around, bottom, top, half_turn=True):
    """Revolved about z with `around` flat segments; `half_turn`: turned half a segment, so that
    the grasps' directions in the coordinate planes meet the middle of a face, not an edge."""
    phase = math.pi / around if half_turn else 0.0
    rings = [[(r * math.cos(phase + 2 * math.pi * k / around), r * math.sin(phase + 2 * math.pi * k / around), z)
              for k in range(around)] for r, z in profile]
    return lathe(rings, (0.0, 0.0, bottom), (0.0, 0.0, top))


def frustum(r_bottom=0.04, r_top=0.025, height=0.14, cap_rings=6, side_rings=20, around=48):
    profile = [(r_bottom * i / cap_rings, -height / 2) for i in range(1, cap_rings + 1)]
    profile += [(r_bottom + (r_top - r_bottom) * i / side_rings, -height / 2 + height * i / side_rings)
                for i in range(1, side_rings)]
    profile += [(r_top * (cap_rings - i) / cap_rings, height / 2) for i in range(cap_rings)]
    v, f = revolved(profile, around, -height / 2, height / 2)
    return v, f, None


def hexprism(radius=0.03, length=0.10, cap_rings=3, side_rings=10):
    # a prism along x: revolved about z with 6 segments, then x and z swapped (a proper rotation
    # with one axis negated keeps the faces outward)
    profile = [(radius * i / cap_rings, -length / 2) for i in range(1, cap_rings + 1)]
    profile += [(radius, -length / 2 + length * i / side_rings) for i in range(1, side_rings)]
    profile += [(radius * (cap_rings - i) / cap_rings, length / 2) for i in range(cap_rings)]
    # (not turned: the faces then face +-y and +-z, where the pinches and rings press)
    v, f = revolved(profile, 6, -length / 2, length / 2, half_turn=False)
    v = [(z, y, -x) for x, y, z in v]
    return v, [outward(v, face) for face in f], None


def bipyramid(half=(0.05, 0.03, 0.03), strips=6):
    # revolved with 4 segments (flat faces), then stretched along x
    profile = [(half[1] * i / strips, -half[2] + half[2] * i / strips) for i in range(1, strips + 1)]
    profile += [(half[1] * (strips - i) / strips, half[2] * i / strips) for i in range(1, strips)]
    v, f = revolved(profile, 4, -half[2], half[2])
    v = [(x * half[0] / half[1], y, z) for x, y, z in v]
    return v, f, None


def rotation(axis, degrees):
    x, y, z = unit(axis)
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    return ((t * x * x + c, t * x * y - s * z, t * x * z + s * y),
            (t * x * y + s * z, t * y * y + c, t * y * z - s * x),
            (t * x * z - s * y, t * y * z + s * x, t * z * z + c))


def apply(m, p):
    return tuple(dot(m[r], p) for r in range(3))


def ellipsoid(semi, turn=None, subdivisions=3):
    example = load("examples/make_example.py", "make_example")
    unit_v, f = example.icosphere(subdivisions)
    m = turn if turn is not None else ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    v = [apply(m, (semi[0] * p[0], semi[1] * p[1], semi[2] * p[2])) for p in unit_v]
    mt = tuple(tuple(m[c][r] for c in range(3)) for r in range(3))  # the inverse rotation

    def normal(p):
        q = apply(mt, p)
        return unit(apply(m, tuple(q[k] / semi[k] ** 2 for k in range(3))))

    return v, [outward(v, face) for face in f], normal


# ---- symmetric grasps ----------------------------------------------------------------------

def ray_hit(vertices, faces, direction):
    """The point where the ray from the origin along `direction` leaves the mesh, and the
    outward unit normal of the triangle it crosses (Moller-Trumbore; the farthest crossing)."""
    best = None
    for face in faces:
        a, b, c = (vertices[i] for i in face)
        e1, e2 = sub(b, a), sub(c, a)
        p = cross(direction, e2)
        det = dot(e1, p)
        if abs(det) < 1e-18:
            continue
        s = (-a[0], -a[1], -a[2])
        u = dot(s, p) / det
        q = cross(s, e1)
        w = dot(direction, q) / det
        if u < -1e-12 or w < -1e-12 or u + w > 1 + 1e-12:
            continue
        t = dot(e2, q) / det
        if t > 0 and (best is None or t > best[0]):
            best = (t, unit(cross(e1, e2)))
    t, n = best
    return tuple(t * x for x in direction), n


def around_axis(axis, degrees, elevation=0.0):
    """A direction at `degrees` about a coordinate axis (0 x, 1 y, 2 z), `elevation` degrees
    out of the plane orthogonal to it."""
    u, v = [(1, 2), (2, 0), (0, 1)][axis]
    d = [0.0, 0.0, 0.0]
    a, e = math.radians(degrees), math.radians(elevation)
    d[u], d[v], d[axis] = math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)
    return tuple(d)


GRASPS = [
    # (id, directions, extra keys)
    ("pinch-x", [(1, 0, 0.2), (1, 0, -0.2), (-1, 0, 0.2), (-1, 0, -0.2)], {}),
    ("pinch-y", [(0.2, 1, 0), (-0.2, 1, 0), (0.2, -1, 0), (-0.2, -1, 0)], {}),
    ("tripod-z", [around_axis(2, a) for a in (0, 120, 240)], {}),
    ("tripod-x", [around_axis(0, a) for a in (90, 210, 330)], {}),
    ("tripod-z-mu1", [around_axis(2, a) for a in (0, 120, 240)], {"friction": 1.0}),
    ("ring-z", [around_axis(2, a) for a in (45, 135, 225, 315)], {}),
    ("ring-y", [around_axis(1, a) for a in (0, 90, 180, 270)], {}),
    ("ring-z-d16", [around_axis(2, a) for a in (45, 135, 225, 315)], {"cone_edges": 16}),
    ("antiprism", [around_axis(2, a, 25) for a in (0, 120, 240)] + [around_axis(2, a, -25) for a in (60, 180, 300)], {}),
]


def grasps_of(vertices, faces, normal, turn=None):
    lines = []
    for gid, directions, extra in GRASPS:
        contacts = []
        for d in directions:
            d = unit(d if turn is None else apply(turn, d))
            p, face_normal = ray_hit(vertices, faces, d)
            n = normal(p) if normal is not None else face_normal
            contacts.append({"position": [round(x, 15) for x in p], "normal": [round(x, 15) for x in n]})
        lines.append(json.dumps({"id": gid, "contacts": contacts, **extra}))
    return lines


def main():
    os.makedirs(OUT, exist_ok=True)
    make_shapes = load("tests/soak/make_shapes.py", "make_shapes")  # its write_off
    turn = rotation((1, 2, 3), 40)
    shapes = [
        ("soap", "superellipsoid 0.045 x 0.03 x 0.015 m, exponents 0.4", superquadric(0.045, 0.03, 0.015, 0.4, 0.4), None),
        ("can", "superquadric of revolution r 0.033 m, h 0.122 m, exponent 0.25",
         superquadric(0.033, 0.033, 0.061, 0.25, 1.0), None),
        ("capsule", "capsule r 0.02 m, cylinder 0.08 m", capsule(), None),
        ("geosphere", "icosphere r 0.04 m, 3 subdivisions", ellipsoid((0.04, 0.04, 0.04)), None),
        ("frustum", "capped truncated cone r 0.04 / 0.025 m, h 0.14 m", frustum(), None),
        ("hexprism", "hexagonal prism circumradius 0.03 m, length 0.10 m along x", hexprism(), None),
        ("bipyramid", "octahedron 0.10 x 0.06 x 0.06 m", bipyramid(), None),
        ("tilted-ellipsoid", "ellipsoid 0.05 x 0.035 x 0.02 m turned 40 degrees about (1, 2, 3)",
         ellipsoid((0.05, 0.035, 0.02), turn), turn),
    ]
    for name, comment, (v, f, normal), grasp_turn in shapes:
        make_shapes.write_off(os.path.join(OUT, name + ".off"), v, f, comment, source="data/make_heldout.py")
        with open(os.path.join(OUT, name + ".grasps.jsonl"), "w") as out:
            out.write("\n".join(grasps_of(v, f, normal, grasp_turn)) + "\n")
        print(f"{name}: {len(v)} vertices, {len(f)} triangles, {len(GRASPS)} grasps")


if __name__ == "__main__":
    main()
