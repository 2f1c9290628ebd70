#include "csg/pipeline/target.hpp"

#include <algorithm>
#include <array>

#include "csg/error.hpp"
#include "csg/llm/client.hpp"
#include "csg/llm/knowledge.hpp"
#include "csg/scene.hpp"
#include "csg/text/tokenize.hpp"

namespace csg {
namespace {

constexpr std::size_t kMaxRequestBytes = 1000;

struct RoomWord {
  std::vector<std::string> words;
  const char* room;
};

// Longest phrases first, so "living room" wins over a bare "room".
const std::vector<RoomWord>& room_words() {
  static const std::vector<RoomWord> w = {
      {{"living", "room"}, "living_room"}, {{"sitting", "room"}, "living_room"}, {{"family", "room"}, "living_room"},
      {{"dining", "room"}, "dining_room"}, {{"laundry", "room"}, "laundry_room"}, {{"lounge"}, "living_room"},
      {{"kitchen"}, "kitchen"},           {{"bedroom"}, "bedroom"},             {{"bathroom"}, "bathroom"},
      {{"restroom"}, "bathroom"},         {{"office"}, "office"},               {{"hallway"}, "hallway"},
      {{"garage"}, "garage"},
  };
  return w;
}

const std::array<const char*, 14> kPlacePrepositions = {"on", "in", "into", "inside", "under", "beneath", "below",
                                                        "near", "beside", "by", "behind", "at", "onto", "above"};

bool is_place_preposition(const std::string& w) {
  return std::find(kPlacePrepositions.begin(), kPlacePrepositions.end(), w) != kPlacePrepositions.end();
}

bool is_filler(const std::string& w) {
  static const std::array<const char*, 24> f = {"the", "a", "an", "my", "our", "your", "i", "we", "left", "put",
                                                "where", "is", "was", "find", "it", "that", "which", "to", "of",
                                                "last", "some", "me", "please", "there"};
  return std::find(f.begin(), f.end(), w) != f.end();
}

std::string join(const std::vector<std::string>& t, std::size_t b, std::size_t e) {
  std::string s;
  for (std::size_t i = b; i < e; ++i) {
    if (i > b) s += ' ';
    s += t[i];
  }
  return s;
}

// The KB key of a phrase, trying the plural-stripped forms too.
const text::CategoryKnowledge* find_phrase(const text::KnowledgeBase& kb, const std::string& phrase) {
  if (const auto* c = kb.find_category(phrase)) return c;
  if (phrase.size() > 3 && phrase.ends_with("es"))
    if (const auto* c = kb.find_category(phrase.substr(0, phrase.size() - 2))) return c;
  if (phrase.size() > 2 && phrase.ends_with('s'))
    if (const auto* c = kb.find_category(phrase.substr(0, phrase.size() - 1))) return c;
  return nullptr;
}

std::string room_phrase(const std::string& room) {
  std::string s = room;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

struct Parsed {
  std::vector<std::string> rooms;       // canonical room types, no repeats, request order
  std::vector<std::string> surfaces;    // "on the sofa" -> "on the sofa" (KB key)
  const text::CategoryKnowledge* category = nullptr;
  std::string matched_by;
  std::vector<std::string> rest;        // words not used by rooms / surfaces (for the embedding)
};

Parsed parse(std::string_view request, const text::KnowledgeBase& kb) {
  Parsed p;
  const std::vector<std::string> t = text::tokenize(request);
  std::vector<bool> used(t.size(), false);
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (const auto& rw : room_words()) {
      if (i + rw.words.size() > t.size()) continue;
      if (!std::equal(rw.words.begin(), rw.words.end(), t.begin() + static_cast<std::ptrdiff_t>(i))) continue;
      for (std::size_t k = i; k < i + rw.words.size(); ++k) used[k] = true;
      if (std::find(p.rooms.begin(), p.rooms.end(), rw.room) == p.rooms.end()) p.rooms.emplace_back(rw.room);
      break;
    }
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (used[i]) continue;
    for (std::size_t len = std::min<std::size_t>(4, t.size() - i); len >= 1; --len) {
      bool free = true;
      for (std::size_t k = i; k < i + len; ++k) free = free && !used[k];
      if (!free) continue;
      const auto* c = find_phrase(kb, join(t, i, i + len));
      if (!c) continue;
      // A phrase after a preposition of place ("on the sofa") names where to look, not what.
      std::size_t j = i;
      while (j > 0 && is_filler(t[j - 1]) && t[j - 1] != "to") --j;
      const bool surface = j > 0 && (is_place_preposition(t[j - 1]) || (t[j - 1] == "to" && j > 1 && t[j - 2] == "next"));
      for (std::size_t k = i; k < i + len; ++k) used[k] = true;
      if (surface) {
        const std::string prep = t[j - 1] == "to" ? "next to" : t[j - 1];
        p.surfaces.push_back(prep + " the " + c->key);
      } else if (!p.category) {
        p.category = c;
        p.matched_by = join(t, i, i + len) == c->key ? "category" : "alias";
      }
      i += len - 1;
      break;
    }
  }
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!used[i] && !is_filler(t[i]) && !is_place_preposition(t[i])) p.rest.push_back(t[i]);
  return p;
}

const text::CategoryKnowledge* nearest_category(const std::string& words, const text::KnowledgeBase& kb,
                                                const text::SentenceEncoder& encoder) {
  const Eigen::VectorXf q = encoder.encode(words);
  if (q.squaredNorm() == 0.0f) return nullptr;
  const text::CategoryKnowledge* best = nullptr;
  float best_sim = -2.0f;
  for (const auto& c : kb.categories()) {
    const float s = text::cosine(q, encoder.encode(c.key));
    if (s > best_sim) {  // strict: the first category in KB order wins ties
      best_sim = s;
      best = &c;
    }
  }
  return best;
}

std::string hint_text(const std::vector<std::string>& rooms, const std::vector<std::string>& surfaces) {
  std::string s;
  for (const auto& r : rooms) s += (s.empty() ? "in the " : ", in the ") + room_phrase(r);
  for (const auto& x : surfaces) s += (s.empty() ? "" : ", ") + x;
  if (!s.empty()) s += ". ";
  return s;
}

void check_request(std::string_view request) {
  if (request.size() > kMaxRequestBytes)
    throw Error(ErrorCode::limit, "", "target", "request of " + std::to_string(request.size()) + " bytes (limit " +
                                                    std::to_string(kMaxRequestBytes) + ")");
  if (text::tokenize(request).empty()) throw Error(ErrorCode::invalid, "", "target", "empty target request");
}

}  // namespace

TargetQuery resolve_target(std::string_view request, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder) {
  check_request(request);
  Parsed p = parse(request, kb);
  TargetQuery q;
  q.request = std::string(request);
  q.room_hints = p.rooms;
  const text::CategoryKnowledge* c = p.category;
  if (!c) {
    c = nearest_category(join(p.rest, 0, p.rest.size()), kb, encoder);
    q.matched_by = c ? "embedding" : "unknown";
  } else {
    q.matched_by = p.matched_by;
  }
  if (c) {
    q.category = c->key;
    q.location = hint_text(p.rooms, p.surfaces) + c->location;
    q.usage = c->usage;
    q.known = true;
  } else {
    q.category = text::normalize_name(join(p.rest, 0, p.rest.size()));
    if (q.category.empty()) q.category = text::normalize_name(request);
    q.location = hint_text(p.rooms, p.surfaces) + q.category;
    q.usage = q.category;
  }
  return q;
}

TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::KnowledgeBase& kb,
                               const text::SentenceEncoder& encoder) {
  check_request(request);
  std::vector<std::string> known;
  known.reserve(kb.categories().size());
  for (const auto& c : kb.categories()) known.push_back(c.key);
  const llm::TargetRequest r = llm::ask_target(client, request, known);
  TargetQuery q;
  q.request = std::string(request);
  for (const auto& room : r.room_hints) q.room_hints.push_back(canonical_room_type(room));
  const text::CategoryKnowledge* c = find_phrase(kb, text::normalize_name(r.category));
  if (!c) c = nearest_category(r.category, kb, encoder);
  q.category = c ? c->key : text::normalize_name(r.category);
  q.known = c != nullptr;
  q.matched_by = "llm";
  q.location = !r.location.empty() ? r.location : (c ? c->location : q.category);
  q.usage = !r.usage.empty() ? r.usage : (c ? c->usage : q.category);
  return q;
}

}  // namespace csg
