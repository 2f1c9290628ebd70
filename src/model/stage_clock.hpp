#pragma once
// Internal to the model component: the per-stage clock of one forward pass
// (Workspace::time_stages). Off, a lap is one predictable branch.

#include <array>
#include <chrono>
#include <cstdint>

namespace csg::model::detail {

struct StageClock {
  enum Stage { inputs, projections, gathers, attention, head, kStages };
  bool on = false;
  std::array<std::int64_t, kStages> ns{};
  std::chrono::steady_clock::time_point last;

  void start() noexcept {
    if (!on) return;
    ns.fill(0);
    last = std::chrono::steady_clock::now();
  }
  /// Charges the time since the last lap (or start) to `s`.
  void lap(Stage s) noexcept {
    if (!on) return;
    const auto t = std::chrono::steady_clock::now();
    ns[s] += std::chrono::duration_cast<std::chrono::nanoseconds>(t - last).count();
    last = t;
  }
};

}  // namespace csg::model::detail
