#!/usr/bin/env python3
"""Fig. 5 of Liu and Carpin, "A fast algorithm for grasp quality evaluation using the object wrench
space", IEEE CASE 2015: time per grasp of brute force, the ellipsoid approximation through
qhull and through the partial hull, the paper's Algorithm 1 and graspq's support method, over 100
force-closure grasps of one object (object set-up excluded).

    /usr/bin/python3 examples/python/timing_figure.py                  # bindings, elephant.off
    /usr/bin/python3 examples/python/timing_figure.py --engine bench   # the same via `graspq bench --csv`

Writes docs/figures/fig5-timing.csv (the `graspq bench --csv` format) and docs/figures/fig5-timing.png.
With the bindings, grasps are sampled uniformly by area (4 contacts, face normals), kept when force
closure, and every method runs on every grasp in turn (interleaved, so machine drift hits all alike).
"""
import csv
import random
import subprocess
import sys

from _common import FIGURES, default_mesh, example_parser, graspq_cli

import graspq
from graspq import plots

METHODS = ["brute", "ellipsoid-qhull", "ellipsoid-partial", "paper", "support"]
HEADER = ["grasp", "method", "time_us", "facets_built", "force_closure", "q1", "qows", "qellipsoid", "status"]


def force_closure_grasps(obj, count, contacts, seed):
    grasps, batch = [], 0
    while len(grasps) < count:
        sampled = obj.sample_grasps(2000, contacts=contacts, seed=seed + batch)
        for g, q in zip(sampled, obj.evaluate_batch(sampled, metrics="q1")):
            if q.force_closure and len(grasps) < count:
                grasps.append(g)
        batch += 1
        if batch > 50:
            sys.exit(f"fewer than {count} force-closure grasps in {50 * 2000} samples")
    return grasps


def time_with_bindings(mesh, count, contacts, seed, csv_path):
    obj = graspq.GraspedObject(mesh)
    grasps = force_closure_grasps(obj, count, contacts, seed)
    for method in METHODS:  # object set-up (OWS, index, ellipsoid), reported apart, not in the figure
        obj.evaluate(grasps[0], method=method)
    rows = []
    order = random.Random(seed)
    for i, g in enumerate(grasps):
        methods = METHODS[:]
        order.shuffle(methods)  # interleaved, in a different order for every grasp
        for method in methods:
            q = obj.evaluate(g, method=method)
            d = q.to_dict()
            rows.append([i, method, q.time_us, q.facets_built, int(q.force_closure), d.get("q1", ""),
                         d.get("qows", ""), d.get("qellipsoid", ""), q.status])
    rows.sort(key=lambda r: (r[0], METHODS.index(r[1])))
    with open(csv_path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(HEADER)
        writer.writerows(rows)
    # the exact methods agree on every grasp (the ellipsoid is approximate and below Q_OWS)
    by = {(r[0], r[1]): r for r in rows}
    for i in range(len(grasps)):
        brute, paper, support = (float(by[i, m][6]) for m in ("brute", "paper", "support"))
        assert abs(paper - brute) <= 1e-9 * brute and abs(support - brute) <= 1e-9 * brute, i
        assert float(by[i, "ellipsoid-qhull"][7]) <= brute * (1 + 1e-9)


def time_with_bench(mesh, count, contacts, seed, csv_path):
    command = [str(graspq_cli()), "bench", "--mesh", str(mesh), "--grasps", str(count), "--contacts", str(contacts),
               "--seed", str(seed), "--methods", ",".join(METHODS), "--no-setup", "--csv", str(csv_path)]
    print("running", " ".join(command), file=sys.stderr)
    subprocess.run(command, check=True, stdout=sys.stderr)


def main():
    parser = example_parser(__doc__)
    parser.add_argument("--grasps", type=int, default=100)
    parser.add_argument("--contacts", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engine", choices=["bindings", "bench"], default="bindings",
                        help="time through the Python bindings or with `graspq bench --csv`")
    parser.add_argument("--out", default=str(FIGURES / "fig5-timing.png"))
    args = parser.parse_args()
    mesh = args.mesh or default_mesh()
    csv_path = args.out.rsplit(".", 1)[0] + ".csv"
    (time_with_bench if args.engine == "bench" else time_with_bindings)(mesh, args.grasps, args.contacts, args.seed,
                                                                        csv_path)
    series = plots.read_bench_csv(csv_path)
    name = getattr(mesh, "name", str(mesh).rsplit("/", 1)[-1])
    plots.fig5(series, args.out, title=f"{name}: time per grasp, {args.grasps} force-closure grasps, n = "
                                        f"{args.contacts}, d = 8, mu = 0.5 ({args.engine})")
    for method, points in series.items():
        times = sorted(t for _, t in points)
        print(f"{method:18s} median {times[len(times) // 2] / 1000:8.3f} ms", file=sys.stderr)
    print(f"wrote {csv_path} and {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
