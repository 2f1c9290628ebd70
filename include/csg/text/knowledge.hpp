#pragma once
/// @file text/knowledge.hpp
/// The commonsense knowledge base "csg-knowledge" v2 (docs/knowledge-format.md): per category a
/// location and a usage text, the rooms and receptacles where it usually is, and what it is a
/// kind of; per unordered category pair a geometric and a functional text. The texts are behind
/// the node features [x_cat, x_loc, x_usage] and edge features [e_geo, e_fun] of paper Sec. IV-A,
/// the lists behind the knowledge-match features (docs/method.md §2.4).
///
/// Every name given to a lookup is normalised first (normalize_name(): "CounterTop",
/// "counter_top" and "counter top" are the same category) and resolves through aliases.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/io/roles.hpp"
#include "csg/limits.hpp"
#include "csg/role.hpp"

namespace csg::text {

/// The format name and version this libcsg reads and writes.
inline constexpr const char* kKnowledgeFormat = "csg-knowledge";
inline constexpr int kKnowledgeVersion = 2;
/// The oldest version still read: version 1 has no rooms, receptacles or kind_of.
inline constexpr int kKnowledgeMinVersion = 1;

/// Whether things of a category are targets one searches for, furniture and fixtures, or either
/// (docs/knowledge-format.md, `role`). The resolver never maps a movable target to a
/// stationary-only category by similarity (text/resolver.hpp).
enum class CategoryRole : std::uint8_t {
  both,        ///< movable in some homes or data sets, stationary in others (the default)
  movable,     ///< picked up and left elsewhere: a search target
  stationary,  ///< furniture, fixtures, installed appliances: a graph node
};
/// "both", "movable", "stationary".
const char* to_string(CategoryRole r) noexcept;
/// Inverse of to_string(); false for any other text.
bool parse_category_role(std::string_view s, CategoryRole& out) noexcept;
/// Whether `s` is spelled as a WordNet noun sense, "lemma.n.NN" (lemma lower case, '_' between
/// words): what CategoryKnowledge::wordnet holds.
bool is_sense_name(std::string_view s) noexcept;

/// Knowledge about one category.
struct CategoryKnowledge {
  std::string key;                   ///< normalised name
  std::vector<std::string> aliases;  ///< normalised alternative names
  std::string location;              ///< rooms and surfaces where it is usually found
  std::string usage;                 ///< what it is used for
  /// Movable, stationary or both; absent in files written before the field existed.
  std::optional<CategoryRole> role = std::nullopt;
  /// The WordNet 3.0 noun senses the category stands for ("mouse.n.04"); absent: the resolver
  /// picks them from the category's names and texts; empty: none (never reached via WordNet).
  std::optional<std::vector<std::string>> wordnet = std::nullopt;
  /// Room kinds (csg/room_kind.hpp) where it is usually found, most likely first; empty: not given.
  std::vector<std::string> rooms;
  /// Categories (keys or aliases) it usually rests on, in or at, most likely first; for furniture
  /// and fixtures, what it stands on, is built into or stands next to. Empty: not given.
  std::vector<std::string> receptacles;
  /// The broader category it is a kind of ("saucepan" → "pot"), a key or alias; empty: none.
  std::string kind_of;

  /// role, or `both` when the file does not say.
  CategoryRole effective_role() const noexcept { return role.value_or(CategoryRole::both); }
};

/// Knowledge about an unordered pair of categories (a, b are category keys; a may equal b).
struct PairKnowledge {
  std::string a;
  std::string b;
  std::string geometric;   ///< how the two are usually placed relative to each other
  std::string functional;  ///< how they relate in use
};

/// What to do when a merged category or pair already exists.
enum class MergePolicy {
  error,     ///< Error(invalid) naming the duplicate
  override,  ///< the later entry replaces the earlier one
  keep,      ///< the earlier entry stays (used to fill gaps only)
};

/// Categories and pairs, with lookup by any normalised name or alias.
class KnowledgeBase {
 public:
  /// Reads one file and validates it on its own (pair endpoints must be categories of the file).
  /// Throws Error(io) if unreadable, Error(version) for another format or version, Error(parse)
  /// for a wrong type (`categories.mug.location: expected a string`), Error(invalid) for a key
  /// that is not normalised, a duplicate alias or pair, an empty text or an unknown endpoint.
  static KnowledgeBase load(const std::string& path, const Limits& limits = {});
  /// Reads several files, merges them in order with `policy`, then validates the result (so a
  /// file of pairs may refer to the categories of another file).
  static KnowledgeBase load(
      const std::vector<std::string>& paths, MergePolicy policy = MergePolicy::error, const Limits& limits = {});
  /// How parse() reads a document.
  enum class Reader : std::uint8_t {
    /// simdjson for a document of the form this library writes (no unknown, repeated or null
    /// field), the tree reader for anything else: the same knowledge base, ~4x sooner. A build
    /// without simdjson (io::has_fast_json()) reads every document with the tree reader.
    automatic,
    /// nlohmann's tree walked field by field, the reader that names the field of every error.
    tree,
    /// simdjson alone: Error(parse) "not of the form the fast reader reads" for anything the
    /// automatic reader would hand to the tree reader (to check that a shipped file is fast).
    fast,
  };
  /// Parses a document (no cross-file checks: call validate()); `file` names it in errors. The
  /// readers give the same knowledge base and the same errors (the automatic one leaves every
  /// error to the tree reader).
  static KnowledgeBase parse(std::string_view json_text, const std::string& file, const Limits& limits = {},
      Reader reader = Reader::automatic);

  /// Adds the categories and pairs of `other`. Duplicates follow `policy`; an alias of one that
  /// equals a key or alias of another category is always an Error(invalid).
  void merge(const KnowledgeBase& other, MergePolicy policy = MergePolicy::error);
  /// merge() that takes the entries of `other` instead of copying them.
  void merge(KnowledgeBase&& other, MergePolicy policy = MergePolicy::error);
  /// Adds or (per policy) replaces one category; its key and aliases are normalised first.
  void add_category(CategoryKnowledge c, MergePolicy policy = MergePolicy::error);
  /// Adds or (per policy) replaces one pair; a and b are resolved to category keys if known.
  void add_pair(PairKnowledge p, MergePolicy policy = MergePolicy::error);

  /// Checks that every pair's endpoints, every receptacle and every kind_of are categories and
  /// that no kind_of chain loops; Error(invalid) naming the pair or the field.
  void validate() const;

  /// The document (format, version, provenance, categories in insertion order, pairs).
  std::string to_json() const;
  /// to_json() written atomically.
  void save(const std::string& path) const;

  bool has_category(std::string_view name) const { return find_category(name) != nullptr; }
  /// The category whose key or alias is normalize_name(name), or nullptr.
  const CategoryKnowledge* find_category(std::string_view name) const;
  /// find_category() or Error(invalid) "unknown category".
  const CategoryKnowledge& get_category(std::string_view name) const;
  /// The key `name` resolves to.
  std::optional<std::string> resolve(std::string_view name) const;
  /// The pair of the categories `a` and `b` in either order (names resolved as above), or nullptr.
  const PairKnowledge* find_pair(std::string_view a, std::string_view b) const;
  /// The kind_of chain of `name`'s category, nearest first ("saucepan" → pot, cookware, ...),
  /// as keys, without the category itself; empty for an unknown name.
  std::vector<std::string> kinds_of(std::string_view name) const;

  const std::vector<CategoryKnowledge>& categories() const noexcept { return categories_; }
  const std::vector<PairKnowledge>& pairs() const noexcept { return pairs_; }
  const std::string& provenance() const noexcept { return provenance_; }
  void set_provenance(std::string p) { provenance_ = std::move(p); }
  /// Where the entries came from (the loaded files, for messages).
  const std::string& source() const noexcept { return source_; }

 private:
  static std::string pair_key(const std::string& a, const std::string& b);
  static KnowledgeBase parse_tree(std::string_view json_text, const std::string& file, const Limits& limits);
  // Nothing for a document it does not accept (src/text/knowledge_fast.cpp). `readable`: bytes
  // from json_text.data() that may be read (parsed in place with 64 to spare, else copied).
  static std::optional<KnowledgeBase> parse_fast(
      std::string_view json_text, const std::string& file, const Limits& limits, std::size_t readable = 0);
  static KnowledgeBase load_one(const std::string& path, const Limits& limits);
  void add_category_at(CategoryKnowledge c, MergePolicy policy, const std::string& file, const std::string& field);
  void add_pair_at(PairKnowledge p, MergePolicy policy, const std::string& file, const std::string& field);
  void relink();  // re-resolve pair endpoints once all categories are known
  const CategoryKnowledge* find_normalised(std::string_view name) const;
  std::string provenance_;
  std::string source_;
  std::vector<CategoryKnowledge> categories_;
  std::vector<PairKnowledge> pairs_;
  std::unordered_map<std::string, std::size_t> names_;  // key or alias -> category index
  std::unordered_map<std::string, std::size_t> pair_index_;
};

/// The importers' category rule (io/roles.hpp) from a knowledge base: the role of the category a
/// name resolves to when its entry has one, else io::default_category_role(name). Keeps `kb` alive;
/// safe to call from several threads.
io::CategoryRole category_role(std::shared_ptr<const KnowledgeBase> kb);

}  // namespace csg::text
