#pragma once
/// @file known.hpp
/// Which movable objects are known when a target is sought: the seeded draw that training and the
/// link evaluation use to give a graph a fraction of the scene's other movable objects as context
/// (docs/method.md §1.1).

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "csg/scene.hpp"

namespace csg {

/// The movable objects of `scene` that may be known while `target` (an index into
/// Scene::objects) is sought: every other movable object except those resting on or in the
/// target, directly or through other objects (seeing them would show where the target is).
/// Scene order. `scene` must be indexed.
std::vector<std::size_t> known_candidates(const Scene& scene, std::size_t target);

/// Marks known (Object::known) round(fraction · M) of the M known_candidates() of `target`,
/// chosen uniformly by `seed` (the same seed, scene and target give the same choice on every
/// platform); clears `known` on every other object first. Returns how many were marked.
/// Error(usage) for a fraction outside [0, 1] or a target that is not a movable object.
std::size_t mark_known_fraction(Scene& scene, std::size_t target, double fraction, std::uint64_t seed);

/// A seed for one (scene, target) pair of a run seeded with `seed`: a hash of the ids that does
/// not depend on the platform, so that a graph's draw does not change with the order or the
/// thread it is made in.
std::uint64_t known_seed(std::uint64_t seed, std::string_view scene_id, std::string_view object_id) noexcept;

}  // namespace csg
