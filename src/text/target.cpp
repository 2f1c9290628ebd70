#include "csg/text/target.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <unordered_set>

#include "csg/error.hpp"
#include "csg/scene.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::text {
namespace {

constexpr std::size_t kMaxRequestBytes = 1000;

struct RoomWord {
  std::vector<std::string> words;
  const char* room;
};

// Longest phrases first, so "living room" wins over a bare "room".
const std::vector<RoomWord>& room_words() {
  static const std::vector<RoomWord> w = {
      {{"living", "room"}, "living_room"},
      {{"sitting", "room"}, "living_room"},
      {{"family", "room"}, "living_room"},
      {{"dining", "room"}, "dining_room"},
      {{"laundry", "room"}, "laundry_room"},
      {{"lounge"}, "living_room"},
      {{"kitchen"}, "kitchen"},
      {{"bedroom"}, "bedroom"},
      {{"bathroom"}, "bathroom"},
      {{"restroom"}, "bathroom"},
      {{"office"}, "office"},
      {{"hallway"}, "hallway"},
      {{"garage"}, "garage"},
  };
  return w;
}

const std::array<const char*, 14> kPlacePrepositions = {
    "on", "in", "into", "inside", "under", "beneath", "below", "near", "beside", "by", "behind", "at", "onto", "above"};

bool is_place_preposition(const std::string& w) {
  return std::find(kPlacePrepositions.begin(), kPlacePrepositions.end(), w) != kPlacePrepositions.end();
}

bool is_filler(const std::string& w) {
  static const std::unordered_set<std::string> f = {"the", "a", "an", "my", "our", "your", "i", "we", "left", "put",
      "where", "is", "was", "find", "it", "that", "which", "to", "last", "some", "me", "please", "there", "did", "do",
      "does", "could", "you", "see", "seen", "look", "looking", "get", "bring", "fetch", "grab", "locate", "search",
      "think", "go", "are"};
  return f.count(w) > 0;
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
const CategoryKnowledge* find_phrase(const KnowledgeBase& kb, const std::string& phrase) {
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
  std::vector<std::string> rooms;     // canonical room types, no repeats, request order
  std::vector<std::string> surfaces;  // "on the sofa" -> "on the sofa" (KB key)
  std::vector<std::string> chunks;    // runs of the remaining content words: the object phrase candidates
  std::vector<std::string> rest;      // every remaining content word
};

Parsed parse(std::string_view request, const KnowledgeBase& kb) {
  Parsed p;
  const std::vector<std::string> t = tokenize(request);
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
  // A category name after a preposition of place ("on the sofa") names where to look, not what.
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (used[i]) continue;
    for (std::size_t len = std::min<std::size_t>(4, t.size() - i); len >= 1; --len) {
      bool free = true;
      for (std::size_t k = i; k < i + len; ++k) free = free && !used[k];
      if (!free) continue;
      const auto* c = find_phrase(kb, join(t, i, i + len));
      if (!c) continue;
      std::size_t j = i;
      while (j > 0 && is_filler(t[j - 1]) && t[j - 1] != "to") --j;
      const bool surface =
          j > 0 && (is_place_preposition(t[j - 1]) || (t[j - 1] == "to" && j > 1 && t[j - 2] == "next"));
      if (surface) {
        for (std::size_t k = i; k < i + len; ++k) used[k] = true;
        const std::string prep = t[j - 1] == "to" ? "next to" : t[j - 1];
        p.surfaces.push_back(prep + " the " + c->key);
        i += len - 1;
      }
      break;
    }
  }
  // Rooms, surfaces and prepositions of place end a run; fillers ("my", "I left") are dropped
  // from it without ending it.
  std::vector<std::string> run;
  auto flush = [&] {
    if (!run.empty()) p.chunks.push_back(join(run, 0, run.size()));
    run.clear();
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (used[i] || is_place_preposition(t[i]) || (t[i] == "next" && i + 1 < t.size() && t[i + 1] == "to")) {
      flush();
      continue;
    }
    if (is_filler(t[i])) continue;
    run.push_back(t[i]);
    p.rest.push_back(t[i]);
  }
  flush();
  return p;
}

int rank(MatchKind k) {
  switch (k) {
    case MatchKind::category:
    case MatchKind::alias: return 0;
    case MatchKind::wordnet: return 1;
    case MatchKind::head_noun: return 2;
    case MatchKind::embedding: return 3;
    case MatchKind::llm: return 4;
    case MatchKind::unknown: break;
  }
  return 5;
}

std::string hint_text(const std::vector<std::string>& rooms, const std::vector<std::string>& surfaces) {
  std::string s;
  for (const auto& r : rooms) s += (s.empty() ? "in the " : ", in the ") + room_phrase(r);
  for (const auto& x : surfaces) s += (s.empty() ? "" : ", ") + x;
  if (!s.empty()) s += ". ";
  return s;
}

TargetQuery to_query(std::string_view request, const Resolution& r, const std::vector<std::string>& rooms,
    const std::vector<std::string>& surfaces) {
  TargetQuery q;
  q.request = std::string(request);
  q.room_hints = rooms;
  q.category = r.category;
  if (r.relation != CategoryRelation::same) q.name = r.name;
  q.location = hint_text(rooms, surfaces) + r.location;
  q.usage = r.usage;
  q.matched_by = r.kind;
  q.relation = r.relation;
  if (r.entry) q.entry = r.entry->key;
  q.rooms = r.rooms;
  q.receptacles = r.receptacles;
  q.described = r.described;
  q.confidence = r.confidence;
  q.low_confidence = r.low_confidence;
  q.matched = r.matched;
  q.sense = r.sense;
  q.known = r.known();
  return q;
}

}  // namespace

void check_request(std::string_view request) {
  if (request.size() > kMaxRequestBytes)
    throw Error(ErrorCode::limit, "", "target",
        "request of " + std::to_string(request.size()) + " bytes (limit " + std::to_string(kMaxRequestBytes) + ")");
  if (tokenize(request).empty()) throw Error(ErrorCode::invalid, "", "target", "empty target request");
}

TargetQuery resolve_target(std::string_view request, const Resolver& resolver, ResolveRole role) {
  check_request(request);
  // A plain category name is the common case (csg-eval's targets, `-t mug`): it needs no hints.
  Resolution whole = resolver.resolve(request, role);
  if (whole.kind == MatchKind::category || whole.kind == MatchKind::alias) return to_query(request, whole, {}, {});
  const Parsed p = parse(request, resolver.knowledge_base());
  std::optional<Resolution> best;
  for (const std::string& chunk : p.chunks) {
    Resolution r = chunk == whole.name ? whole : resolver.resolve(chunk, role);
    if (!best || rank(r.kind) < rank(best->kind)) best = std::move(r);
  }
  if (p.chunks.size() > 1 && (!best || best->kind == MatchKind::unknown)) {
    Resolution r = resolver.resolve(join(p.rest, 0, p.rest.size()), role);
    if (r.kind != MatchKind::unknown) best = std::move(r);
  }
  if (!best) best = std::move(whole);
  return to_query(request, *best, p.rooms, p.surfaces);
}

TargetQuery resolve_target(std::string_view request, const KnowledgeBase& kb, const SentenceEncoder& encoder) {
  const Resolver resolver(kb, &encoder);
  return resolve_target(request, resolver);
}

TargetQuery category_target(std::string_view category, const Resolver& resolver) {
  return resolve_target(category, resolver);
}

TargetQuery category_target(std::string_view category, const KnowledgeBase& kb) {
  // One resolver for every caller; this one knows only the names.
  const Resolver resolver(kb);
  return category_target(category, resolver);
}

}  // namespace csg::text
