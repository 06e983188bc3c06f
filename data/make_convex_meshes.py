#!/usr/bin/env python3
"""Writes the three generated convex meshes of data/meshes/ (plain Python, deterministic; rerun
to regenerate, the output is byte-identical):

- box.off: a 10 x 6 x 4 cm box, faces split into grids (250 vertices; sharp edges and corners);
- closed-cylinder.off: radius 3 cm, height 12 cm, capped ends (1,298 vertices);
- ellipsoid.off: semi-axes 6 x 4 x 3 cm, an icosphere of 3 subdivisions (642 vertices), the same
  shape as examples/ellipsoid.off.

The box and the cylinder come from tests/soak/make_shapes.py, the ellipsoid from
examples/make_example.py; this script only calls them.

    python3 data/make_convex_meshes.py
"""
import importlib.util
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "data", "meshes")


def load(relative, name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, relative))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


shapes = load("tests/soak/make_shapes.py", "make_shapes")
example = load("examples/make_example.py", "make_example")

v, f = shapes.box()
shapes.write_off(os.path.join(OUT, "box.off"), v, f, "closed box 0.10 x 0.06 x 0.04 m")
v, f = shapes.closed_cylinder()
shapes.write_off(os.path.join(OUT, "closed-cylinder.off"), v, f, "closed cylinder r 0.03 m, h 0.12 m")
v, f = example.icosphere(3)
with open(os.path.join(OUT, "ellipsoid.off"), "w") as out:
    out.write("OFF\n# ellipsoid 0.06 x 0.04 x 0.03 m (data/make_convex_meshes.py)\n")
    out.write(f"{len(v)} {len(f)} 0\n")
    for x, y, z in v:
        out.write(f"{example.A * x:.17g} {example.B * y:.17g} {example.C * z:.17g}\n")
    for a, b, c in f:
        out.write(f"3 {a} {b} {c}\n")
