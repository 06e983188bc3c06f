#!/usr/bin/env bash
# Regenerates docs/benchmarks.md and its figures: sets up and builds graspq, runs every benchmark
# (each a `graspq bench` run, all methods side by side in one process), then writes the page.
# Takes about 6 minutes on 2 cores once graspq is built (317 s on 2026-12-25), plus the build.
# Usage: scripts/benchmarks.sh [--quick]
#   --quick  fewer grasps per run (for trying the pipeline; the numbers are then noisier)
set -euo pipefail
cd "$(dirname "$0")/.."
grasps=100; small=50
if [ "${1:-}" = "--quick" ]; then grasps=10; small=5; fi
scripts/setup.sh >/dev/null
graspq=build/apps/graspq/graspq
meshes=data/meshes
out=build/benchmarks
rm -rf "$out"; mkdir -p "$out" docs/figures
git rev-parse --short HEAD > "$out/commit" 2>/dev/null || true  # the commit measured, for the page
run() {  # name, then graspq bench arguments; a run that finds no grasp is recorded, not fatal
  local name="$1"; shift
  echo "== $name: graspq bench $*" >&2
  echo "graspq bench $*" > "$out/$name.cmd"
  cut -d' ' -f1 /proc/loadavg > "$out/$name.load"  # other work on the machine skews the threads study
  if ! "$graspq" bench "$@" --json "$out/$name.json" > "$out/$name.txt" 2> "$out/$name.err"; then
    echo "   (exit $?: $(tail -1 "$out/$name.err"))" >&2
  fi
  cat "$out/$name.txt" >&2 || true
}

# 1. Fig. 5 of Liu and Carpin (CASE 2015) on three meshes (the third has over 10,000 vertices).
for mesh in elephant.off bunny.off bunny-70k.stl; do
  stem="${mesh%.*}"
  run "fig5-$stem" --mesh "$meshes/$mesh" --lenient-stl --grasps "$grasps" --contacts 4 --friction 0.5 --cone-edges 8 \
      --seed 1 --csv "$out/fig5-$stem.csv" --plot "docs/figures/fig5-$stem.png"
done
# 2. Time per grasp against mesh size.
for mesh in pig.off gearwheel.stl bunny.off elephant.off dino.off bull.off bunny-70k.stl; do
  run "size-${mesh%.*}" --mesh "$meshes/$mesh" --lenient-stl --grasps "$small" --methods support,support-q1,pqh --no-setup --seed 2
done
# 3. Against cone edges d (the full hull grows fast with d: brute and qhull-q1 stop at 16).
for d in 4 6 8 12 16 24 32; do
  methods=support,pqh,paper
  [ "$d" -le 16 ] && methods="$methods,brute,qhull-q1"
  run "edges-$d" --mesh "$meshes/elephant.off" --grasps "$small" --cone-edges "$d" --methods "$methods" --no-setup --seed 3
done
# 4. Against contacts n (two point contacts are never force closure: that run records it).
for n in 2 3 4 5 6; do
  run "contacts-$n" --mesh "$meshes/elephant.off" --grasps "$small" --contacts "$n" --methods support,pqh,paper,brute,qhull-q1 \
      --no-setup --seed 4 --max-candidates 20000
done
# 5. Batch throughput on 1 and 2 threads (the same grasps; support computes Q_OWS).
for t in 1 2; do
  run "threads-$t" --mesh "$meshes/elephant.off" --grasps $((grasps * 20)) --methods support,support-q1,pqh --threads "$t" --no-setup --seed 5
done
# 6. graspq plan throughput (candidates evaluated per second) on 1 and 2 threads.
for t in 1 2; do
  echo "graspq plan --mesh $meshes/elephant.off --contacts 4 --samples $((grasps * 50)) --threads $t --seed 6" > "$out/plan-$t.cmd"
  cut -d' ' -f1 /proc/loadavg > "$out/plan-$t.load"
  "$graspq" plan --mesh "$meshes/elephant.off" --contacts 4 --samples $((grasps * 50)) --threads "$t" --seed 6 \
      > /dev/null 2> "$out/plan-$t.err" || echo "   (plan exit $?)" >&2
done
# 7. The held-out convex objects (data/heldout, written after the speed work was tuned): sampled
#    grasps and each object's own symmetric grasps, every method, each over all grasps in a row.
for path in data/heldout/*.off; do
  stem=$(basename "${path%.off}")
  for kind in sampled symmetric; do
    if [ "$kind" = sampled ]; then grasp_args=(--grasps $((grasps * 3 / 10)) --seed 5); else grasp_args=(--grasp-file "${path%.off}.grasps.jsonl"); fi
    run "heldout-$kind-$stem" --mesh "$path" "${grasp_args[@]}" --no-setup --methods brute,paper,support,qhull-q1,pqh \
        --repeat 3 --order method --csv "$out/heldout-$kind-$stem.csv"
  done
done
/usr/bin/python3 scripts/benchmarks.py "$out" docs/benchmarks.md
echo "wrote docs/benchmarks.md" >&2
