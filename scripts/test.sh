#!/usr/bin/env bash
# The test command: installs what is missing, builds everything, runs every test.
#   scripts/test.sh [build-folder]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
scripts/install-deps.sh --test
# New build folders use Ninja (installed above); a configured folder keeps its generator.
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSG_BUILD_TESTS=ON -DCSG_BUILD_BENCH=ON -DCSG_BUILD_TOOLS=ON \
  -DCSG_PRECOMPILE_HEADERS=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
