#!/usr/bin/env bash
# Installs what libcsg needs from Debian's packages, and only what is missing (idempotent).
#   scripts/install-deps.sh            # build + run
#   scripts/install-deps.sh --test     # also what the tests need (PyTorch reference, sanitizers, fuzzing)
#   scripts/install-deps.sh --fuzz     # build + run, and clang-14 with libFuzzer (scripts/fuzz.sh)
#   scripts/install-deps.sh --arm      # the AArch64 cross toolchain, qemu-user and arm64 libraries (scripts/test-arm.sh)
set -euo pipefail

# wordnet-base: the WordNet 3.0 database files (/usr/share/wordnet), read by libcsg's own reader to
# resolve names the knowledge base lacks; optional at run time (docs/knowledge-format.md, "Resolution").
# pybind11-dev + python3-dev + python3-numpy: the Python module csg (docs/python.md).
# ninja-build: the scripts' default CMake generator for new build folders (CMAKE_GENERATOR): it
# schedules the two cores better than make (CI's sanitizer build 349 -> 290 s).
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
          libsimdjson-dev zlib1g-dev libcurl4-openssl-dev libgtest-dev libgmock-dev libbenchmark-dev libcpp-httplib-dev wordnet-base
          pybind11-dev python3-dev python3-numpy)
if [[ "${1:-}" == "--test" ]]; then
  # python3-torch: the independent PyTorch reference of the model; clang-14 + libclang-rt-14-dev:
  # libFuzzer harnesses and sanitizer runtimes; python3-pytest + python3-distributed: the Python
  # module's tests and its Dask scale-out test; clang-format-14: the format check (scripts/format.sh).
  packages+=(python3 python3-numpy python3-torch python3-pytest python3-distributed clang-14 libclang-rt-14-dev
             clang-format-14)
fi
if [[ "${1:-}" == "--fuzz" ]]; then
  # scripts/fuzz.sh: clang-14 and its libFuzzer / sanitizer runtimes.
  packages+=(clang-14 libclang-rt-14-dev)
fi

if [[ "${1:-}" == "--arm" ]]; then
  # scripts/test-arm.sh: Debian's cross compiler, qemu-user to run its output, and the arm64 builds
  # of the compiled libraries the library and its tests link (Debian multiarch; simdjson has no
# arm64 multiarch package, so that build reads JSON with nlohmann's lexer alone).
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "install-deps: adding the arm64 architecture to dpkg (multiarch)" >&2
    if [[ $(id -u) -ne 0 ]]; then sudo dpkg --add-architecture arm64; else dpkg --add-architecture arm64; fi
  fi
  packages+=(g++-aarch64-linux-gnu qemu-user zlib1g-dev:arm64 libgtest-dev:arm64)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
