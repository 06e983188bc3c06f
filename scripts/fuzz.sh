#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan, in build-fuzz) and runs them on
# their committed seed corpora (tests/fuzz/corpus/<harness>, copied: the committed seeds stay as
# they are). A crash, leak, timeout (10 s per input) or out-of-memory (2 GiB) fails the run; the
# input that caused it is written to build-fuzz/artifacts/<harness>/.
# Usage: scripts/fuzz.sh [--smoke] [--seconds S] [harness ...]
#   --smoke      every harness for 8 s (about a minute in all): what CI runs
#   --seconds S  every harness for S seconds (default 60)
#   harness      off stl obj ply grasp_line task_wrench evaluate (default: all)
# A finding becomes a regression: copy the artifact to tests/fuzz/regressions/<harness>/ with the
# harness's extension (docs/inputs.md); tests/fuzz/fuzz_regressions_test.cpp replays it.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
harnesses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) seconds=8; shift ;;
    --seconds) seconds="$2"; shift 2 ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) harnesses+=("$1"); shift ;;
  esac
done
[ ${#harnesses[@]} -eq 0 ] && harnesses=(off stl obj ply grasp_line task_wrench evaluate)

clang=""
for c in clang++ clang++-14 clang++-15 clang++-16; do
  if command -v "$c" >/dev/null; then clang="$c"; break; fi
done
if [ -z "$clang" ]; then  # Debian's clang (14 on Debian 12) brings libFuzzer's runtime with it
  echo "fuzz.sh: installing clang (libFuzzer)" >&2
  if [ "$(id -u)" -eq 0 ]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
    echo "fuzz.sh: needs clang++ with libFuzzer (Debian: apt-get install clang)" >&2; exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends clang >/dev/null
  clang=clang++
fi

build=build-fuzz
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$clang" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1" -DGRASPQ_BUILD_FUZZERS=ON -DGRASPQ_BUILD_TESTS=OFF -DGRASPQ_BUILD_APPS=OFF \
  -DGRASPQ_BUILD_PYTHON=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for h in "${harnesses[@]}"; do
  corpus="$build/corpus/$h"
  artifacts="$build/artifacts/$h/"
  mkdir -p "$corpus" "$artifacts"
  cp -n tests/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null || true
  log="$build/fuzz-$h.log"
  echo "== fuzz $h: ${seconds} s"
  if "$build/tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
       -max_len=4096 -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "   ok: $runs executions, corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "   FAILED (log: $log, input: $(ls -t "$artifacts" | head -1))"
    grep -m5 -E 'ERROR|SUMMARY|runtime error|terminate|Assertion' "$log" | sed 's/^/   /' || true
    failed+=("$h")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: no findings"
