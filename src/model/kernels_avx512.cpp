// The hot kernels for AVX-512; src/CMakeLists.txt adds -mavx512f -mavx512vl -mavx512dq
// -mavx512bw -mavx2 -mfma to this file on x86-64. Without those flags the variant is absent.
#include "dispatch.hpp"
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 reports false -Wmaybe-uninitialized inside its AVX-512 intrinsic headers (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#if defined(__AVX512F__)
#define CSG_KERNELS_NAME kernels_avx512
#include "kernels_isa.inc"
#else
const csg::model::detail::Kernels* csg::model::detail::kernels_avx512() noexcept { return nullptr; }
#endif
