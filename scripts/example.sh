#!/usr/bin/env bash
# Quick start, part 1: set up, build, and evaluate the bundled example grasps (Q1 and Q_OWS).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
echo "graspq eval --mesh examples/ellipsoid.off --grasps examples/ellipsoid.grasps.jsonl --format table" >&2
build/apps/graspq/graspq eval --mesh examples/ellipsoid.off --grasps examples/ellipsoid.grasps.jsonl --format table
