#!/usr/bin/env bash
# ThreadSanitizer run of the multi-threaded paths only: the tools' worker pool
# (csg-build --threads over a folder of good and bad inputs), concurrent model forward passes and
# the threaded trainer, batch localization and batch search. Fails on any data race or other TSan report.
#   scripts/tsan.sh [build-folder]        (default build-tsan)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-tsan}"
start=$(date +%s)
# clang-14 -g1: compiles the instrumented library about 1.5-2x faster than GCC 12 with -g, and the
# reports still carry file:line stack traces.
scripts/install-deps.sh --fuzz
# New build folders use Ninja (installed above); a configured folder keeps its generator.
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
# The tools' and tests' own code at -O0 (CSG_AUX_OPTIMIZATION): the threads run library code (-O1).
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" \
  -DCSG_AUX_OPTIMIZATION=-O0 -DCSG_SANITIZE=thread -DCSG_BUILD_BENCH=OFF -DCSG_INSTALL=OFF -DCSG_PRECOMPILE_HEADERS=ON >/dev/null
targets=(csg-build csg-localize csg-search csg_test_model)
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
echo "tsan: built in $(( $(date +%s) - start )) s"

# exitcode=66: a TSan report is told apart from the tools' own exit codes (0-10).
export TSAN_OPTIONS="halt_on_error=1:exitcode=66:second_deadlock_stack=1"
ctest --test-dir "$build" --output-on-failure -R 'ConcurrentForward|Trainer\.SameSeed|Trainer\.LearnsALearnableTask'

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
threaded() {  # expected exit code, then csg-build arguments
  local want="$1"; shift
  local rc=0
  "$build/tools/csg-build" --threads 4 --summary none "$@" >/dev/null 2>"$tmp/err" || rc=$?
  if grep -q "ThreadSanitizer" "$tmp/err" || [[ $rc -ne $want ]]; then
    cat "$tmp/err" >&2
    echo "tsan: csg-build --threads 4 $* exited $rc (expected $want)" >&2
    exit 1
  fi
  echo "tsan: csg-build --threads 4 $(basename "${@: -1}"): exit $rc as expected"
}
# Good scenes written by four workers at once (atomic outputs into one folder).
mkdir -p "$tmp/in" "$tmp/out"
for i in 1 2 3 4 5 6 7 8; do
  sed "s/\"id\": \"apartment\"/\"id\": \"apartment$i\"/" data/scenes/apartment.json >"$tmp/in/apartment$i.json"
done
threaded 0 "$tmp/in" -o "$tmp/out" --graph "$tmp/out"
# Bad inputs: errors raised on several workers at once and gathered into one report.
threaded 1 --format csg-scene tests/data/bad/scene/negative-size.json tests/data/bad/scene/missing-parent.json \
  tests/data/bad/scene/duplicate-object-id.json "$tmp/in"
# The iTHOR rooms, when the public data is present: one SceneLoader per worker.
data="${CSG_DATA_DIR:-../shared/data}"
if [[ -d "$data/ithor/rooms" ]]; then threaded 0 --format ithor "$data/ithor/rooms"; fi
# Batch localization and batch search: one shared scorer (model, knowledge, vectors) read by two workers.
rc=0
"$build/tools/csg-localize" "$tmp/in" -t mug -t "the remote I left in the living room" --threads 2 -q \
  >"$tmp/loc.jsonl" 2>"$tmp/err" || rc=$?
if grep -q "ThreadSanitizer" "$tmp/err" || [[ $rc -ne 0 ]]; then cat "$tmp/err" >&2; echo "tsan: csg-localize failed ($rc)" >&2; exit 1; fi
echo "tsan: csg-localize --threads 2 on 8 scenes x 2 targets: ok"
rc=0
"$build/tools/csg-search" "$tmp/in/apartment1.json" "$tmp/in/apartment2.json" --model data/models/csg-tl.csgm \
  --model-nocs data/models/csg-tl-nocs.csgm --stat-prior data/models/cooccurrence.json --episodes-per-scene 2 \
  --threads 2 --quiet >/dev/null 2>"$tmp/err" || rc=$?
if grep -q "ThreadSanitizer" "$tmp/err" || [[ $rc -ne 0 ]]; then cat "$tmp/err" >&2; echo "tsan: csg-search failed ($rc)" >&2; exit 1; fi
echo "tsan: csg-search --threads 2 (5 policies, 4 episodes): ok"
echo "tsan: done in $(( $(date +%s) - start )) s"
