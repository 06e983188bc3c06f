#!/usr/bin/env python3
"""The cost of `graspq robust` against S single evaluations (docs/benchmarks.md, "Robust quality").

For each mesh: 20 force-closure grasps from `graspq plan`; then, for S = 50 and 100 and 1 and 2
threads, the CPU time (user + system, of the whole process) of
  eval    the 20 grasps once (object set-up and the nominal evaluations),
  repeat  eval of a file with each grasp S + 1 times (S single evaluations more),
  robust  robust --samples S, with perturbations and with all sigmas 0.
The time per robust grasp is (robust - eval) / 20, compared with S x the median single-grasp
time_us of eval, and with (repeat - eval) / 20 (the same S evaluations done by eval). CPU time,
not wall time: on a shared machine the wall time of a process includes the time others ran.
Robust grasps per second are wall-clock: 20 / (robust wall - eval wall).

Usage: scripts/robust_benchmark.py [build/apps/graspq/graspq]
"""
import json
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
GRASPQ = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "apps" / "graspq" / "graspq")
CASES = [("bunny-70k.stl", "0.002"), ("elephant.off", "0.01")]  # sigma_position: ~1.5% of rho


def run(args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run([GRASPQ] + args, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return wall, cpu, [json.loads(line) for line in result.stdout.splitlines()]


def main():
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="robust-bench-"))
    for mesh, sigma_position in CASES:
        path = str(ROOT / "data" / "meshes" / mesh)
        grasps = scratch / f"{mesh}.jsonl"
        plan = subprocess.run([GRASPQ, "plan", "--mesh", path, "--contacts", "4", "--samples", "600", "--top", "20",
                               "--threads", "1", "--seed", "3"], capture_output=True, text=True, check=True)
        grasps.write_text(plan.stdout)
        lines = plan.stdout.splitlines()
        for samples in (50, 100):
            repeated = scratch / f"{mesh}.x{samples}.jsonl"
            repeated.write_text("".join((line + "\n") * (samples + 1) for line in lines))
            for threads in ("1", "2"):
                common = ["--mesh", path, "--threads", threads]
                eval_wall, eval_cpu, records = run(["eval", "--grasps", str(grasps)] + common)
                median = statistics.median(r["time_us"] for r in records)
                _, repeat_cpu, _ = run(["eval", "--grasps", str(repeated)] + common)
                robust = ["robust", "--grasps", str(grasps), "--samples", str(samples)] + common
                noisy_wall, noisy_cpu, noisy = run(robust + ["--sigma-position", sigma_position, "--sigma-rotation", "5",
                                                             "--sigma-friction", "0.1"])
                _, zero_cpu, _ = run(robust)
                n = len(noisy)
                per_grasp_us = (noisy_cpu - eval_cpu) / n * 1e6
                print(json.dumps({
                    "mesh": mesh, "threads": int(threads), "samples": samples, "median_single_us": round(median, 1),
                    "cpu_per_robust_grasp_ms": round(per_grasp_us / 1e3, 2),
                    "ratio_to_S_x_median": round(per_grasp_us / (samples * median), 2),
                    "ratio_to_eval_repeat": round((noisy_cpu - eval_cpu) / (repeat_cpu - eval_cpu), 2),
                    "zero_sigmas_ratio_to_eval_repeat": round((zero_cpu - eval_cpu) / (repeat_cpu - eval_cpu), 2),
                    "robust_grasps_per_s": round(n / (noisy_wall - eval_wall), 1),
                    "p_force_closure": round(statistics.mean(r["robust"]["p_force_closure"] for r in noisy), 3),
                }), flush=True)


if __name__ == "__main__":
    main()
