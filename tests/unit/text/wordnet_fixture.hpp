#pragma once
// A tiny WordNet database in the real file format (wndb(5WN)), written by the tests themselves:
// a hand-made taxonomy whose paths and similarities are easy to work out on paper.
//
//   entity (03)
//   ├─ object (03)
//   │  ├─ container (06)
//   │  │  ├─ vessel (06) ── pot, kettle ── pressure_cooker (under kettle), ship ── titanic (@i)
//   │  │  └─ dish (06) ──── bowl (also under vessel), ramekin#2
//   │  ├─ furniture (06) ── table, cabinet
//   │  ├─ food (13) ─────── ramekin#1, soup
//   │  └─ animal (05) ───── mouse#1 (rodent)
//   │     device (06, under object) ── mouse#2 (computer mouse)
//   └─ abstraction (03) ── happiness (26)

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "csg_test.hpp"

namespace csg::test {

struct FakeSynset {
  std::string id;  // test-local name
  int lexfile = 6;
  std::vector<std::string> words;
  std::vector<std::pair<std::string, std::string>> pointers;  // (symbol, target id)
  std::string gloss;
};

inline std::vector<FakeSynset> fake_taxonomy() {
  return {{"entity", 3, {"entity"}, {}, "that which exists"},
      {"object", 3, {"object", "physical_object"}, {{"@", "entity"}}, "a tangible thing"},
      {"abstraction", 3, {"abstraction"}, {{"@", "entity"}}, "a general concept"},
      {"container", 6, {"container"}, {{"@", "object"}}, "an object that holds things"},
      {"vessel", 6, {"vessel"}, {{"@", "container"}}, "a container for liquids"},
      {"dish", 6, {"dish"}, {{"@", "container"}}, "a piece of dishware for serving food"},
      {"pot", 6, {"pot"}, {{"@", "vessel"}}, "a deep round vessel for cooking; \"a pot of soup\""},
      {"kettle", 6, {"kettle"}, {{"@", "vessel"}}, "a metal pot for boiling water"},
      {"pressure_cooker", 6, {"pressure_cooker"}, {{"@", "kettle"}}, "a kettle with a locking lid"},
      {"ship", 6, {"ship"}, {{"@", "vessel"}}, "a large boat"},
      {"titanic", 6, {"Titanic"}, {{"@i", "ship"}}, "a liner that sank in 1912"},
      {"bowl", 6, {"bowl"}, {{"@", "dish"}, {"@", "vessel"}}, "a round open dish"},
      {"ramekin_food", 13, {"ramekin", "ramequin"}, {{"@", "food"}}, "a cheese dish baked in small dishes"},
      {"ramekin_dish", 6, {"ramekin", "ramequin"}, {{"@", "dish"}},
          "a small fireproof dish used for baking and serving individual portions"},
      {"furniture", 6, {"furniture"}, {{"@", "object"}}, "furnishings of a room"},
      {"table", 6, {"table"}, {{"@", "furniture"}}, "a piece of furniture with a flat top"},
      {"cabinet", 6, {"cabinet"}, {{"@", "furniture"}}, "a cupboard with doors and shelves"},
      {"food", 13, {"food"}, {{"@", "object"}}, "something eaten"},
      {"soup", 13, {"soup"}, {{"@", "food"}}, "a liquid food"},
      {"animal", 5, {"animal"}, {{"@", "object"}}, "a living creature"},
      {"mouse_rodent", 5, {"mouse"}, {{"@", "animal"}}, "a small rodent"},
      {"device", 6, {"device"}, {{"@", "object"}}, "an instrument for a purpose"},
      {"mouse_device", 6, {"mouse", "computer_mouse"}, {{"@", "device"}}, "a hand-operated device that moves a cursor"},
      {"happiness", 26, {"happiness"}, {{"@", "abstraction"}}, "a state of well-being"}};
}

/// Writes index.noun, data.noun and noun.exc for `synsets` into `dir` and returns each synset's
/// byte offset by id. Sense order of a lemma = the order its synsets are listed.
inline std::map<std::string, std::uint32_t> write_fake_wordnet(const fs::path& dir,
    const std::vector<FakeSynset>& synsets, const std::string& exceptions = "mice mouse\nramequins ramequin\n") {
  const std::string header = "  1 WordNet-format test database written by libcsg's tests\n  2 (not WordNet data)\n";
  auto pad8 = [](std::uint32_t v) {
    std::string s = std::to_string(v);
    return std::string(8 - s.size(), '0') + s;
  };
  auto hex2 = [](unsigned v) {
    const char* d = "0123456789abcdef";
    return std::string{d[(v >> 4) & 15], d[v & 15]};
  };
  auto render = [&](const FakeSynset& s, std::uint32_t self, const std::map<std::string, std::uint32_t>& off) {
    std::string l = pad8(self) + " " + (s.lexfile < 10 ? "0" : "") + std::to_string(s.lexfile) + " n " +
                    hex2(static_cast<unsigned>(s.words.size()));
    for (const auto& w : s.words) l += " " + w + " 0";
    std::string pc = std::to_string(s.pointers.size());
    l += " " + std::string(3 - pc.size(), '0') + pc;
    for (const auto& [sym, target] : s.pointers)
      l += " " + sym + " " + pad8(off.count(target) ? off.at(target) : 0) + " n 0000";
    return l + " | " + s.gloss + "  ";
  };
  // Offsets are fixed-width, so a line's length does not depend on the offsets it names.
  std::map<std::string, std::uint32_t> off;
  std::uint32_t pos = static_cast<std::uint32_t>(header.size());
  for (const auto& s : synsets) {
    off[s.id] = pos;
    pos += static_cast<std::uint32_t>(render(s, 0, {}).size() + 1);
  }
  std::string data = header;
  for (const auto& s : synsets) data += render(s, off[s.id], off) + "\n";
  std::map<std::string, std::vector<std::uint32_t>> lemmas;
  for (const auto& s : synsets)
    for (auto w : s.words) {
      for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      lemmas[w].push_back(off[s.id]);
    }
  std::string index = header;
  for (const auto& [lemma, offs] : lemmas) {  // std::map: byte order, as the real files are sorted
    index += lemma + " n " + std::to_string(offs.size()) + " 1 @ " + std::to_string(offs.size()) + " 0";
    for (auto o : offs) index += " " + pad8(o);
    index += "  \n";
  }
  fs::create_directories(dir);
  write_text(dir / "data.noun", data);
  write_text(dir / "index.noun", index);
  write_text(dir / "noun.exc", exceptions);
  return off;
}

}  // namespace csg::test
