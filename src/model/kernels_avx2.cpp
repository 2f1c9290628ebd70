// The hot kernels for AVX2 + FMA; src/CMakeLists.txt adds -mavx2 -mfma to this file on x86-64.
// Without those flags (another architecture or compiler) the variant is absent.
#include "dispatch.hpp"
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 reports false -Wmaybe-uninitialized inside its AVX-512 intrinsic headers (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#if defined(__AVX2__) && defined(__FMA__) && !defined(__AVX512F__)
#define CSG_KERNELS_NAME kernels_avx2
#include "kernels_isa.inc"
#else
const csg::model::detail::Kernels* csg::model::detail::kernels_avx2() noexcept { return nullptr; }
#endif
