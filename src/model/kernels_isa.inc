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
/// The sum of the lanes, pairwise.
inline float hsum(V x) noexcept { return _mm512_reduce_add_ps(x); }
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
inline float hsum(V x) noexcept {
  __m128 v = _mm_add_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
  v = _mm_add_ps(v, _mm_movehl_ps(v, v));
  return _mm_cvtss_f32(_mm_add_ss(v, _mm_shuffle_ps(v, v, 1)));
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
inline float hsum(V x) noexcept {
  const V v = _mm_add_ps(x, _mm_movehl_ps(x, x));
  return _mm_cvtss_f32(_mm_add_ss(v, _mm_shuffle_ps(v, v, 1)));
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
inline float hsum(V x) noexcept { return vaddvq_f32(x); }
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
inline float hsum(V x) noexcept { return x; }
#endif

/// exp(max(x, -87)) per lane: a degree-7 polynomial on the reduced argument r = x - n ln 2,
/// |r| <= ln 2 / 2, times 2^n (exp(-87) ~ 1.6e-38, the smallest power kept normal).
inline V vexp_clamped(V x) noexcept {
  const V xc = vsel_lt(x, vset(-87.0f), vset(-87.0f), x);
  const V shift = vset(12582912.0f);  // 1.5 * 2^23: adding it rounds to an integer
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
  return vmul(p, vpow2_of_shifted(t));
}

/// exp(x) per lane within 2 ulp of std::exp for x >= -87, and 0 below (where std::exp is a
/// denormal or 0): the softmax's exponentials, whose arguments are <= 0.
inline V vexp(V x) noexcept { return vsel_lt(x, vset(-87.0f), vzero(), vexp_clamped(x)); }

/// ELU(x) = x for x > 0, expm1(x) otherwise, per lane, within 2 ulp of std::expm1: a Taylor
/// polynomial for -0.35 < x <= 0 (where exp(x) - 1 would cancel), else vexp_clamped(x) - 1.
inline V velu(V x) noexcept {
  const V zero = vzero();
  const V big = vsub(vexp_clamped(x), vset(1.0f));  // the result is -1 below -87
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

/// x · (y + z) over n entries (PyG's order: the key plus the edge term, then the product).
inline float dot_sum(const float* x, const float* y, const float* z, KIndex n) noexcept {
  V acc = vzero();
  KIndex i = 0;
  for (; i + VW <= n; i += VW) acc = vfma(vload(x + i), vadd(vload(y + i), vload(z + i)), acc);
  float s = hsum(acc);
  for (; i < n; ++i) s += x[i] * (y[i] + z[i]);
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
#if defined(__GNUC__)
#pragma GCC unroll 6
#endif
  for (int r = 0; r < MR; ++r) c0[r] = c1[r] = vzero();  // unrolled: not turned into a memset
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
  // Rows by constant index, so that c0 / c1 stay in registers (a loop to mr would index them at
  // run time and put them on the stack, zeroed by rep stos on every call).
  const auto put = [&](KIndex r, V lo, V hi) {
    float* yr = y + r * ldy;
    if (nc == NR) {
      if (first) {
        vstore(yr, lo);
        vstore(yr + VW, hi);
      } else {
        vstore(yr, vadd(vload(yr), lo));
        vstore(yr + VW, vadd(vload(yr + VW), hi));
      }
    } else {
      alignas(64) float t[NR];
      vstore(t, lo);
      vstore(t + VW, hi);
      for (KIndex j = 0; j < nc; ++j) yr[j] = first ? t[j] : yr[j] + t[j];
    }
  };
  static_assert(MR == 6);
  put(0, c0[0], c1[0]);
  if (mr > 1) put(1, c0[1], c1[1]);
  if (mr > 2) put(2, c0[2], c1[2]);
  if (mr > 3) put(3, c0[3], c1[3]);
  if (mr > 4) put(4, c0[4], c1[4]);
  if (mr > 5) put(5, c0[5], c1[5]);
}

/// One panel of B (kc x nc, B(k, j) = b[k*brs + j*bcs]) into wp as kc rows of NR, zero past nc.
inline void pack_panel(KIndex kc, KIndex nc, const float* b, KIndex brs, KIndex bcs, float* wp) noexcept {
  for (KIndex jj = 0; jj < NR; ++jj) {
    if (jj < nc) {
      const float* bj = b + jj * bcs;
      for (KIndex k = 0; k < kc; ++k) wp[k * NR + jj] = bj[k * brs];
    } else {
      for (KIndex k = 0; k < kc; ++k) wp[k * NR + jj] = 0.0f;
    }
  }
}

/// The row blocks of Y (+)= A * B over one packed panel (kc x NR at wp) of B's columns j0..j0+nc.
inline void panel(KIndex n, KIndex kc, const float* a, KIndex ars, KIndex acs, const float* wp, float* y, KIndex ldy,
    KIndex nc, bool first) noexcept {
  for (KIndex i0 = 0; i0 < n; i0 += MR) {
    const KIndex mr = n - i0 < MR ? n - i0 : MR;
    const float* arow[MR];
    // Rows past the end repeat the last one (their sums are not stored).
    for (int r = 0; r < MR; ++r) arow[r] = a + (i0 + (r < mr ? r : mr - 1)) * ars;
    micro(kc, arow, acs, wp, y + i0 * ldy, ldy, mr, nc, first);
  }
}

inline bool trivial(KIndex n, KIndex M, KIndex K, float* y, KIndex ldy, bool accumulate) noexcept {
  if (n <= 0 || M <= 0) return true;
  if (K > 0) return false;
  if (!accumulate)
    for (KIndex i = 0; i < n; ++i) std::memset(y + i * ldy, 0, static_cast<std::size_t>(M) * sizeof(float));
  return true;
}

void gemm(KIndex n, KIndex M, KIndex K, const float* a, KIndex ars, KIndex acs, const float* b, KIndex brs,
          KIndex bcs, float* y, KIndex ldy, bool accumulate) noexcept {
  if (trivial(n, M, K, y, ldy, accumulate)) return;
  alignas(64) float wp[KC * NR];
  for (KIndex j0 = 0; j0 < M; j0 += NR) {
    const KIndex nc = M - j0 < NR ? M - j0 : NR;
    for (KIndex k0 = 0; k0 < K; k0 += KC) {
      const KIndex kc = K - k0 < KC ? K - k0 : KC;
      if (bcs == 1 && nc == NR) {
        for (KIndex k = 0; k < kc; ++k)
          std::memcpy(wp + k * NR, b + (k0 + k) * brs + j0, NR * sizeof(float));
      } else {
        pack_panel(kc, nc, b + j0 * bcs + k0 * brs, brs, bcs, wp);
      }
      panel(n, kc, a + k0 * acs, ars, acs, wp, y + j0, ldy, nc, k0 == 0 && !accumulate);
    }
  }
}

// Panel p of a packed W (M x K, row stride ldw, B = W^T) holds rows p*NR.. of W as K x NR,
// zero past row M: the layout gemm packs into wp, for every depth at once.
void pack_nt(KIndex M, KIndex K, const float* w, KIndex ldw, float* out) noexcept {
  for (KIndex j0 = 0; j0 < M; j0 += NR)
    pack_panel(K, M - j0 < NR ? M - j0 : NR, w + j0 * ldw, 1, ldw, out + (j0 / NR) * K * NR);
}

// Rows per block of gemm_packed: B is packed whole, so the loop can take a block of A's rows
// (MC x K, read from memory once) through every panel while it is still in cache.
constexpr KIndex MC = 8 * MR;

void gemm_packed(KIndex n, KIndex M, KIndex K, const float* a, KIndex ars, KIndex acs, const float* bp,
                 KIndex panel_stride, float* y, KIndex ldy, bool accumulate) noexcept {
  if (trivial(n, M, K, y, ldy, accumulate)) return;
  for (KIndex i0 = 0; i0 < n; i0 += MC) {
    const KIndex mc = n - i0 < MC ? n - i0 : MC;
    for (KIndex j0 = 0; j0 < M; j0 += NR) {
      const KIndex nc = M - j0 < NR ? M - j0 : NR;
      const float* pj = bp + (j0 / NR) * panel_stride;
      for (KIndex k0 = 0; k0 < K; k0 += KC) {
        const KIndex kc = K - k0 < KC ? K - k0 : KC;
        panel(mc, kc, a + i0 * ars + k0 * acs, ars, acs, pj + k0 * NR, y + i0 * ldy + j0, ldy, nc,
            k0 == 0 && !accumulate);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Attention of one destination node.

/// softmax_heads for HH heads that divide the vector width: lane i of every whole vector of the
/// block is head i % HH, so the maxima and sums run per lane and are folded per head at the end.
/// The tail (fewer than VW entries) goes through a padded copy.
template <KIndex HH>
inline void softmax_lanes(float* x, KIndex deg) noexcept {
  static_assert(VW % HH == 0);
  const KIndex n = deg * HH, full = n / VW * VW, tail = n - full;
  alignas(64) float t[VW], u[VW];
  const auto fold = [&t](bool sum) {  // t[h] = the max / sum of lanes h, h + HH, ...; then spread
    for (KIndex j = HH; j < VW; j += HH)
      for (KIndex h = 0; h < HH; ++h) t[h] = sum ? t[h] + t[j + h] : (t[j + h] > t[h] ? t[j + h] : t[h]);
    if (sum)
      for (KIndex h = 0; h < HH; ++h) t[h] = 1.0f / (t[h] + 1e-16f);
    for (KIndex j = HH; j < VW; j += HH)
      for (KIndex h = 0; h < HH; ++h) t[j + h] = t[h];
  };
  V acc = vset(-INFINITY);
  for (KIndex i = 0; i < full; i += VW) acc = vmax(acc, vload(x + i));
  if (tail > 0) {
    for (KIndex i = 0; i < VW; ++i) u[i] = -INFINITY;
    std::memcpy(u, x + full, static_cast<std::size_t>(tail) * sizeof(float));
    acc = vmax(acc, vload(u));
  }
  vstore(t, acc);
  fold(false);
  const V mx = vload(t);
  acc = vzero();
  for (KIndex i = 0; i < full; i += VW) {
    const V e = vexp(vsub(vload(x + i), mx));
    vstore(x + i, e);
    acc = vadd(acc, e);
  }
  if (tail > 0) {
    vstore(u, vexp(vsub(vload(u), mx)));  // the padding's exp(-inf) is 0
    acc = vadd(acc, vload(u));
  }
  vstore(t, acc);
  fold(true);
  const V inv = vload(t);
  for (KIndex i = 0; i < full; i += VW) vstore(x + i, vmul(vload(x + i), inv));
  if (tail > 0) {
    vstore(u, vmul(vload(u), inv));
    std::memcpy(x + full, u, static_cast<std::size_t>(tail) * sizeof(float));
  }
}

/// PyG's grouped softmax (kernels.hpp softmax_group) of each of the H heads over the deg rows
/// of x (deg x H, row-major), the exponentials by vexp; whole vectors of the block at a time
/// (softmax_lanes) for 1, 2, 4, 8 or 16 heads that divide the vector width, else per head in
/// row order.
inline void softmax_heads(float* x, KIndex deg, KIndex H) noexcept {
  if (deg == 0) return;
  if constexpr (VW % 16 == 0)
    if (H == 16) return softmax_lanes<16>(x, deg);
  if constexpr (VW % 8 == 0)
    if (H == 8) return softmax_lanes<8>(x, deg);
  if constexpr (VW % 4 == 0)
    if (H == 4) return softmax_lanes<4>(x, deg);
  if constexpr (VW % 2 == 0)
    if (H == 2) return softmax_lanes<2>(x, deg);
  if constexpr (VW > 1)
    if (H == 1) return softmax_lanes<1>(x, deg);
  const KIndex n = deg * H;
  constexpr KIndex kGroup = 64;  // heads per pass, for the stack arrays
  float acc[kGroup];
  for (KIndex h0 = 0; h0 < H; h0 += kGroup) {
    const KIndex hn = H - h0 < kGroup ? H - h0 : kGroup;
    for (KIndex h = 0; h < hn; ++h) acc[h] = -INFINITY;
    for (KIndex k = 0; k < deg; ++k)
      for (KIndex h = 0; h < hn; ++h) acc[h] = x[k * H + h0 + h] > acc[h] ? x[k * H + h0 + h] : acc[h];
    for (KIndex k = 0; k < deg; ++k)
      for (KIndex h = 0; h < hn; ++h) x[k * H + h0 + h] -= acc[h];
  }
  KIndex i = 0;
  for (; i + VW <= n; i += VW) vstore(x + i, vexp(vload(x + i)));
  if (i < n) {
    alignas(64) float t[VW] = {};
    std::memcpy(t, x + i, static_cast<std::size_t>(n - i) * sizeof(float));
    vstore(t, vexp(vload(t)));
    std::memcpy(x + i, t, static_cast<std::size_t>(n - i) * sizeof(float));
  }
  for (KIndex h0 = 0; h0 < H; h0 += kGroup) {
    const KIndex hn = H - h0 < kGroup ? H - h0 : kGroup;
    for (KIndex h = 0; h < hn; ++h) acc[h] = 0.0f;
    for (KIndex k = 0; k < deg; ++k)
      for (KIndex h = 0; h < hn; ++h) acc[h] += x[k * H + h0 + h];
    for (KIndex h = 0; h < hn; ++h) acc[h] = 1.0f / (acc[h] + 1e-16f);
    for (KIndex k = 0; k < deg; ++k)
      for (KIndex h = 0; h < hn; ++h) x[k * H + h0 + h] *= acc[h];
  }
}

/// out[c] = init[c] (0 without init) + Σ_k a(k, c / C) (x_src[k][c] + y_k[c]) for c < T = H*C,
/// each sum in k order (y_k = y + k*ldy, optional; a(k, h) = alpha[k*H + h] times amask's entry
/// when given): the attention's weighted sum of neighbour rows. Blocks of 8 vectors of the
/// output stay in registers across the edges when C is a multiple of the vector width; the rest
/// is added per edge and head.
template <bool kWithY>
inline void aggregate(KIndex H, KIndex C, const float* init, const float* x, KIndex ldx, const std::int32_t* src,
    const float* y, KIndex ldy, KIndex deg, const float* alpha, const float* amask, float* out) noexcept {
  const KIndex T = H * C;
  KIndex c0 = 0;
  constexpr int NB = 8;
  if (C % VW == 0) {
    for (; c0 + NB * VW <= T; c0 += NB * VW) {
      V acc[NB];
      KIndex hv[NB];
      for (int v = 0; v < NB; ++v) {
        acc[v] = init ? vload(init + c0 + v * VW) : vzero();
        hv[v] = (c0 + v * VW) / C;
      }
      for (KIndex k = 0; k < deg; ++k) {
        const float* xk = x + static_cast<KIndex>(src[k]) * ldx + c0;
        const float* ak = alpha + k * H;
        const float* mk = amask ? amask + k * H : nullptr;
        for (int v = 0; v < NB; ++v) {
          const float a = mk ? ak[hv[v]] * mk[hv[v]] : ak[hv[v]];
          V xv = vload(xk + v * VW);
          if constexpr (kWithY) xv = vadd(xv, vload(y + k * ldy + c0 + v * VW));
          acc[v] = vfma(vset(a), xv, acc[v]);
        }
      }
      for (int v = 0; v < NB; ++v) vstore(out + c0 + v * VW, acc[v]);
    }
  }
  if (c0 == T) return;
  for (KIndex c = c0; c < T; ++c) out[c] = init ? init[c] : 0.0f;
  for (KIndex k = 0; k < deg; ++k) {
    const float* xk = x + static_cast<KIndex>(src[k]) * ldx;
    for (KIndex h = c0 / C; h < H; ++h) {
      const KIndex b = h * C > c0 ? h * C : c0, e = (h + 1) * C;
      const float a = amask ? alpha[k * H + h] * amask[k * H + h] : alpha[k * H + h];
      if constexpr (kWithY)
        axpy2(a, xk + b, y + k * ldy + b, out + b, e - b);
      else
        axpy(a, xk + b, out + b, e - b);
    }
  }
}

/// The rows E (deg x T, row stride ldE) of one node from their parts (dispatch.hpp EdgeParts),
/// added in the order table, numeric, prior.
inline void gather_edges(const EdgeParts& p, KIndex T, KIndex deg, float* E, KIndex ldE) noexcept {
  for (KIndex kk = 0; kk < deg; ++kk) {
    float* ek = E + kk * ldE;
    const float* t = p.table + static_cast<KIndex>(p.row[kk]) * T;
    const float* nu = p.numeric && p.num[kk] >= 0 ? p.numeric + static_cast<KIndex>(p.num[kk]) * T : nullptr;
    const float* pr = p.prior && p.pri[kk] >= 0 ? p.prior + static_cast<KIndex>(p.pri[kk]) * T : nullptr;
    KIndex c = 0;
    for (; c + VW <= T; c += VW) {
      V x = vload(t + c);
      if (nu) x = vadd(x, vload(nu + c));
      if (pr) x = vadd(x, vload(pr + c));
      vstore(ek + c, x);
    }
    for (; c < T; ++c) {
      float x = t[c];
      if (nu) x += nu[c];
      if (pr) x += pr[c];
      ek[c] = x;
    }
  }
}

void tc_attend(KIndex H, KIndex C, const float* q, const float* K, KIndex ldk, const float* Vv, KIndex ldv,
               const std::int32_t* src, const EdgeParts* parts, float* E, KIndex ldE, KIndex deg, float scale,
               float* alpha, const float* amask, float* m) noexcept {
  const KIndex T = H * C;
  if (parts) gather_edges(*parts, T, deg, E, ldE);
  for (KIndex kk = 0; kk < deg; ++kk) {
    const float* kj = K + static_cast<KIndex>(src[kk]) * ldk;
    const float* ek = E + kk * ldE;
    for (KIndex h = 0; h < H; ++h) alpha[kk * H + h] = dot_sum(q + h * C, kj + h * C, ek + h * C, C) * scale;
  }
  if (deg == 0) {  // no neighbour: m = 0, and alpha may be null (no row to offset into)
    std::memset(m, 0, static_cast<std::size_t>(T) * sizeof(float));
    return;
  }
  softmax_heads(alpha, deg, H);
  aggregate<true>(H, C, nullptr, Vv, ldv, src, E, ldE, deg, alpha, amask, m);
}

void gat_attend(KIndex H, KIndex C, const float* ss, const float* sd, const float* hm, KIndex ldh,
                const std::int32_t* src, KIndex deg, const float* bias, float* alpha, const float* amask, float* z,
                float* x) noexcept {
  const KIndex HC = H * C;
  for (KIndex k = 0; k < deg; ++k) {
    const float* sk = ss + static_cast<KIndex>(src[k]) * H;
    for (KIndex h = 0; h < H; ++h) {
      const float s = sk[h] + sd[h];
      alpha[k * H + h] = s > 0.0f ? s : 0.2f * s;
    }
  }
  softmax_heads(alpha, deg, H);  // alpha may be null without neighbours (deg 0: untouched)
  aggregate<false>(H, C, bias, hm, ldh, src, nullptr, 0, deg, alpha, amask, z);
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

constexpr Kernels kTable{kLevel, gemm, NR, pack_nt, gemm_packed, tc_attend, gat_attend, relu_dot, dropout_mask};

}  // namespace

const Kernels* CSG_KERNELS_NAME() noexcept { return &kTable; }

}  // namespace csg::model::detail
