#!/usr/bin/env python3
"""Fig. 6 of Liu and Carpin, "A fast algorithm for grasp quality evaluation using the object wrench
space", IEEE CASE 2015: Q1 and Q_OWS rank grasps differently. Samples 4-contact grasps on one
object, keeps the force-closure ones, compares the two rankings (Kendall's tau-b) and draws the
pair the two metrics disagree on most, each with the disturbance that limits it: every unit
disturbance force pushing anywhere on the surface is resisted up to intensity Q_OWS, and the
arrow is the one that reaches the grasp wrench space's boundary exactly there.

    /usr/bin/python3 examples/python/ranking.py            # elephant.off, 400 sampled grasps

Writes docs/figures/ranking-scatter.png (Q1 against Q_OWS) and docs/figures/ranking-pair.png.
`graspq compare --mesh M --sample 400 --seed 1` prints the same tau and pairs.
"""
import sys

import numpy as np
from matplotlib.figure import Figure

from _common import FIGURES, default_mesh, example_parser, vertical_axis

import graspq
from graspq import plots


def main():
    parser = example_parser(__doc__)
    parser.add_argument("--samples", type=int, default=400)
    parser.add_argument("--contacts", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default=str(FIGURES))
    args = parser.parse_args()
    mesh = args.mesh or default_mesh()

    obj = graspq.GraspedObject(mesh)
    grasps = obj.sample_grasps(args.samples, contacts=args.contacts, seed=args.seed)  # as graspq compare samples
    results = obj.evaluate_batch(grasps)  # support method: q1 and qows, in parallel
    kept = [(g, q) for g, q in zip(grasps, results) if q.status == "ok"]
    if len(kept) < 2:
        sys.exit(f"only {len(kept)} force-closure grasps among {args.samples}: sample more")
    q1 = np.array([q.q1 for _, q in kept])
    qows = np.array([q.qows for _, q in kept])
    tau = graspq.kendall_tau(q1, qows)
    pair = graspq.most_discordant_pairs(q1, qows, 1)[0]
    a, b = pair.preferred_by_x, pair.preferred_by_y  # a: preferred by Q1, b: by Q_OWS
    rank_q1, rank_qows = graspq.descending_ranks(q1), graspq.descending_ranks(qows)
    print(f"{len(kept)} force-closure grasps of {args.samples}; Kendall tau-b (Q1 vs Q_OWS) = {tau.tau_b:.3f}",
          file=sys.stderr)

    fig = Figure(figsize=plots.SIZES["ranking"], dpi=plots.DPI)
    ax = fig.add_subplot()
    ax.scatter(q1, qows, s=10, color="0.45", label="force-closure grasps")
    for k, label, color in ((a, "preferred by Q1", "#d62728"), (b, "preferred by Q_OWS", "#1f77b4")):
        ax.scatter(q1[k], qows[k], s=60, color=color, label=f"{kept[k][0].id}: {label}", zorder=3)
    ax.plot(q1[[a, b]], qows[[a, b]], color="0.2", linewidth=0.8, linestyle="--")
    ax.set_xlabel("Q1 (torques / rho)")
    ax.set_ylabel("Q_OWS")
    ax.set_title(f"{mesh.name if hasattr(mesh, 'name') else mesh}: {len(kept)} grasps, Kendall tau-b = "
                 f"{tau.tau_b:.3f}", fontsize=10)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    scatter_png = f"{args.out}/ranking-scatter.png"
    fig.savefig(scatter_png, dpi=plots.DPI)

    titles, limits = [], []
    for k, who in ((a, "Q1"), (b, "Q_OWS")):
        g, q = kept[k]
        limit = obj.limiting_disturbance(g)
        assert limit is not None  # a force-closure grasp
        limits.append(limit)
        titles.append(f"{g.id}, preferred by {who}\nQ1 = {q.q1:.4f} (rank {rank_q1[k]}), "
                      f"Q_OWS = {q.qows:.4f} (rank {rank_qows[k]})\nresists any disturbance up to "
                      f"{limit.intensity:.4f} (arrow: the limiting one)")
        print(titles[-1].replace("\n", "; "), file=sys.stderr)
    pair_png = f"{args.out}/ranking-pair.png"
    plots.plot_pair(obj, kept[a][0], kept[b][0], pair_png, titles=titles, disturbances=limits,
                    vertical_axis=vertical_axis(mesh),
                    suptitle=f"Q1 and Q_OWS disagree (discordance {pair.discordance:.2f})")
    print(f"wrote {scatter_png} and {pair_png}", file=sys.stderr)


if __name__ == "__main__":
    main()
