#include "csg/pipeline/target.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <unordered_set>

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
  static const std::unordered_set<std::string> f = {
      "the",  "a",     "an",   "my",     "our",   "your",   "i",     "we",    "left",  "put",  "where", "is",
      "was",  "find",  "it",   "that",   "which", "to",     "last",  "some",  "me",    "please", "there", "did",
      "do",   "does",  "could",  "you",   "see",    "seen",  "look",  "looking", "get", "bring", "fetch",
      "grab", "locate", "search", "think", "go",  "are"};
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
  std::vector<std::string> chunks;      // runs of the remaining content words: the object phrase candidates
  std::vector<std::string> rest;        // every remaining content word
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
      const bool surface = j > 0 && (is_place_preposition(t[j - 1]) || (t[j - 1] == "to" && j > 1 && t[j - 2] == "next"));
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

int rank(text::MatchKind k) {
  switch (k) {
    case text::MatchKind::category:
    case text::MatchKind::alias: return 0;
    case text::MatchKind::wordnet: return 1;
    case text::MatchKind::head_noun: return 2;
    case text::MatchKind::embedding: return 3;
    case text::MatchKind::llm: return 4;
    case text::MatchKind::unknown: break;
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

void check_request(std::string_view request) {
  if (request.size() > kMaxRequestBytes)
    throw Error(ErrorCode::limit, "", "target", "request of " + std::to_string(request.size()) + " bytes (limit " +
                                                    std::to_string(kMaxRequestBytes) + ")");
  if (text::tokenize(request).empty()) throw Error(ErrorCode::invalid, "", "target", "empty target request");
}

TargetQuery to_query(std::string_view request, const text::Resolution& r, const std::vector<std::string>& rooms,
                     const std::vector<std::string>& surfaces) {
  TargetQuery q;
  q.request = std::string(request);
  q.room_hints = rooms;
  q.category = r.category;
  q.location = hint_text(rooms, surfaces) + r.location;
  q.usage = r.usage;
  q.matched_by = r.kind;
  q.confidence = r.confidence;
  q.low_confidence = r.low_confidence;
  q.matched = r.matched;
  q.sense = r.sense;
  q.known = r.known();
  return q;
}

}  // namespace

TargetQuery resolve_target(std::string_view request, const text::Resolver& resolver, text::ResolveRole role) {
  check_request(request);
  // A plain category name is the common case (csg-eval's targets, `-t mug`): it needs no hints.
  text::Resolution whole = resolver.resolve(request, role);
  if (whole.kind == text::MatchKind::category || whole.kind == text::MatchKind::alias) return to_query(request, whole, {}, {});
  const Parsed p = parse(request, resolver.knowledge_base());
  std::optional<text::Resolution> best;
  for (const std::string& chunk : p.chunks) {
    text::Resolution r = chunk == whole.name ? whole : resolver.resolve(chunk, role);
    if (!best || rank(r.kind) < rank(best->kind)) best = std::move(r);
  }
  if (p.chunks.size() > 1 && (!best || best->kind == text::MatchKind::unknown)) {
    text::Resolution r = resolver.resolve(join(p.rest, 0, p.rest.size()), role);
    if (r.kind != text::MatchKind::unknown) best = std::move(r);
  }
  if (!best) best = std::move(whole);
  return to_query(request, *best, p.rooms, p.surfaces);
}

TargetQuery resolve_target(std::string_view request, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder) {
  const text::Resolver resolver(kb, &encoder);
  return resolve_target(request, resolver);
}

TargetQuery category_target(std::string_view category, const text::Resolver& resolver) {
  return resolve_target(category, resolver);
}

TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::Resolver& resolver) {
  check_request(request);
  const text::KnowledgeBase& kb = resolver.knowledge_base();
  std::vector<std::string> known;
  known.reserve(kb.categories().size());
  for (const auto& c : kb.categories()) known.push_back(c.key);
  const llm::TargetRequest r = llm::ask_target(client, request, known);
  const text::Resolution named = resolver.resolve(r.category);
  TargetQuery q;
  q.request = std::string(request);
  for (const auto& room : r.room_hints) q.room_hints.push_back(canonical_room_type(room));
  q.category = named.category;
  q.known = named.known();
  q.matched_by = text::MatchKind::llm;
  q.confidence = named.known() ? named.confidence : 0.0;
  q.low_confidence = named.low_confidence;
  q.matched = named.matched;
  q.sense = named.sense;
  q.location = !r.location.empty() ? r.location : named.location;
  q.usage = !r.usage.empty() ? r.usage : named.usage;
  return q;
}

TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::KnowledgeBase& kb,
                               const text::SentenceEncoder& encoder) {
  const text::Resolver resolver(kb, &encoder);
  return resolve_target_llm(request, client, resolver);
}

}  // namespace csg
