#!/usr/bin/env bash
# The model's kernels on 64-bit ARM: cross-builds libcsg for AArch64 (Debian's cross g++,
# cmake/toolchains/aarch64-linux-gnu.cmake) and runs the model tests under qemu-user: the NEON
# kernels against the portable scalar ones and brute-force loops, the forward passes under both,
# the shipped weights' stored test cases. Installs what it needs (scripts/install-deps.sh --arm).
#   scripts/test-arm.sh [build-folder]        (default build-arm)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-arm}"
scripts/install-deps.sh --arm
# New build folders use Ninja; a configured folder keeps its generator.
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DCSG_BUILD_TESTS=ON -DCSG_BUILD_TOOLS=OFF -DCSG_BUILD_BENCH=OFF -DCSG_BUILD_PYTHON=OFF -DCSG_WITH_LLM=OFF -DCSG_WITH_SIMDJSON=OFF \
  -DCSG_INSTALL=OFF -DCSG_PRECOMPILE_HEADERS=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target csg_test_model csg_model_parity_driver
ctest --test-dir "$build" -L '^model$' --output-on-failure -j "$(nproc)"
