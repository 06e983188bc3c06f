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
  # -O1 and line tables only (instead of RelWithDebInfo's -O2 -g): what the sanitizers recommend,
  # with full stack traces, and it compiles in much less time; setup.sh keeps these cached flags.
  if command -v cmake >/dev/null; then
    cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPQ_SANITIZE=ON \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
  fi
fi
scripts/setup.sh "$@"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)"
