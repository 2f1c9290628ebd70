#!/usr/bin/env bash
# The main job on the shipped data: installs what is missing, builds the tools, and builds the
# commonsense scene graph of the example apartment (data/scenes/apartment.json).
#   scripts/demo.sh [build-folder]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
scripts/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSG_BUILD_TESTS=OFF -DCSG_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target csg-build >/dev/null
mkdir -p out
"$build/tools/csg-build" data/scenes/apartment.json --graph out/apartment.graph.json
echo "graph written to out/apartment.graph.json"
