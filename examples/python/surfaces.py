#!/usr/bin/env python3
"""Figs. 7 and 8 of Liu and Carpin, "A fast algorithm for grasp quality evaluation using the object
wrench space", IEEE CASE 2015: the disturbance-force surfaces of two grasps side by side. For
every force direction u (an icosphere of directions), I(u) is the largest intensity t such that the
force t u, pushing at any mesh vertex whose friction cone contains u, is resisted by the grasp; the
surface I(u) u encloses a larger volume for a more robust grasp. The two grasps are the best
4-contact grasp `graspq plan` finds (by Q_OWS) and a weaker force-closure grasp of the same run.

    /usr/bin/python3 examples/python/surfaces.py                  # bindings, elephant.off
    /usr/bin/python3 examples/python/surfaces.py --engine cli     # the same via `graspq surface --ply`

Writes docs/figures/surfaces.png (each grasp above its surface).
"""
import json
import subprocess
import sys
import tempfile

from _common import FIGURES, default_mesh, example_parser, graspq_cli, vertical_axis

import graspq
from graspq import plots


def surfaces_with_cli(mesh, grasps, directions):
    """`graspq surface --ply` for each grasp; returns the PLY paths and the JSON summaries."""
    work = tempfile.mkdtemp(prefix="graspq-surfaces-")
    plys, summaries = [], []
    for g in grasps:
        grasp_file, ply = f"{work}/{g.id}.json", f"{work}/{g.id}.ply"
        with open(grasp_file, "w") as handle:
            handle.write(g.to_json())
        out = subprocess.run([str(graspq_cli()), "surface", "--mesh", str(mesh), "--grasp", grasp_file, "--directions",
                              str(directions), "--ply", ply], check=True, capture_output=True, text=True).stdout
        plys.append(ply)
        summaries.append(json.loads(out))
    return plys, summaries


def main():
    parser = example_parser(__doc__)
    parser.add_argument("--samples", type=int, default=2000, help="candidates of graspq plan")
    parser.add_argument("--directions", type=int, default=2562)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engine", choices=["bindings", "cli"], default="bindings")
    parser.add_argument("--out", default=str(FIGURES / "surfaces.png"))
    args = parser.parse_args()
    mesh = args.mesh or default_mesh()

    obj = graspq.GraspedObject(mesh)
    plan = obj.plan(4, samples=args.samples, top=max(10, args.samples), seed=args.seed)  # every force-closure grasp
    if len(plan) < 2:
        sys.exit(f"only {len(plan)} force-closure grasps among {args.samples} candidates")
    best, weaker = plan.ranking[0], plan.ranking[(3 * len(plan)) // 4]  # the best, and one at the 75th rank percentile
    grasps = [best.grasp, weaker.grasp]
    if args.engine == "cli":
        surfaces, summaries = surfaces_with_cli(mesh, grasps, args.directions)
    else:
        computed = [obj.disturbance_surface(g, directions=args.directions) for g in grasps]
        surfaces, summaries = computed, [s.to_dict() for s in computed]
    titles = []
    for planned, summary in zip((best, weaker), summaries):
        check = summary["ows_edge_check"]
        titles.append(f"{planned.grasp.id} (rank {planned.rank} of {len(plan)})\nQ1 = {summary['q1']:.4f}, "
                      f"Q_OWS = {summary['q_ows']:.4f}, volume {summary['volume']:.3g}\n"
                      f"min I at the OWS edges / Q_OWS = {check['ratio']:.4f}")
        print(titles[-1].replace("\n", "; "), file=sys.stderr)
        assert check["holds"], summary
    plots.plot_pair(obj, *grasps, args.out, titles=titles, surfaces=surfaces, vertical_axis=vertical_axis(mesh),
                    suptitle=f"Disturbance-force surfaces I(u) u ({args.directions} directions, {args.engine})")
    print(f"wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
