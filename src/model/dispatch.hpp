#pragma once
// Internal to the model component: the float32 hot kernels, compiled once per instruction set
// (kernels_isa.inc, included by kernels_baseline.cpp / kernels_avx2.cpp / kernels_avx512.cpp /
// kernels_neon.cpp with their own compile flags) and chosen once per process (dispatch.cpp; CSG_CPU overrides).
// The kernel files use raw pointers only, no Eigen or std templates: an inline template
// instantiated under -mavx512f in one file and under the baseline flags in another would be one
// symbol to the linker, which keeps either copy (and a baseline caller could get AVX-512 code).

#include <cstdint>

#include "csg/model/cpu.hpp"

namespace csg::model::detail {

using KIndex = long;

/// Where the TransformerConv edge rows of one destination node come from (transformer_conv.hpp):
/// E_kk = table[row[kk]] + numeric[num[kk]] (when num[kk] >= 0) + prior[pri[kk]] (when
/// pri[kk] >= 0), each row T wide; numeric and prior may be null (the model has no such part).
struct EdgeParts {
  const float* table = nullptr;
  const std::int32_t* row = nullptr;
  const float* numeric = nullptr;
  const std::int32_t* num = nullptr;
  const float* prior = nullptr;
  const std::int32_t* pri = nullptr;
};

struct Kernels {
  CpuLevel level;
  /// Y (n x M, row stride ldy) (+)= A (n x K) * B (K x M) with A(i, k) = a[i*ars + k*acs] and
  /// B(k, j) = b[k*brs + j*bcs]; every output element sums its k in the same order in every
  /// variant (blocks of 256, sequential inside), so the variants differ by FMA rounding only.
  void (*gemm)(KIndex n, KIndex M, KIndex K, const float* a, KIndex ars, KIndex acs, const float* b, KIndex brs,
      KIndex bcs, float* y, KIndex ldy, bool accumulate) noexcept;
  /// Columns per packed panel of gemm_packed's B (twice the vector width).
  KIndex pack_width;
  /// Packs W (M x K, row stride ldw) as B = W^T for gemm_packed into `out`, which holds
  /// ceil(M / pack_width) panels of K x pack_width floats (rows of W past M are zeros): the
  /// layout gemm copies B into for each block, done once for weights that do not change.
  void (*pack_nt)(KIndex M, KIndex K, const float* w, KIndex ldw, float* out) noexcept;
  /// gemm with B packed by pack_nt: panel p of the M output columns starts at bp + p *
  /// panel_stride (K x pack_width, row k at k * pack_width), so that a packed W serves every
  /// column range W[:, c0 : c0 + K] as bp = packed + c0 * pack_width, panel_stride = W's
  /// columns * pack_width. Sums in gemm's order: the same bits as gemm on the unpacked B.
  void (*gemm_packed)(KIndex n, KIndex M, KIndex K, const float* a, KIndex ars, KIndex acs, const float* bp,
      KIndex panel_stride, float* y, KIndex ldy, bool accumulate) noexcept;
  /// One TransformerConv destination node (transformer_conv.hpp): for its `deg` incoming edges
  /// kk with sources src[kk] and edge projections E (deg x T, row stride ldE), scores
  /// α(kk, h) = (q_h · (K_src,h + E_kk,h)) * scale, the grouped softmax per head into alpha
  /// (deg x H, row stride H) and m = Σ α (· amask) (V_src + E_kk) (T = H*C). With `parts`, the
  /// kernel first writes the rows E from them (the gather happens where the rows are used, while
  /// they are in cache); without, E is only read.
  void (*tc_attend)(KIndex H, KIndex C, const float* q, const float* K, KIndex ldk, const float* V, KIndex ldv,
      const std::int32_t* src, const EdgeParts* parts, float* E, KIndex ldE, KIndex deg, float scale, float* alpha,
      const float* amask, float* m) noexcept;
  /// One GATConv destination node (gat.hpp): α(k, h) = softmax_k(LeakyReLU(ss[src_k, h] + sd_h)),
  /// z = bias + Σ α (· amask) h_src, x = ELU(z).
  void (*gat_attend)(KIndex H, KIndex C, const float* ss, const float* sd, const float* h, KIndex ldh,
      const std::int32_t* src, KIndex deg, const float* bias, float* alpha, const float* amask, float* z,
      float* x) noexcept;
  /// out_i = Σ_c max(hz_ic, 0) w_c + b for n rows of width M (row stride ldh): the head's MLP.
  void (*relu_dot)(KIndex n, KIndex M, const float* hz, KIndex ldh, const float* w, float b, float* out) noexcept;
  /// out_i = 0 where (splitmix64(base + i) >> 40) · 2^-24 < p, else keep, for i < count: the
  /// dropout masks (kernels.hpp draw_mask). Integer arithmetic: the same bits in every variant.
  void (*dropout_mask)(KIndex count, std::uint64_t base, float p, float keep, float* out) noexcept;
};

/// The variants compiled into this build for this architecture (null: not compiled).
const Kernels* kernels_baseline() noexcept;
const Kernels* kernels_avx2() noexcept;
const Kernels* kernels_avx512() noexcept;
const Kernels* kernels_neon() noexcept;

/// The kernels of `level`, or null when they are not compiled in or the CPU lacks them.
const Kernels* kernels_for(CpuLevel level) noexcept;
/// The active kernels (active_cpu_level()).
const Kernels& kernels() noexcept;

}  // namespace csg::model::detail
