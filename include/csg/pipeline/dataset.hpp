#pragma once
/// @file pipeline/dataset.hpp
/// Link-prediction examples (paper Sec. IV-A, method.md §4): one graph per (scene, movable
/// object) — the scene's stationary items plus that target — labelled by Eq. 1, and the iTHOR
/// room splits.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/model/trainer.hpp"
#include "csg/pipeline/features.hpp"
#include "csg/scene.hpp"

namespace csg {

/// The standard iTHOR split (per room type x01–x20 train, x21–x25 val, x26–x30 test).
enum class Split : std::uint8_t { train, val, test };
const char* to_string(Split s) noexcept;
bool parse_split(std::string_view s, Split& out) noexcept;

/// The split of an iTHOR scene id ("FloorPlan207", "FloorPlan207/ep3/start"); nullopt for
/// anything else (ProcTHOR houses, ScanNet scans).
std::optional<Split> ithor_split(std::string_view scene_id);
/// "kitchen", "living_room", "bedroom", "bathroom" for an iTHOR scene id; "" otherwise.
std::string ithor_room_type(std::string_view scene_id);

/// Options of make_examples().
struct ExampleOptions {
  EdgeRuleOptions edges;
  /// Skip a target whose placement (base scene, object id, centre rounded to 1 cm, support)
  /// was already used: rearrangement scenes repeat most objects of their base room, and
  /// duplicates would weigh some placements many times.
  bool deduplicate = true;
  /// Skip targets with no Eq. 1 link at all (nothing to learn; cannot happen with the nearest
  /// fallback on).
  bool skip_unlinked = true;
  int threads = 1;
};

/// One example per kept (scene, movable object), in scene order then object order; names
/// "<scene id>/<object id>". Deterministic for any `threads`.
std::vector<model::TrainingExample> make_examples(const std::vector<Scene>& scenes, const FeatureBuilder& features,
                                                  const ExampleOptions& opts = {});

}  // namespace csg
