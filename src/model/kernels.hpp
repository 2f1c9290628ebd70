#pragma once
// Internal to the model component: buffers, the blocked product, activations, the one grouped
// softmax (forward and backward) and the dropout masks shared by every layer.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "dispatch.hpp"

namespace csg::model::detail {

using Index = Eigen::Index;
template <typename S>
using RowMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename S>
using MatMap = Eigen::Map<RowMat<S>>;
template <typename S>
using CMatMap = Eigen::Map<const RowMat<S>>;

/// A buffer that only grows, so that reuse at the same or a smaller size never allocates.
template <typename S>
struct Buf {
  std::vector<S> v;
  MatMap<S> mat(Index rows, Index cols) {
    const auto n = static_cast<std::size_t>(rows * cols);
    if (v.size() < n) v.resize(n);
    return MatMap<S>(v.data(), rows, cols);
  }
  MatMap<S> zeros(Index rows, Index cols) {
    auto m = mat(rows, cols);
    m.setZero();
    return m;
  }
  /// A view of what mat(rows, cols) last returned; the buffer must already be that large.
  MatMap<S> view(Index rows, Index cols) const noexcept { return MatMap<S>(const_cast<S*>(v.data()), rows, cols); }
};

/// Row pointer and strides of a float Eigen expression with direct access, for the dispatched
/// kernels; false when the expression must be evaluated by Eigen (a cast, a column-major matrix
/// with an inner stride, double precision).
template <typename E>
bool strides_of(const E& e, const float*& p, Index& rs, Index& cs) noexcept {
  using T = std::decay_t<E>;
  if constexpr (std::is_same_v<typename T::Scalar, float> && (int(T::Flags) & Eigen::DirectAccessBit) != 0) {
    p = e.data();
    if constexpr ((int(T::Flags) & Eigen::RowMajorBit) != 0) {
      rs = e.outerStride();
      cs = e.innerStride();
    } else {
      rs = e.innerStride();
      cs = e.outerStride();
    }
    return true;
  } else {
    (void)e, (void)p, (void)rs, (void)cs;
    return false;
  }
}

/// Y (n x M, row-major, rows contiguous) (+)= A * B through the dispatched float kernel when all
/// three allow direct access; false otherwise (the caller falls back to Eigen).
template <typename Y, typename A, typename B>
bool gemm_dispatch(Y& y, const A& a, const B& b, bool accumulate) noexcept {
  using TY = std::decay_t<Y>;
  if constexpr (std::is_same_v<typename TY::Scalar, float> && (int(TY::Flags) & Eigen::RowMajorBit) != 0 &&
                (int(TY::Flags) & Eigen::DirectAccessBit) != 0) {
    const float *pa = nullptr, *pb = nullptr;
    Index ars = 0, acs = 0, brs = 0, bcs = 0;
    if (y.innerStride() != 1 || !strides_of(a, pa, ars, acs) || !strides_of(b, pb, brs, bcs)) return false;
    kernels().gemm(y.rows(), y.cols(), a.cols(), pa, ars, acs, pb, brs, bcs, y.data(), y.outerStride(), accumulate);
    return true;
  } else {
    (void)y, (void)a, (void)b, (void)accumulate;
    return false;
  }
}

/// A float model's [out, in] weight tensors packed once by Kernels::pack_nt (BasicModel::
/// packed_weights()): each entry is one tensor of the flat parameter vector.
struct PackedWeights {
  struct Entry {
    const float* w = nullptr;  ///< the tensor in the parameter vector (rows x cols, row-major)
    Index rows = 0, cols = 0;
    std::size_t at = 0;  ///< its first panel in `data`
  };
  const Kernels* kernels = nullptr;  ///< the variant whose layout `data` has
  std::vector<Entry> entries;
  std::vector<float> data;

  /// The packed form of the view W (rows x cols, row stride ld, at p) as gemm_packed's B = W^T:
  /// true, with its first panel and panel stride, when W is a column range of a packed tensor
  /// starting at a panel's first row and the active kernels are the ones it was packed for.
  bool find(const float* p, Index rows, Index cols, Index ld, const float*& bp, KIndex& panel_stride) const noexcept;
};

/// Packs `tensors` (each row-major, rows x cols, row stride cols; `at` is filled in) with the
/// active kernels.
std::unique_ptr<PackedWeights> pack_weights(std::vector<PackedWeights::Entry> tensors);

/// Y (+)= X * W^T for row-major X (n x K) and W (M x K): the layers' projections with PyTorch's
/// [out, in] weights. Float goes to the dispatched kernel, with W's packed copy from `packed`
/// when it has one; double (gradient checks) and expressions without direct access go to Eigen,
/// in blocks small enough that its GEMM keeps its packing buffers on the stack
/// (EIGEN_STACK_ALLOCATION_LIMIT, 128 KiB), so that the hot path does not allocate.
template <typename Y, typename X, typename W>
void gemm_nt(Y&& y, const X& x, const W& w, bool accumulate, const PackedWeights* packed = nullptr) noexcept {
  using TY = std::decay_t<Y>;
  if constexpr (std::is_same_v<typename TY::Scalar, float> && (int(TY::Flags) & Eigen::RowMajorBit) != 0 &&
                (int(TY::Flags) & Eigen::DirectAccessBit) != 0) {
    const float *pa = nullptr, *pw = nullptr, *bp = nullptr;
    Index ars = 0, acs = 0, wrs = 0, wcs = 0;
    KIndex ps = 0;
    if (packed && y.innerStride() == 1 && strides_of(x, pa, ars, acs) && strides_of(w, pw, wrs, wcs) && wcs == 1 &&
        packed->find(pw, w.rows(), w.cols(), wrs, bp, ps)) {
      packed->kernels->gemm_packed(
          y.rows(), y.cols(), x.cols(), pa, ars, acs, bp, ps, y.data(), y.outerStride(), accumulate);
      return;
    }
  }
  if (gemm_dispatch(y, x, w.transpose(), accumulate)) return;
  constexpr Index kRows = 96, kDepth = 128, kCols = 128;
  const Index n = x.rows(), K = x.cols(), M = w.rows();
  if (!accumulate) y.setZero();
  for (Index r = 0; r < n; r += kRows) {
    const Index nr = std::min(kRows, n - r);
    for (Index c = 0; c < M; c += kCols) {
      const Index nc = std::min(kCols, M - c);
      for (Index k = 0; k < K; k += kDepth) {
        const Index nk = std::min(kDepth, K - k);
        y.block(r, c, nr, nc).noalias() += x.block(r, k, nr, nk) * w.block(c, k, nc, nk).transpose();
      }
    }
  }
}

/// Y (+)= A * B for any of the operand layouts above (the backward pass's A^T B and A B): the
/// dispatched kernel for float, Eigen's product otherwise.
template <typename Y, typename A, typename B>
void gemm(Y&& y, const A& a, const B& b, bool accumulate) noexcept {
  if (gemm_dispatch(y, a, b, accumulate)) return;
  if (accumulate)
    y.noalias() += a * b;
  else
    y.noalias() = a * b;
}

template <typename S>
inline S leaky(S x) noexcept {
  return x > S(0) ? x : S(0.2) * x;
}
template <typename S>
inline S leaky_slope(S x) noexcept {
  return x > S(0) ? S(1) : S(0.2);
}
template <typename S>
inline S elu(S x) noexcept {
  return x > S(0) ? x : std::expm1(x);
}
/// ELU'(z) from z and y = ELU(z): 1 for z > 0, else y + 1.
template <typename S>
inline S elu_slope(S z, S y) noexcept {
  return z > S(0) ? S(1) : y + S(1);
}
template <typename S>
inline S sigmoid(S x) noexcept {
  return S(1) / (S(1) + std::exp(-x));
}
template <typename S>
inline S softplus(S x) noexcept {
  return x > S(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

/// The grouped softmax of PyG (torch_geometric.utils.softmax) over the entries b..e-1 of column
/// h of `a`, in place:
///   α_k = exp(s_k − max_j s_j) / (Σ_j exp(s_j − max_j s_j) + 1e-16).
/// An empty group (a node without incoming edges) stays empty: it aggregates 0.
template <typename M>
void softmax_group(M& a, Index b, Index e, Index h) noexcept {
  using S = typename std::decay_t<M>::Scalar;
  if (b == e) return;
  S mx = -std::numeric_limits<S>::infinity();
  for (Index k = b; k < e; ++k) mx = std::max(mx, a(k, h));
  S sum = 0;
  for (Index k = b; k < e; ++k) {
    a(k, h) = std::exp(a(k, h) - mx);
    sum += a(k, h);
  }
  const S inv = S(1) / (sum + S(1e-16));
  for (Index k = b; k < e; ++k) a(k, h) *= inv;
}

/// Backward of softmax_group: given α (column h of `alpha`) and dL/dα (column h of `dalpha`),
/// writes dL/ds into `dalpha` in place: dL/ds_k = α_k (dL/dα_k − Σ_j α_j dL/dα_j). The 1e-16 of
/// the forward pass is below float resolution and ignored here.
template <typename A, typename D>
void softmax_group_backward(const A& alpha, D& dalpha, Index b, Index e, Index h) noexcept {
  using S = typename std::decay_t<D>::Scalar;
  S dot = 0;
  for (Index k = b; k < e; ++k) dot += alpha(k, h) * dalpha(k, h);
  for (Index k = b; k < e; ++k) dalpha(k, h) = alpha(k, h) * (dalpha(k, h) - dot);
}

inline std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Dropout mask of `count` entries (0 or 1/(1-p)) for stream `stream`: entry i depends only on
/// (seed, stream, i), so the masks of a graph do not depend on which thread draws them. Entry i
/// is 0 where splitmix64(base + i) >> 40 is below p·2^24 (Kernels::dropout_mask, which the float
/// masks use: integer arithmetic, so every instruction set draws the same bits).
template <typename S>
const S* draw_mask(Buf<S>& b, Index count, std::uint64_t seed, std::uint64_t stream, float p) {
  auto m = b.mat(count, 1);
  const std::uint64_t base = splitmix64(seed ^ splitmix64(stream));
  const S keep = S(1) / (S(1) - static_cast<S>(p));
  if constexpr (std::is_same_v<S, float>) {
    kernels().dropout_mask(count, base, p, keep, m.data());
  } else {
    for (Index i = 0; i < count; ++i) {
      const float u = static_cast<float>(splitmix64(base + static_cast<std::uint64_t>(i)) >> 40) * 0x1.0p-24f;
      m(i, 0) = u < p ? S(0) : keep;
    }
  }
  return m.data();
}

/// True when no entry of m is NaN or infinite. Eigen's allFinite() compares m − m with itself
/// element by element and does not vectorise; this exponent test on the bits does, and every
/// forward pass checks its inputs with it.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  using S = typename Derived::Scalar;
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>);
  const auto& d = m.derived();
  const S* p = d.data();
  const auto n = static_cast<std::size_t>(d.size());
  using U = std::conditional_t<std::is_same_v<S, float>, std::uint32_t, std::uint64_t>;
  constexpr U exponent = static_cast<U>(std::is_same_v<S, float> ? 0x7f800000ull : 0x7ff0000000000000ull);
  U bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    U u;
    std::memcpy(&u, p + i, sizeof u);
    bad |= static_cast<U>((u & exponent) == exponent);
  }
  return bad == 0;
}

/// Multiplies `d` elementwise by a mask drawn by draw_mask (same size).
template <typename M, typename S>
void apply_mask(M& d, const S* mask) noexcept {
  for (Index i = 0; i < d.size(); ++i) d.data()[i] *= mask[i];
}

}  // namespace csg::model::detail
