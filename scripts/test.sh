#!/usr/bin/env bash
# Quick start, part 2: set up, build, and run the whole test suite (CTest).
# Usage: scripts/test.sh [--sanitize]   (--sanitize: the ASan/UBSan build in build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
if [ "${1:-}" = "--sanitize" ]; then build_dir=build-asan; fi
scripts/setup.sh "$@"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)"
