// The fast reader of csg-knowledge documents (KnowledgeBase::parse_fast). A tool's start-up
// is mostly reading the shipped knowledge base (1.9 MB of JSON); nlohmann's lexer alone takes
// ~16 ms over it and the tree built and walked another ~50, where simdjson's DOM parse takes
// under 1 ms. The reader accepts only what the tree reader accepts without a word and returns
// nothing for anything else, so that the tree reader, which names the field and the problem,
// reports every error: one set of messages, and a differential test (tests/unit/text/
// test_knowledge.cpp, tests/fuzz/fuzz_knowledge.cpp) that the two give the same knowledge base.
#if CSG_WITH_SIMDJSON
#include <simdjson.h>
#endif

#include <algorithm>
#include <cstdint>

#include "csg/error.hpp"
#include "csg/room_kind.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/words.hpp"

namespace csg::text {

#if !CSG_WITH_SIMDJSON
// A build without simdjson: the tree reader reads every document.
std::optional<KnowledgeBase> KnowledgeBase::parse_fast(
    std::string_view, const std::string&, const Limits&, std::size_t) {
  return std::nullopt;
}
#else

namespace {

namespace dom = simdjson::dom;

// Any shape the reader does not accept: the caller falls back to the tree reader.
struct GiveUp {};

[[noreturn]] void give_up() { throw GiveUp{}; }

// The fields of one object seen so far, one bit each: a repeated field is the tree reader's.
struct Fields {
  unsigned seen = 0;
  void once(unsigned bit) {
    if (seen & bit) give_up();
    seen |= bit;
  }
  bool has(unsigned bit) const noexcept { return (seen & bit) != 0; }
};

// A string of at most `max` bytes that is not blank when `text` (a location / usage text).
std::string string_of(dom::element e, std::size_t max, bool text = false) {
  std::string_view s;
  if (e.get_string().get(s) || s.size() > max) give_up();
  if (text && s.find_first_not_of(" \t\r\n") == std::string_view::npos) give_up();
  return std::string(s);
}

dom::array array_of(dom::element e, std::size_t max) {
  dom::array a;
  if (e.get_array().get(a) || a.size() > max) give_up();
  return a;
}

// A name that needs no normalising (the tree reader refuses one that does).
std::string name_of(dom::element e, std::size_t max) {
  std::string s = string_of(e, max);
  if (s.empty() || !is_words(s)) give_up();
  return s;
}

template <class T>
bool contains(const std::vector<T>& v, const T& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// One entry of "categories"; every field at most once, none null, none unknown for `version`.
CategoryKnowledge category_of(std::string_view key, dom::element value, long long version, std::size_t max_text) {
  dom::object o;
  if (value.get_object().get(o)) give_up();
  CategoryKnowledge ck;
  ck.key = std::string(key);
  Fields fields;
  for (const dom::key_value_pair kv : o) {
    const std::string_view k = kv.key;
    if (k == "aliases") {
      fields.once(1u << 0);
      for (dom::element a : array_of(kv.value, 10'000)) ck.aliases.push_back(string_of(a, max_text));
    } else if (k == "role") {
      fields.once(1u << 1);
      CategoryRole role{};
      if (!parse_category_role(string_of(kv.value, max_text), role)) give_up();
      ck.role = role;
    } else if (k == "wordnet") {
      fields.once(1u << 2);
      ck.wordnet.emplace();
      for (dom::element w : array_of(kv.value, 100)) {
        std::string sense = string_of(w, max_text);
        if (!is_sense_name(sense)) give_up();
        ck.wordnet->push_back(std::move(sense));
      }
    } else if (k == "location") {
      fields.once(1u << 3);
      ck.location = string_of(kv.value, max_text, true);
    } else if (k == "usage") {
      fields.once(1u << 4);
      ck.usage = string_of(kv.value, max_text, true);
    } else if (version >= 2 && k == "rooms") {
      fields.once(1u << 5);
      for (dom::element r : array_of(kv.value, room_kinds().size())) {
        std::string room = string_of(r, max_text);
        if (room_kind_index(room) < 0 || contains(ck.rooms, room)) give_up();
        ck.rooms.push_back(std::move(room));
      }
    } else if (version >= 2 && k == "receptacles") {
      fields.once(1u << 6);
      for (dom::element r : array_of(kv.value, 100)) {
        std::string name = name_of(r, max_text);
        if (contains(ck.receptacles, name)) give_up();
        ck.receptacles.push_back(std::move(name));
      }
    } else if (version >= 2 && k == "kind_of") {
      fields.once(1u << 7);
      ck.kind_of = name_of(kv.value, max_text);
    } else {
      give_up();
    }
  }
  if (!fields.has(1u << 3) || !fields.has(1u << 4)) give_up();  // location and usage are required
  return ck;
}

}  // namespace

std::optional<KnowledgeBase> KnowledgeBase::parse_fast(
    std::string_view json_text, const std::string& file, const Limits& limits, std::size_t readable) {
  // The tree reader's checks before parsing (size, memory, depth) come to the same here: a
  // document of the accepted shape is four levels deep and its text is the largest part of it.
  if (json_text.size() > limits.max_file_bytes || limits.max_json_depth < 4) return std::nullopt;
  try {
    dom::parser parser;
    simdjson::padded_string padded;
    dom::object root;
    if (readable >= json_text.size() + simdjson::SIMDJSON_PADDING) {
      // A mapped file with room to spare in its last page: no 1.9 MB copy to fault in.
      if (parser.parse(json_text.data(), json_text.size(), /*realloc_if_needed=*/false).get_object().get(root))
        return std::nullopt;
    } else {
      padded = simdjson::padded_string(json_text);
      if (parser.parse(padded).get_object().get(root)) return std::nullopt;
    }

    std::string_view format;
    std::int64_t version = 0;
    if (root["format"].get_string().get(format) || format != kKnowledgeFormat) return std::nullopt;
    if (root["version"].get_int64().get(version) || version < kKnowledgeMinVersion || version > kKnowledgeVersion)
      return std::nullopt;

    KnowledgeBase kb;
    kb.source_ = file;
    dom::element categories, pairs;
    bool have_categories = false, have_pairs = false;
    Fields fields;
    for (const dom::key_value_pair kv : root) {
      const std::string_view k = kv.key;
      if (k == "format") {
        fields.once(1u << 0);
      } else if (k == "version") {
        fields.once(1u << 1);
      } else if (k == "provenance") {
        fields.once(1u << 2);
        kb.provenance_ = string_of(kv.value, limits.max_text_bytes);
      } else if (k == "categories") {
        fields.once(1u << 3);
        categories = kv.value;
        have_categories = true;
      } else if (k == "pairs") {
        fields.once(1u << 4);
        pairs = kv.value;
        have_pairs = true;
      } else {
        give_up();
      }
    }
    // As the tree reader: categories before pairs (a pair's names resolve through aliases), and
    // the categories in the tree's (std::map's) key order, not the file's.
    if (have_categories) {
      dom::object cats;
      if (categories.get_object().get(cats) || cats.size() > limits.max_objects) give_up();
      std::vector<std::pair<std::string_view, dom::element> > entries;
      entries.reserve(cats.size());
      for (const dom::key_value_pair c : cats) entries.emplace_back(c.key, c.value);
      std::sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      kb.categories_.reserve(entries.size());
      kb.names_.reserve(4 * entries.size());  // keys and aliases, without rehashing on the way
      // A key seen twice is a duplicate category: add_category_at() throws, and so the tree
      // reader reports it.
      for (const auto& [key, value] : entries)
        kb.add_category_at(category_of(key, value, version, limits.max_text_bytes), MergePolicy::error, file, {});
    }
    if (have_pairs) {
      const dom::array list = array_of(pairs, limits.max_edges);
      kb.pairs_.reserve(list.size());
      kb.pair_index_.reserve(list.size());
      for (dom::element e : list) {
        dom::object p;
        if (e.get_object().get(p) || p.size() != 4) give_up();
        PairKnowledge pk;
        Fields pair_fields;
        for (const dom::key_value_pair f : p) {
          const std::string_view fk = f.key;
          const unsigned bit = fk == "a" ? 1u : fk == "b" ? 2u : fk == "geometric" ? 4u : fk == "functional" ? 8u : 0u;
          if (bit == 0) give_up();
          pair_fields.once(bit);
          std::string s = string_of(f.value, limits.max_text_bytes, bit >= 4u);
          (bit == 1u ? pk.a : bit == 2u ? pk.b : bit == 4u ? pk.geometric : pk.functional) = std::move(s);
        }
        if (pk.a.empty() || pk.b.empty() || !is_words(pk.a) || !is_words(pk.b)) give_up();
        kb.add_pair_at(std::move(pk), MergePolicy::error, file, {});
      }
    }
    return kb;
  } catch (const GiveUp&) {
    return std::nullopt;
  } catch (const Error&) {
    return std::nullopt;  // a duplicate, a name of two categories: the tree reader names the field
  } catch (const simdjson::simdjson_error&) {
    return std::nullopt;
  }
}

#endif  // CSG_WITH_SIMDJSON

}  // namespace csg::text
