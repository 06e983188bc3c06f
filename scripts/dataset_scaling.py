#!/usr/bin/env python3
"""How graspq.dataset scales from 1 to 2 Dask workers on this machine, against what the machine
itself gives: prints the Markdown tables of docs/benchmarks.md ("Labelling datasets on Dask").

    PYTHONPATH=python /usr/bin/python3 scripts/dataset_scaling.py [--grasps 20000] [--repeats 2]

Each repeat runs the same dataset (four meshes of data/, `--grasps` grasps of 4 contacts each,
chunk 2000) with a LocalCluster of 1 and of 2 workers, alternately, and reads the timings from the
manifest. The control is the same evaluation without Dask: evaluate_batch over one object's grasps
with 1 and 2 TBB threads in this process, so the speed-up that two cores give to graspq's own
parallel loop is measured beside the one the pipeline reaches. Run it on a quiet machine: the
ratios mean nothing while other work shares the cores (the load average is printed with each row).
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
MESHES = [str(ROOT / "data" / "meshes" / f"{m}.off") for m in ("bunny", "elephant", "dino", "bull")]


def dataset_run(workers: int, grasps: int, chunk: int, out: pathlib.Path) -> dict:
    from graspq import dataset
    shutil.rmtree(out, ignore_errors=True)
    manifest = dataset.run(MESHES, out, {"contacts": 4, "grasps": grasps, "seed": 1}, workers=workers, chunk=chunk)
    assert manifest["complete"] == len(MESHES), manifest.get("failures")
    return manifest["runs"][-1]


def control(grasps: int) -> dict:
    """Seconds of evaluate_batch over `grasps` grasps of bull.off with 1 and 2 threads, twice each."""
    import graspq
    obj = graspq.GraspedObject(MESHES[-1])
    sampled = obj.sample_grasps(grasps, contacts=4, seed=1)
    positions = np.stack([g.positions for g in sampled])
    normals = np.stack([g.normals for g in sampled])
    obj.evaluate_batch(positions[:100], normals[:100], threads=1)  # the OWS and its index, built once
    seconds = {1: [], 2: []}
    for _ in range(2):
        for threads in (1, 2):
            began = time.perf_counter()
            obj.evaluate_batch(positions, normals, threads=threads)
            seconds[threads].append(time.perf_counter() - began)
    return {t: min(s) for t, s in seconds.items()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grasps", type=int, default=20000, help="grasps per object (default 20000)")
    parser.add_argument("--chunk", type=int, default=2000, help="grasps per task (default 2000)")
    parser.add_argument("--repeats", type=int, default=2, help="pairs of 1- and 2-worker runs (default 2)")
    args = parser.parse_args()
    work = pathlib.Path(tempfile.mkdtemp(prefix="graspq-scaling-"))
    print(f"{len(MESHES)} meshes x {args.grasps} grasps, chunk {args.chunk}; {os.cpu_count()} CPUs", file=sys.stderr)
    print("| workers | load | processing s | speed-up | evaluation wall s (sum) | evaluation CPU s | "
          "client CPU s | worker CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    one = None
    for _ in range(args.repeats):
        for workers in (1, 2):
            load = os.getloadavg()[0]
            r = dataset_run(workers, args.grasps, args.chunk, work / f"w{workers}")
            if workers == 1:
                one = r["processing_seconds"]
            speed = "" if workers == 1 else f"{one / r['processing_seconds']:.2f}x"
            print(f"| {workers} | {load:.1f} | {r['processing_seconds']:.2f} | {speed} | {r['evaluation_seconds']:.2f} | "
                  f"{r['evaluation_cpu_seconds']:.2f} | {r['client_cpu_seconds']:.2f} | {r.get('worker_cpu_seconds', 0):.2f} |",
                  flush=True)
    load = os.getloadavg()[0]
    c = control(args.grasps)
    print()
    print("| control: evaluate_batch, bull.off | load | 1 thread s | 2 threads s | speed-up |")
    print("|---|---|---|---|---|")
    print(f"| {args.grasps} grasps | {load:.1f} | {c[1]:.2f} | {c[2]:.2f} | {c[1] / c[2]:.2f}x |")
    shutil.rmtree(work, ignore_errors=True)
    json.dump({"control": c}, sys.stderr)
    print(file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
