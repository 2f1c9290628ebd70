// The hot kernels for AArch64 Advanced SIMD (NEON: 4 floats per vector, fused multiply-add).
// Advanced SIMD is part of every AArch64 CPU, so the file needs no extra flags; elsewhere the
// variant is absent.
#include "dispatch.hpp"
#if defined(__aarch64__) && defined(__ARM_NEON)
#define CSG_KERNELS_NAME kernels_neon
#include "kernels_isa.inc"
#else
const csg::model::detail::Kernels* csg::model::detail::kernels_neon() noexcept { return nullptr; }
#endif
