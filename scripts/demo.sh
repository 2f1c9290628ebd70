#!/usr/bin/env bash
# The main job on the shipped data: installs what is missing, builds the tools, and localizes a
# target in the example apartment (data/scenes/apartment.json) with the shipped model
# (data/models/csg-tl.csgm), knowledge base and word vectors. Prints the top candidates and writes
# the localization JSON and its picture.
#   scripts/demo.sh [build-folder] [target...]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("the mug I left in the kitchen")
scripts/install-deps.sh
# New build folders use Ninja (installed above); a configured folder keeps its generator.
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSG_BUILD_TESTS=OFF -DCSG_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target csg-build csg-localize >/dev/null
mkdir -p out
"$build/tools/csg-build" data/scenes/apartment.json --graph out/apartment.graph.json --summary none
args=()
for t in "${targets[@]}"; do args+=(--target "$t"); done
"$build/tools/csg-localize" data/scenes/apartment.json "${args[@]}" --top 5 \
  -o out/apartment.localization.json --svg out/apartment.localization.svg
echo "localization written to out/apartment.localization.json, picture to out/apartment.localization.svg"
