// The float model's packed weights (kernels.hpp PackedWeights, model.hpp WeightPackSlot).

#include <functional>

#include "csg/model/model.hpp"
#include "kernels.hpp"
#include "layout.hpp"

namespace csg::model::detail {

std::unique_ptr<PackedWeights> pack_weights(std::vector<PackedWeights::Entry> tensors) {
  auto pw = std::make_unique<PackedWeights>();
  const Kernels& k = kernels();
  pw->kernels = &k;
  const Index nr = k.pack_width;
  std::size_t size = 0;
  for (auto& e : tensors) {
    e.at = size;
    size += static_cast<std::size_t>((e.rows + nr - 1) / nr * nr * e.cols);
  }
  pw->entries = std::move(tensors);
  pw->data.resize(size);
  for (const auto& e : pw->entries) k.pack_nt(e.rows, e.cols, e.w, e.cols, pw->data.data() + e.at);
  return pw;
}

namespace {

std::unique_ptr<PackedWeights> pack(const ModelConfig& cfg, const float* params) {
  std::vector<PackedWeights::Entry> tensors;
  std::size_t off = 0;
  for (const TensorSpec& s : tensor_specs(cfg)) {
    if (is_projection(s.slot) && s.rows > 0 && s.cols > 0) tensors.push_back({params + off, s.rows, s.cols, 0});
    off += static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols);
  }
  return pack_weights(std::move(tensors));
}

}  // namespace

bool PackedWeights::find(
    const float* p, Index rows, Index cols, Index ld, const float*& bp, KIndex& panel_stride) const noexcept {
  if (kernels != &detail::kernels()) return false;  // set_cpu_level since: another layout
  const Index nr = kernels->pack_width;
  const std::less<const float*> before;  // a total order, also for pointers into other objects
  for (const Entry& e : entries) {
    if (before(p, e.w) || !before(p, e.w + e.rows * e.cols)) continue;
    const Index off = p - e.w, r0 = off / e.cols, c0 = off % e.cols;
    if (ld != e.cols || r0 % nr != 0 || r0 + rows > e.rows || c0 + cols > e.cols) return false;
    bp = data.data() + e.at + (r0 / nr) * e.cols * nr + c0 * nr;
    panel_stride = e.cols * nr;
    return true;
  }
  return false;
}

WeightPackSlot::~WeightPackSlot() { reset(); }

void WeightPackSlot::reset() noexcept { delete packed_.exchange(nullptr, std::memory_order_acq_rel); }

const PackedWeights& WeightPackSlot::get(const ModelConfig& cfg, const float* params) const {
  if (const auto* p = packed_.load(std::memory_order_acquire)) return *p;
  std::lock_guard lock(mu_);
  if (const auto* p = packed_.load(std::memory_order_acquire)) return *p;
  const PackedWeights* p = pack(cfg, params).release();
  packed_.store(p, std::memory_order_release);
  return *p;
}

}  // namespace csg::model::detail
