// The float32 hot kernels of dispatch.hpp for the instruction set this file is compiled for.
// Included by kernels_baseline.cpp / kernels_avx2.cpp / kernels_avx512.cpp, each with its own
// compile flags and CSG_KERNELS_NAME. Everything here has internal linkage and uses raw pointers
// only (see dispatch.hpp for why).

#include <cmath>
#include <cstring>

#if defined(CSG_KERNELS_SCALAR)
// The portable variant: one float per "vector", whatever the compiler makes of it.
#elif defined(__SSE2__)
#include <immintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

#include "dispatch.hpp"

namespace csg::model::detail {
namespace {

#if defined(CSG_KERNELS_SCALAR)
#define CSG_KERNELS_VW1 1
#elif defined(__AVX512F__)
constexpr CpuLevel kLevel = CpuLevel::avx512;
constexpr int VW = 16;
using V = __m512;
inline V vzero() noexcept { return _mm512_setzero_ps(); }
inline V vset(float x) noexcept { return _mm512_set1_ps(x); }
inline V vload(const float* p) noexcept { return _mm512_loadu_ps(p); }
inline void vstore(float* p, V x) noexcept { _mm512_storeu_ps(p, x); }
inline V vadd(V a, V b) noexcept { return _mm512_add_ps(a, b); }
inline V vmax(V a, V b) noexcept { return _mm512_max_ps(a, b); }
inline V vfma(V a, V b, V c) noexcept { return _mm512_fmadd_ps(a, b, c); }  // a*b + c
inline V vmul(V a, V b) noexcept { return _mm512_mul_ps(a, b); }
inline V vsub(V a, V b) noexcept { return _mm512_sub_ps(a, b); }
/// p < q ? a : b, per lane.
inline V vsel_lt(V p, V q, V a, V b) noexcept { return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(p, q, _CMP_LT_OQ), b, a); }
/// 2^n for t = n + 1.5 * 2^23 (n an integer in [-126, 127], held in t's low mantissa bits).
inline V vpow2_of_shifted(V t) noexcept {
  return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_sub_epi32(_mm512_castps_si512(t), _mm512_set1_epi32(0x4B400000 - 127)), 23));
}
#elif defined(__AVX2__) && defined(__FMA__)
constexpr CpuLevel kLevel = CpuLevel::avx2;
constexpr int VW = 8;
using V = __m256;
inline V vzero() noexcept { return _mm256_setzero_ps(); }
inline V vset(float x) noexcept { return _mm256_set1_ps(x); }
inline V vload(const float* p) noexcept { return _mm256_loadu_ps(p); }
inline void vstore(float* p, V x) noexcept { _mm256_storeu_ps(p, x); }
inline V vadd(V a, V b) noexcept { return _mm256_add_ps(a, b); }
inline V vmax(V a, V b) noexcept { return _mm256_max_ps(a, b); }
inline V vfma(V a, V b, V c) noexcept { return _mm256_fmadd_ps(a, b, c); }
inline V vmul(V a, V b) noexcept { return _mm256_mul_ps(a, b); }
inline V vsub(V a, V b) noexcept { return _mm256_sub_ps(a, b); }
inline V vsel_lt(V p, V q, V a, V b) noexcept { return _mm256_blendv_ps(b, a, _mm256_cmp_ps(p, q, _CMP_LT_OQ)); }
inline V vpow2_of_shifted(V t) noexcept {
  return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_sub_epi32(_mm256_castps_si256(t), _mm256_set1_epi32(0x4B400000 - 127)), 23));
}
#elif defined(__SSE2__)
constexpr CpuLevel kLevel = CpuLevel::baseline;
constexpr int VW = 4;
using V = __m128;
inline V vzero() noexcept { return _mm_setzero_ps(); }
inline V vset(float x) noexcept { return _mm_set1_ps(x); }
inline V vload(const float* p) noexcept { return _mm_loadu_ps(p); }
inline void vstore(float* p, V x) noexcept { _mm_storeu_ps(p, x); }
inline V vadd(V a, V b) noexcept { return _mm_add_ps(a, b); }
inline V vmax(V a, V b) noexcept { return _mm_max_ps(a, b); }
inline V vfma(V a, V b, V c) noexcept { return _mm_add_ps(_mm_mul_ps(a, b), c); }  // no FMA in SSE2
inline V vmul(V a, V b) noexcept { return _mm_mul_ps(a, b); }
inline V vsub(V a, V b) noexcept { return _mm_sub_ps(a, b); }
inline V vsel_lt(V p, V q, V a, V b) noexcept {
  const V m = _mm_cmplt_ps(p, q);
  return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
}
inline V vpow2_of_shifted(V t) noexcept {
  return _mm_castsi128_ps(_mm_slli_epi32(_mm_sub_epi32(_mm_castps_si128(t), _mm_set1_epi32(0x4B400000 - 127)), 23));
}
#elif defined(__ARM_NEON) && defined(__aarch64__)
constexpr CpuLevel kLevel = CpuLevel::neon;
constexpr int VW = 4;
using V = float32x4_t;
inline V vzero() noexcept { return vdupq_n_f32(0.0f); }
inline V vset(float x) noexcept { return vdupq_n_f32(x); }
inline V vload(const float* p) noexcept { return vld1q_f32(p); }
inline void vstore(float* p, V x) noexcept { vst1q_f32(p, x); }
inline V vadd(V a, V b) noexcept { return vaddq_f32(a, b); }
inline V vmax(V a, V b) noexcept { return vmaxq_f32(a, b); }
inline V vfma(V a, V b, V c) noexcept { return vfmaq_f32(c, a, b); }  // c + a*b, fused
inline V vmul(V a, V b) noexcept { return vmulq_f32(a, b); }
inline V vsub(V a, V b) noexcept { return vsubq_f32(a, b); }
inline V vsel_lt(V p, V q, V a, V b) noexcept { return vbslq_f32(vcltq_f32(p, q), a, b); }
inline V vpow2_of_shifted(V t) noexcept {
  return vreinterpretq_f32_s32(vshlq_n_s32(vsubq_s32(vreinterpretq_s32_f32(t), vdupq_n_s32(0x4B400000 - 127)), 23));
}
#else
#define CSG_KERNELS_VW1 1
#endif

#if defined(CSG_KERNELS_VW1)
constexpr CpuLevel kLevel = CpuLevel::baseline;
constexpr int VW = 1;
using V = float;
inline V vzero() noexcept { return 0.0f; }
inline V vset(float x) noexcept { return x; }
inline V vload(const float* p) noexcept { return *p; }
inline void vstore(float* p, V x) noexcept { *p = x; }
inline V vadd(V a, V b) noexcept { return a + b; }
inline V vmax(V a, V b) noexcept { return a > b ? a : b; }
inline V vfma(V a, V b, V c) noexcept { return a * b + c; }
inline V vmul(V a, V b) noexcept { return a * b; }
inline V vsub(V a, V b) noexcept { return a - b; }
inline V vsel_lt(V p, V q, V a, V b) noexcept { return p < q ? a : b; }
inline V vpow2_of_shifted(V t) noexcept {
  std::int32_t bits;
  std::memcpy(&bits, &t, 4);
  bits = (bits - (0x4B400000 - 127)) * (1 << 23);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}
#endif

/// ELU(x) = x for x > 0, expm1(x) otherwise, per lane, within 2 ulp of std::expm1: a Taylor
/// polynomial for -0.35 < x <= 0 (where exp(x) - 1 would cancel), else exp(x) - 1 with exp from
/// a degree-7 polynomial on the reduced argument r = x - n ln 2, |r| <= ln 2 / 2, times 2^n.
inline V velu(V x) noexcept {
  const V zero = vzero();
  const V xc = vsel_lt(x, vset(-87.0f), vset(-87.0f), x);  // exp(-87) ~ 1.6e-38: the result is -1 below
  const V shift = vset(12582912.0f);                         // 1.5 * 2^23: adding it rounds to an integer
  const V t = vfma(xc, vset(1.44269504088896341f), shift);
  const V n = vsub(t, shift);
  V r = vfma(n, vset(-0.693145751953125f), xc);  // ln 2 in two parts: the first exact in float
  r = vfma(n, vset(-1.428606765330187045e-06f), r);
  V p = vset(1.0f / 5040.0f);
  p = vfma(p, r, vset(1.0f / 720.0f));
  p = vfma(p, r, vset(1.0f / 120.0f));
  p = vfma(p, r, vset(1.0f / 24.0f));
  p = vfma(p, r, vset(1.0f / 6.0f));
  p = vfma(p, r, vset(0.5f));
  p = vfma(p, r, vset(1.0f));
  p = vfma(p, r, vset(1.0f));
  const V big = vsub(vmul(p, vpow2_of_shifted(t)), vset(1.0f));
  V q = vset(1.0f / 40320.0f);
  q = vfma(q, x, vset(1.0f / 5040.0f));
  q = vfma(q, x, vset(1.0f / 720.0f));
  q = vfma(q, x, vset(1.0f / 120.0f));
  q = vfma(q, x, vset(1.0f / 24.0f));
  q = vfma(q, x, vset(1.0f / 6.0f));
  q = vfma(q, x, vset(0.5f));
  q = vfma(vmul(q, x), x, x);  // x + x^2 q
  const V neg = vsel_lt(x, vset(-0.35f), big, q);
  return vsel_lt(zero, x, x, neg);
}

inline float hsum(V x) noexcept {
  alignas(64) float t[VW];
  vstore(t, x);
  float s = 0.0f;
  for (int i = 0; i < VW; ++i) s += t[i];
  return s;
}

inline float dot(const float* x, const float* y, KIndex n) noexcept {
  V acc = vzero();
  KIndex i = 0;
  for (; i + VW <= n; i += VW) acc = vfma(vload(x + i), vload(y + i), acc);
  float s = hsum(acc);
  for (; i < n; ++i) s += x[i] * y[i];
  return s;
}

/// y += a * x over n entries.
inline void axpy(float a, const float* x, float* y, KIndex n) noexcept {
  const V va = vset(a);
  KIndex i = 0;
  for (; i + VW <= n; i += VW) vstore(y + i, vfma(va, vload(x + i), vload(y + i)));
  for (; i < n; ++i) y[i] += a * x[i];
}

/// y += a * (x1 + x2) over n entries.
inline void axpy2(float a, const float* x1, const float* x2, float* y, KIndex n) noexcept {
  const V va = vset(a);
  KIndex i = 0;
  for (; i + VW <= n; i += VW) vstore(y + i, vfma(va, vadd(vload(x1 + i), vload(x2 + i)), vload(y + i)));
  for (; i < n; ++i) y[i] += a * (x1[i] + x2[i]);
}

// ---------------------------------------------------------------------------------------------
// GEMM: B is packed per (column panel of NR, depth block of KC) into a stack buffer; a micro
// kernel keeps an MR x NR block of Y in registers (12 vector accumulators).

constexpr int MR = 6;
constexpr int NR = 2 * VW;
constexpr KIndex KC = 256;

void micro(KIndex kc, const float* const* arow, KIndex acs, const float* wp, float* y, KIndex ldy, KIndex mr,
           KIndex nc, bool first) noexcept {
  V c0[MR], c1[MR];
  for (int r = 0; r < MR; ++r) c0[r] = c1[r] = vzero();
  for (KIndex k = 0; k < kc; ++k) {
    const V b0 = vload(wp + k * NR), b1 = vload(wp + k * NR + VW);
    const KIndex ak = k * acs;
#if defined(__GNUC__)
#pragma GCC unroll 6
#endif
    for (int r = 0; r < MR; ++r) {
      const V ar = vset(arow[r][ak]);
      c0[r] = vfma(ar, b0, c0[r]);
      c1[r] = vfma(ar, b1, c1[r]);
    }
  }
  for (KIndex r = 0; r < mr; ++r) {
    float* yr = y + r * ldy;
    if (nc == NR) {
      if (first) {
        vstore(yr, c0[r]);
        vstore(yr + VW, c1[r]);
      } else {
        vstore(yr, vadd(vload(yr), c0[r]));
        vstore(yr + VW, vadd(vload(yr + VW), c1[r]));
      }
    } else {
      alignas(64) float t[NR];
      vstore(t, c0[r]);
      vstore(t + VW, c1[r]);
      for (KIndex j = 0; j < nc; ++j) yr[j] = first ? t[j] : yr[j] + t[j];
    }
  }
}

void gemm(KIndex n, KIndex M, KIndex K, const float* a, KIndex ars, KIndex acs, const float* b, KIndex brs,
          KIndex bcs, float* y, KIndex ldy, bool accumulate) noexcept {
  if (n <= 0 || M <= 0) return;
  if (K <= 0) {
    if (!accumulate)
      for (KIndex i = 0; i < n; ++i) std::memset(y + i * ldy, 0, static_cast<std::size_t>(M) * sizeof(float));
    return;
  }
  alignas(64) float wp[KC * NR];
  for (KIndex j0 = 0; j0 < M; j0 += NR) {
    const KIndex nc = M - j0 < NR ? M - j0 : NR;
    for (KIndex k0 = 0; k0 < K; k0 += KC) {
      const KIndex kc = K - k0 < KC ? K - k0 : KC;
      if (bcs == 1 && nc == NR) {
        for (KIndex k = 0; k < kc; ++k)
          std::memcpy(wp + k * NR, b + (k0 + k) * brs + j0, NR * sizeof(float));
      } else {
        for (KIndex jj = 0; jj < NR; ++jj) {
          if (jj < nc) {
            const float* bj = b + (j0 + jj) * bcs + k0 * brs;
            for (KIndex k = 0; k < kc; ++k) wp[k * NR + jj] = bj[k * brs];
          } else {
            for (KIndex k = 0; k < kc; ++k) wp[k * NR + jj] = 0.0f;
          }
        }
      }
      const bool first = k0 == 0 && !accumulate;
      for (KIndex i0 = 0; i0 < n; i0 += MR) {
        const KIndex mr = n - i0 < MR ? n - i0 : MR;
        const float* arow[MR];
        // Rows past the end repeat the last one (their sums are not stored).
        for (int r = 0; r < MR; ++r) arow[r] = a + (i0 + (r < mr ? r : mr - 1)) * ars + k0 * acs;
        micro(kc, arow, acs, wp, y + i0 * ldy + j0, ldy, mr, nc, first);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Attention of one destination node.

/// PyG's grouped softmax (kernels.hpp softmax_group) over x[0], x[stride], ... (n entries).
inline void softmax_strided(float* x, KIndex n, KIndex stride) noexcept {
  if (n == 0) return;
  float mx = -INFINITY;
  for (KIndex k = 0; k < n; ++k) mx = x[k * stride] > mx ? x[k * stride] : mx;
  float sum = 0.0f;
  for (KIndex k = 0; k < n; ++k) {
    x[k * stride] = std::exp(x[k * stride] - mx);
    sum += x[k * stride];
  }
  const float inv = 1.0f / (sum + 1e-16f);
  for (KIndex k = 0; k < n; ++k) x[k * stride] *= inv;
}

void tc_attend(KIndex H, KIndex C, const float* q, const float* K, KIndex ldk, const float* Vv, KIndex ldv,
               const std::int32_t* src, const float* E, KIndex ldE, KIndex deg, float scale, float* alpha,
               const float* amask, float* m) noexcept {
  const KIndex T = H * C;
  for (KIndex kk = 0; kk < deg; ++kk) {
    const float* kj = K + static_cast<KIndex>(src[kk]) * ldk;
    const float* ek = E + kk * ldE;
    for (KIndex h = 0; h < H; ++h)
      alpha[kk * H + h] = (dot(q + h * C, kj + h * C, C) + dot(q + h * C, ek + h * C, C)) * scale;
  }
  std::memset(m, 0, static_cast<std::size_t>(T) * sizeof(float));
  if (deg == 0) return;  // no neighbour: m = 0, and alpha may be null (no row to offset into)
  for (KIndex h = 0; h < H; ++h) softmax_strided(alpha + h, deg, H);
  for (KIndex kk = 0; kk < deg; ++kk) {
    const float* vj = Vv + static_cast<KIndex>(src[kk]) * ldv;
    const float* ek = E + kk * ldE;
    for (KIndex h = 0; h < H; ++h) {
      const float a = amask ? alpha[kk * H + h] * amask[kk * H + h] : alpha[kk * H + h];
      axpy2(a, vj + h * C, ek + h * C, m + h * C, C);
    }
  }
}

void gat_attend(KIndex H, KIndex C, const float* ss, const float* sd, const float* hm, KIndex ldh,
                const std::int32_t* src, KIndex deg, const float* bias, float* alpha, const float* amask, float* z,
                float* x) noexcept {
  const KIndex HC = H * C;
  for (KIndex h = 0; h < H; ++h) {
    for (KIndex k = 0; k < deg; ++k) {
      const float s = ss[static_cast<KIndex>(src[k]) * H + h] + sd[h];
      alpha[k * H + h] = s > 0.0f ? s : 0.2f * s;
    }
    if (deg > 0) softmax_strided(alpha + h, deg, H);  // alpha may be null without neighbours
  }
  std::memcpy(z, bias, static_cast<std::size_t>(HC) * sizeof(float));
  for (KIndex k = 0; k < deg; ++k) {
    const float* hj = hm + static_cast<KIndex>(src[k]) * ldh;
    for (KIndex h = 0; h < H; ++h) {
      const float a = amask ? alpha[k * H + h] * amask[k * H + h] : alpha[k * H + h];
      axpy(a, hj + h * C, z + h * C, C);
    }
  }
  KIndex c = 0;
  for (; c + VW <= HC; c += VW) vstore(x + c, velu(vload(z + c)));
  for (; c < HC; ++c) x[c] = z[c] > 0.0f ? z[c] : std::expm1(z[c]);
}

void relu_dot(KIndex n, KIndex M, const float* hz, KIndex ldh, const float* w, float b, float* out) noexcept {
  const V zero = vzero();
  for (KIndex i = 0; i < n; ++i) {
    const float* r = hz + i * ldh;
    V acc = vzero();
    KIndex c = 0;
    for (; c + VW <= M; c += VW) acc = vfma(vmax(vload(r + c), zero), vload(w + c), acc);
    float s = hsum(acc);
    for (; c < M; ++c) s += (r[c] > 0.0f ? r[c] : 0.0f) * w[c];
    out[i] = s + b;
  }
}

// Written as a plain loop so that each variant's compile flags vectorise it (64-bit multiplies
// are single instructions with AVX-512DQ); u < p is tested in float, as the scalar reference does.
void dropout_mask(KIndex count, std::uint64_t base, float p, float keep, float* out) noexcept {
  for (KIndex i = 0; i < count; ++i) {
    std::uint64_t x = base + static_cast<std::uint64_t>(i) + 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    const float u = static_cast<float>(static_cast<std::int32_t>(x >> 40)) * 0x1.0p-24f;
    out[i] = u < p ? 0.0f : keep;
  }
}

constexpr Kernels kTable{kLevel, gemm, tc_attend, gat_attend, relu_dot, dropout_mask};

}  // namespace

const Kernels* CSG_KERNELS_NAME() noexcept { return &kTable; }

}  // namespace csg::model::detail
