#!/usr/bin/env python3
"""Summarises `graspq bench --csv` runs (methods brute, paper, support, qhull-q1, pqh) into the
speed table of docs/benchmarks.md: per mesh, support's median and p90 time, the medians of its
grasp-by-grasp speed-ups over brute and paper, the worst grasp-by-grasp ratio over brute, its
median facets, pqh over qhull-q1, and support's time over pqh's. With a bench stdout next to each
CSV (NAME.txt), the support counters bench printed are added.

    python3 tests/soak/speed_table.py DIR [DIR_BEFORE]
"""
import csv
import os
import re
import statistics
import sys


def quantile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    pos = q * (len(v) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (pos - lo) * (v[hi] - v[lo])


def summarise(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.setdefault(int(r["grasp"]), {})[r["method"]] = r
    t = lambda g, m: float(rows[g][m]["time_us"])
    grasps = [g for g in rows if all(m in rows[g] for m in ("brute", "paper", "support", "qhull-q1", "pqh"))]
    support = [t(g, "support") for g in grasps]
    out = {
        "grasps": len(grasps),
        "median": quantile(support, 0.5),
        "p90": quantile(support, 0.9),
        "x_brute": quantile([t(g, "brute") / t(g, "support") for g in grasps], 0.5),
        "x_paper": quantile([t(g, "paper") / t(g, "support") for g in grasps], 0.5),
        "worst": min(t(g, "brute") / t(g, "support") for g in grasps if rows[g]["support"]["force_closure"] == "1"),
        "facets": quantile([float(rows[g]["support"]["facets_built"]) for g in grasps], 0.5),
        "pqh_x_qhull": quantile([t(g, "qhull-q1") / t(g, "pqh") for g in grasps], 0.5),
        "over_pqh": quantile([t(g, "support") / t(g, "pqh") for g in grasps], 0.5),
    }
    txt = path[:-4] + ".txt"
    if os.path.exists(txt):
        text = open(txt).read()
        m = re.search(r"^support: per grasp \(medians\) (\d+) exact and (\d+) bound support queries, ([\d.]+) index nodes", text, re.M)
        if m:
            out["queries"] = f"{m.group(1)} + {m.group(2)}"
            out["nodes"] = m.group(3)
        m = re.search(r"load ([\d.]+)", text)
        if m:
            out["load"] = m.group(1)
    return out


def main():
    after = sys.argv[1]
    before = sys.argv[2] if len(sys.argv) > 2 else None
    names = sorted(f[:-4] for f in os.listdir(after) if f.endswith(".csv"))
    print("| mesh | support median us | p90 us | x brute | x paper | worst x brute | facets | queries (exact + bound) | nodes/query | pqh x qhull-q1 | support / pqh | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        for tag, d in (("before", before), ("after", after)):
            if d is None or not os.path.exists(os.path.join(d, name + ".csv")):
                continue
            try:
                s = summarise(os.path.join(d, name + ".csv"))
            except (ValueError, KeyError, ZeroDivisionError):
                continue
            label = f"{name} ({tag})" if before else name
            print(f"| {label} | {s['median']:,.0f} | {s['p90']:,.0f} | {s['x_brute']:,.0f} | {s['x_paper']:,.1f} | "
                  f"{s['worst']:,.1f} | {s['facets']:.0f} | {s.get('queries', '-')} | {s.get('nodes', '-')} | "
                  f"{s['pqh_x_qhull']:,.0f} | {s['over_pqh']:.1f} | {s.get('load', '-')} |")


if __name__ == "__main__":
    main()
