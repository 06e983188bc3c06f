#!/usr/bin/env bash
# Quick start, part 2: set up, build, and run the whole test suite (CTest).
# Usage: scripts/test.sh [--sanitize]   (--sanitize: the ASan/UBSan build in build-asan, without the
# Python module; a sanitizer report fails the test it happens in)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_string_checks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
fi
scripts/setup.sh "$@"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)"
