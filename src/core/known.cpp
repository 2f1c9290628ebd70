#include "csg/known.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "csg/error.hpp"

namespace csg {

namespace {

std::uint64_t splitmix(std::uint64_t& s) noexcept {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t known_seed(std::uint64_t seed, std::string_view scene_id, std::string_view object_id) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a of "scene\x1fobject"
  auto eat = [&](std::string_view s) {
    for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  };
  eat(scene_id);
  eat("\x1f");
  eat(object_id);
  std::uint64_t s = h ^ seed;
  return splitmix(s);
}

std::vector<std::size_t> known_candidates(const Scene& scene, std::size_t target) {
  const std::string& tid = scene.objects.at(target).id;
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (i == target || scene.objects[i].role != Role::movable) continue;
    // Walk up the parents (validate() rules out cycles; the bound guards an unvalidated scene).
    bool on_target = false;
    const Object* o = &scene.objects[i];
    for (std::size_t hops = 0; !o->parent.empty() && hops < scene.objects.size(); ++hops) {
      if (o->parent == tid) {
        on_target = true;
        break;
      }
      o = scene.find_object(o->parent);
      if (!o) break;
    }
    if (!on_target) out.push_back(i);
  }
  return out;
}

std::size_t mark_known_fraction(Scene& scene, std::size_t target, double fraction, std::uint64_t seed) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw Error(ErrorCode::usage, scene.id, "known fraction", "must be in [0, 1], got " + std::to_string(fraction));
  if (target >= scene.objects.size() || scene.objects[target].role != Role::movable)
    throw Error(ErrorCode::usage, scene.id, "target", "must be a movable object of the scene");
  for (Object& o : scene.objects) o.known = false;
  std::vector<std::size_t> c = known_candidates(scene, target);
  const auto k = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(c.size())));
  // A partial Fisher-Yates shuffle with our own generator: std::shuffle's draws differ by library.
  std::uint64_t s = seed;
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(splitmix(s) % (c.size() - i));
    std::swap(c[i], c[j]);
    scene.objects[c[i]].known = true;
  }
  return k;
}

}  // namespace csg
