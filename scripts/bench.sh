#!/usr/bin/env bash
# Runs libcsg's benchmark suite and the PyTorch side-by-side, printing the commit and the CPU.
#   scripts/bench.sh [BUILD_DIR] [--quick]
# BUILD_DIR (default: build) must have the bench targets built:
#   cmake --build BUILD_DIR --target csg_bench_model csg_bench_nav csg_bench_graph csg_bench_text \
#         csg_bench_degrees csg_bench_compare
# --quick: a smoke run (0.01 s per benchmark, one repetition). Otherwise every benchmark runs
# 5 repetitions of >= 0.2 s and prints their median and standard deviation.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
[[ ${1:-} == --quick ]] && build=$root/build
quick=0
for a in "$@"; do [[ $a == --quick ]] && quick=1; done
bench=$build/bench
[[ -x $bench/csg_bench_model ]] || { echo "error: $bench/csg_bench_model not found; build the bench targets" >&2; exit 2; }

echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$root" diff --quiet 2>/dev/null || echo ' (modified)')"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //') ($(nproc) cores), load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "build: $build ($(grep -E '^CSG_NATIVE:' "$build/CMakeCache.txt" 2>/dev/null || echo 'CSG_NATIVE:unknown'))"
echo

if (( quick )); then
  args=(--benchmark_min_time=0.01)
else
  args=(--benchmark_min_time=0.2 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
fi
"$bench/csg_bench_degrees" || true
echo
for b in model nav graph text localizer; do
  "$bench/csg_bench_$b" "${args[@]}"
done
echo
# The same forward passes and products on the baseline kernels (what the portable build ran
# before the run-time dispatch; csg/model/cpu.hpp), for the ratio in the same run.
echo "baseline kernels (CSG_CPU=baseline):"
CSG_CPU=baseline "$bench/csg_bench_model" "${args[@]}" \
  --benchmark_filter='BM_Forward/both_ways/(50|1000)$|BM_DenseProducts/1000$|BM_TrainStep/50/'
echo
py=/usr/bin/python3
[[ -x $py ]] || py=python3
if (( quick )); then
  "$py" "$root/bench/pytorch_compare.py" --driver "$bench/csg_bench_compare" --sizes 10 50 --min-time 0.05
else
  "$py" "$root/bench/pytorch_compare.py" --driver "$bench/csg_bench_compare"
fi
echo
"$bench/csg_bench_compare" mem 50 "$root/data/vectors/glove-wink-100d-q8.csgv"

# End to end: csg-localize per query in batch mode (one process, 64 scenes x 6 targets), warm-up 1,
# the median and spread of 5 runs, with 1 and 2 threads (hyperfine: apt-get install hyperfine).
loc=$build/tools/csg-localize
if [[ -x $loc ]] && command -v hyperfine >/dev/null; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  for i in $(seq 1 64); do
    sed "s/\"id\": \"apartment\"/\"id\": \"apartment$i\"/" "$root/data/scenes/apartment.json" >"$tmp/apartment$i.json"
  done
  targets=(-t mug -t "the remote I left in the living room" -t towel -t book -t "a cup on the table" -t pillow)
  runs=5; (( quick )) && runs=1
  hyperfine --warmup 1 --runs "$runs" --style basic --export-markdown "$tmp/e2e.md" \
    -n "csg-localize 384 queries, 1 thread" "$loc $tmp -q --threads 1 ${targets[*]@Q}" \
    -n "csg-localize 384 queries, 2 threads" "$loc $tmp -q --threads 2 ${targets[*]@Q}" \
    -n "csg-localize start-up + 1 query" "$loc $tmp/apartment1.json -q -t mug" >/dev/null
  echo "end-to-end (per query = (batch - start-up) / 384):"
  cat "$tmp/e2e.md"
  # Start-up to the first answer on the shipped data: min and median of repeated runs.
  starts=30; (( quick )) && starts=3
  hyperfine -N --warmup 3 --runs "$starts" --style none --export-json "$tmp/start.json" \
    "$loc $root/data/scenes/apartment.json -q -t mug" >/dev/null
  "$py" - "$tmp/start.json" <<'PY'
import json, statistics, sys
t = json.load(open(sys.argv[1]))["results"][0]["times"]
print(f"csg-localize start to first answer ({len(t)} runs): min {min(t) * 1e3:.1f} ms, median {statistics.median(t) * 1e3:.1f} ms")
PY
else
  echo "end-to-end: skipped (needs $loc built and hyperfine installed)"
fi
