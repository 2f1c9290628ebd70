#pragma once
/// @file model/cpu.hpp
/// Runtime choice of the instruction set of the model's float32 hot kernels (the blocked
/// matrix products, the attention softmax / aggregation of both layer kinds, the link head's
/// MLP): every variant of the architecture is compiled into every build and the best one the CPU
/// supports is chosen once per process, so a portable build runs at the speed of `-march=native`
/// builds. x86-64 has baseline (SSE2) < avx2 < avx512; AArch64 has baseline (portable scalar code)
/// < neon; other architectures have baseline only.
/// The environment variable `CSG_CPU=baseline|avx2|avx512|neon` caps the choice (tests,
/// benchmarks): a level the CPU lacks falls back to the best supported level below it, a level of
/// another architecture to baseline, and an unknown name is ignored.
/// The variants agree up to floating-point rounding (FMA contraction, vector reduction order).

#include <optional>
#include <string_view>

namespace csg::model {

enum class CpuLevel : int {
  baseline = 0,  ///< the architecture's baseline (x86-64: SSE2; elsewhere: scalar code as the compiler makes it)
  avx2 = 1,      ///< x86-64 AVX2 + FMA (8 floats per vector)
  avx512 = 2,    ///< x86-64 AVX-512 F/VL/DQ/BW (16 floats per vector)
  neon = 3,      ///< AArch64 Advanced SIMD (4 floats per vector, fused multiply-add)
};

/// "baseline", "avx2", "avx512", "neon".
const char* to_string(CpuLevel level) noexcept;
/// Inverse of to_string(); nullopt for another name.
std::optional<CpuLevel> parse_cpu_level(std::string_view s) noexcept;
/// True if this build has kernels for `level` and this CPU (and OS) can run them.
bool cpu_supports(CpuLevel level) noexcept;
/// The level in use: the best supported one, capped by CSG_CPU (read once, at the first call).
CpuLevel active_cpu_level() noexcept;
/// Switches the kernels of every later model call in the process (for tests and benchmarks
/// that compare variants; not meant to race with running forward passes). Throws
/// Error(unsupported) when cpu_supports(level) is false.
void set_cpu_level(CpuLevel level);

}  // namespace csg::model
