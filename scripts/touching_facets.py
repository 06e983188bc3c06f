#!/usr/bin/env python3
"""How much of the full hull the partial hull builds, on sampled and on symmetric grasps
(docs/benchmarks.md, "Why symmetric grasps cost more: the facets that touch the ball").

For each object of data/heldout/ and each force-closure grasp, sampled (30, 4 contacts, seed 5)
or from the object's symmetric grasp file: the GWS (n d points, the object's torque scale), its
full hull by qhull, the share of its (triangulated) facets with an offset within 10% of Q1, the
facets whose offset is within 1e-9 (relative) of Q1 (distinct planes), the points on those planes, and the facets pqh builds (created, deleted ones included) for Q1. A partial
hull P that certifies Q1 contains the ball of radius Q1, so it contains the point where the ball
touches each such facet; a generic grasp has one, a symmetric one has many.

Prints a markdown table of medians. Usage, after a build (which puts the compiled module in
python/graspq): /usr/bin/python3 scripts/touching_facets.py
"""
import pathlib
import statistics
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
try:  # PYTHONPATH=python, the graspq.pth of scripts/setup.sh, or an installed package
    import graspq
except ImportError:  # the checkout's own package, where the build puts the compiled module
    sys.path.insert(0, str(ROOT / "python"))
    import graspq

TOUCH = 1e-9  # relative to Q1: a facet this close to Q1 touches the ball (ties of symmetric grasps)


def study(obj, grasp):
    mu = grasp.friction if grasp.friction is not None else 0.5
    d = grasp.cone_edges if grasp.cone_edges is not None else 8
    quality = obj.evaluate(grasp, method="pqh", metrics="q1", friction=mu, cone_edges=d)
    if not quality.force_closure:
        return None
    w = graspq.grasp_wrench_points(grasp.positions, grasp.normals, obj.center_of_mass, mu, d,
                                   torque_scale=obj.rho)
    hull = graspq.convex_hull(w, "Qt")
    normals, offsets = np.asarray(hull.normals), np.asarray(hull.offsets)
    if offsets.mean() < 0:  # qhull's sign convention: make the offsets the distances from the origin
        normals, offsets = -normals, -offsets
    q1 = offsets.min()
    if abs(q1 - quality.q1) > 1e-9 * q1:
        raise SystemExit(f"{obj.source}: qhull's Q1 {q1!r} is not pqh's {quality.q1!r}")
    touching = np.nonzero(offsets <= q1 * (1 + TOUCH))[0]
    planes, on_planes = [], set()  # qhull's Qt splits a facet with more than 6 points into simplices
    for k in touching:
        if all(np.abs(normals[k] - n).max() > TOUCH for n in planes):
            planes.append(normals[k])
        on_planes.update(np.nonzero(np.abs(w @ normals[k] - offsets[k]) <= TOUCH * q1)[0].tolist())
    return dict(points=len(w), full=len(offsets), near=np.mean(offsets <= 1.1 * q1),
                touching=len(planes), on_planes=len(on_planes),
                built=quality.facets_built, share=quality.facets_built / len(offsets))


def main():
    print("| mesh | grasps | points | full hull facets | share within 10% of Q1 | GWS facets touching the ball | points on them "
          "| facets pqh builds | built / full hull (min to max) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for path in sorted((ROOT / "data" / "heldout").glob("*.off")):
        obj = graspq.GraspedObject(path)
        sets = [("sampled", obj.sample_grasps(30, 4, seed=5)),
                ("symmetric", graspq.read_grasps(path.with_suffix(".grasps.jsonl")))]
        for name, grasps in sets:
            rows = [r for r in (study(obj, g) for g in grasps) if r is not None]
            med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
            shares = [r["share"] for r in rows]
            print(f"| {path.stem}, {name} | {len(rows)} | {med['points']:g} | {med['full']:g} | {med['near']:.3f} | "
                  f"{med['touching']:g} | {med['on_planes']:g} | {med['built']:g} | "
                  f"{med['share']:.2f} ({min(shares):.2f} to {max(shares):.2f}) |")


if __name__ == "__main__":
    main()
