#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz) with clang-14 + ASan + UBSan and runs each one on
# its seed corpus for a bounded time. Fails on any crash, sanitizer report, leak, timeout or
# out-of-memory; prints executions per second of each harness.
#   scripts/fuzz.sh [--seconds N] [--build DIR] [--only NAME]
# A DIR already configured with -DCSG_BUILD_FUZZERS=ON (as .ci/run's sanitizer build is: clang-14,
# ASan + UBSan, tests and harnesses from one instrumented library) is built as it is, not reconfigured.
# A finding is written to DIR/findings/<harness>/crash-* (or leak-, timeout-, oom-); once the bug is
# fixed, copy the file into tests/fuzz/corpus/<harness>/ as a regression input.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=30
build=build-fuzz
only=""
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    *) echo "usage: scripts/fuzz.sh [--seconds N] [--build DIR] [--only NAME]" >&2; exit 2 ;;
  esac
done

scripts/install-deps.sh --fuzz
# New build folders use Ninja (installed above); a configured folder keeps its generator.
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
if ! grep -qs '^CSG_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt"; then
  # -O1 -g: fast enough to fuzz, and reports keep their stack traces.
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCSG_BUILD_FUZZERS=ON -DCSG_SANITIZE=address,undefined \
    -DCSG_BUILD_TESTS=OFF -DCSG_BUILD_TOOLS=OFF -DCSG_BUILD_BENCH=OFF -DCSG_INSTALL=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target csg_fuzzers

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
printf '%-28s %8s %10s %8s %s\n' harness seconds exec/s corpus result
for fuzzer in "$build"/tests/fuzz/fuzz_*; do
  [[ -x "$fuzzer" ]] || continue
  name=$(basename "$fuzzer")
  [[ -z "$only" || "$name" == "$only" ]] || continue
  seeds="tests/fuzz/corpus/$name"
  work="$build/corpus/$name"        # grows while fuzzing; the committed seeds stay as they are
  findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  log="$build/findings/$name.log"
  # -max_len: the seeds are small and parsers are linear, so 64 KiB reaches every code path;
  # -rss_limit_mb / -malloc_limit_mb catch an allocation sized from a header count;
  # -timeout: one input taking more than 10 s is a hang.
  if "$fuzzer" "$work" "$seeds" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
       -malloc_limit_mb=1024 -timeout=10 -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log)"
    status=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  rate=$(awk -v e="${execs:-0}" -v s="${secs:-$seconds}" 'BEGIN { if (s < 1) s = 1; printf "%d", e / s }')
  printf '%-28s %8s %10s %8s %s\n' "$name" "${secs:-?}" "$rate" "$(ls "$work" | wc -l)" "$result"
  if [[ $result != ok ]]; then
    grep -m1 -E "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|FINDING" "$log" || true
    ls "$findings" | sed 's/^/  finding: /'
  fi
done
exit $status
