#include "csg/room_kind.hpp"

#include <array>
#include <cctype>
#include <unordered_map>

#include "csg/scene.hpp"

namespace csg {
namespace {

constexpr std::array<std::string_view, 19> kKinds = {"kitchen", "pantry_room", "dining_room", "living_room",
    "television_room", "bedroom", "childs_room", "playroom", "bathroom", "closet", "home_office", "utility_room",
    "storage_room", "garage", "corridor", "lobby", "exercise_room", "balcony", "garden"};

// Other names of each kind, in canonical_room_type() spelling. What a home calls a room varies;
// these are the usual English names, plus the spellings of the data sets libcsg imports.
const std::unordered_map<std::string_view, std::string_view>& other_names() {
  static const std::unordered_map<std::string_view, std::string_view> m = {
      {"kitchenette", "kitchen"},
      {"pantry", "pantry_room"},
      {"larder", "pantry_room"},
      {"dining", "dining_room"},
      {"living", "living_room"},
      {"livingroom", "living_room"},
      {"lounge", "living_room"},
      {"sitting_room", "living_room"},
      {"family_room", "living_room"},
      {"drawing_room", "living_room"},
      {"tv_room", "television_room"},
      {"den", "television_room"},
      {"media_room", "television_room"},
      {"master_bedroom", "bedroom"},
      {"guest_room", "bedroom"},
      {"guest_bedroom", "bedroom"},
      {"bedroom_hotel", "bedroom"},
      {"kids_room", "childs_room"},
      {"kid_room", "childs_room"},
      {"child_room", "childs_room"},
      {"children_room", "childs_room"},
      {"childrens_room", "childs_room"},
      {"nursery", "childs_room"},
      {"play_room", "playroom"},
      {"game_room", "playroom"},
      {"bath", "bathroom"},
      {"restroom", "bathroom"},
      {"washroom", "bathroom"},
      {"toilet", "bathroom"},
      {"wc", "bathroom"},
      {"powder_room", "bathroom"},
      {"walk_in_closet", "closet"},
      {"dressing_room", "closet"},
      {"office", "home_office"},
      {"study", "home_office"},
      {"library", "home_office"},
      {"laundry", "utility_room"},
      {"laundry_room", "utility_room"},
      {"utility", "utility_room"},
      {"storage", "storage_room"},
      {"store_room", "storage_room"},
      {"storeroom", "storage_room"},
      {"attic", "storage_room"},
      {"basement", "storage_room"},
      {"workshop", "garage"},
      {"hallway", "corridor"},
      {"hall", "corridor"},
      {"landing", "corridor"},
      {"stairs", "corridor"},
      {"entryway", "lobby"},
      {"entrance", "lobby"},
      {"entrance_hall", "lobby"},
      {"foyer", "lobby"},
      {"mudroom", "lobby"},
      {"vestibule", "lobby"},
      {"gym", "exercise_room"},
      {"home_gym", "exercise_room"},
      {"fitness_room", "exercise_room"},
      {"porch", "balcony"},
      {"patio", "balcony"},
      {"terrace", "balcony"},
      {"deck", "balcony"},
      {"veranda", "balcony"},
      {"yard", "garden"},
      {"backyard", "garden"},
  };
  return m;
}

std::string_view kind_of_name(std::string_view t) {
  for (std::string_view k : kKinds)
    if (k == t) return k;
  const auto& m = other_names();
  if (auto it = m.find(t); it != m.end()) return it->second;
  return {};
}

}  // namespace

std::span<const std::string_view> room_kinds() noexcept { return kKinds; }

int room_kind_index(std::string_view kind) noexcept {
  for (std::size_t i = 0; i < kKinds.size(); ++i)
    if (kKinds[i] == kind) return static_cast<int>(i);
  return -1;
}

std::string room_kind(std::string_view type) {
  // "Living room / Lounge": each name in turn.
  std::size_t start = 0;
  while (start <= type.size()) {
    std::size_t end = type.find('/', start);
    if (end == std::string_view::npos) end = type.size();
    std::string t = canonical_room_type(type.substr(start, end - start));
    // "bedroom_2", "living_room_0": an instance number is no part of the kind.
    while (!t.empty() && std::isdigit(static_cast<unsigned char>(t.back()))) t.pop_back();
    while (!t.empty() && t.back() == '_') t.pop_back();
    if (std::string_view k = kind_of_name(t); !k.empty()) return std::string(k);
    start = end + 1;
  }
  return {};
}

}  // namespace csg
