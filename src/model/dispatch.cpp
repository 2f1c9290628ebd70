#include "dispatch.hpp"

#include <atomic>
#include <cstdlib>

#include "csg/error.hpp"

namespace csg::model {

const char* to_string(CpuLevel level) noexcept {
  switch (level) {
    case CpuLevel::avx2: return "avx2";
    case CpuLevel::avx512: return "avx512";
    case CpuLevel::neon: return "neon";
    case CpuLevel::baseline: break;
  }
  return "baseline";
}

std::optional<CpuLevel> parse_cpu_level(std::string_view s) noexcept {
  if (s == "baseline") return CpuLevel::baseline;
  if (s == "avx2") return CpuLevel::avx2;
  if (s == "avx512") return CpuLevel::avx512;
  if (s == "neon") return CpuLevel::neon;
  return std::nullopt;
}

namespace {

bool cpu_has(CpuLevel level) noexcept {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  switch (level) {
    case CpuLevel::baseline: return true;
    // libgcc's probe also checks that the OS saves the wider registers (XCR0).
    case CpuLevel::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case CpuLevel::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case CpuLevel::neon: return false;
  }
  return false;
#elif defined(__aarch64__)
  // Advanced SIMD is mandatory in AArch64 (and the Linux / Apple ABIs): no probe needed.
  return level == CpuLevel::baseline || level == CpuLevel::neon;
#else
  return level == CpuLevel::baseline;
#endif
}

const detail::Kernels* compiled(CpuLevel level) noexcept {
  switch (level) {
    case CpuLevel::baseline: return detail::kernels_baseline();
    case CpuLevel::avx2: return detail::kernels_avx2();
    case CpuLevel::avx512: return detail::kernels_avx512();
    case CpuLevel::neon: return detail::kernels_neon();
  }
  return nullptr;
}

// Each architecture's levels, lowest first: a cap picks the best supported one at or below it.
#if defined(__aarch64__)
constexpr CpuLevel kLadder[] = {CpuLevel::baseline, CpuLevel::neon};
#else
constexpr CpuLevel kLadder[] = {CpuLevel::baseline, CpuLevel::avx2, CpuLevel::avx512};
#endif
constexpr int kRungs = static_cast<int>(sizeof kLadder / sizeof kLadder[0]);

const detail::Kernels* initial() noexcept {
  int cap = kRungs - 1;
  if (const char* env = std::getenv("CSG_CPU"))
    if (auto l = parse_cpu_level(env)) {
      cap = 0;  // a level of another architecture: baseline
      for (int i = 0; i < kRungs; ++i)
        if (kLadder[i] == *l) cap = i;
    }
  for (int i = cap; i > 0; --i)
    if (const auto* k = detail::kernels_for(kLadder[i])) return k;
  return detail::kernels_baseline();
}

std::atomic<const detail::Kernels*>& active() noexcept {
  static std::atomic<const detail::Kernels*> a{initial()};
  return a;
}

}  // namespace

bool cpu_supports(CpuLevel level) noexcept { return detail::kernels_for(level) != nullptr; }

CpuLevel active_cpu_level() noexcept { return detail::kernels().level; }

void set_cpu_level(CpuLevel level) {
  const auto* k = detail::kernels_for(level);
  if (!k)
    throw Error(ErrorCode::unsupported, "CSG_CPU", to_string(level),
        "this build or this CPU has no kernels for that instruction set");
  active().store(k, std::memory_order_relaxed);
}

namespace detail {

const Kernels* kernels_for(CpuLevel level) noexcept {
  const Kernels* k = compiled(level);
  return k && cpu_has(level) ? k : nullptr;
}

const Kernels& kernels() noexcept { return *active().load(std::memory_order_relaxed); }

}  // namespace detail
}  // namespace csg::model
