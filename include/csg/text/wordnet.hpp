#pragma once
/// @file text/wordnet.hpp
/// A reader for the noun part of the WordNet 3.0 database (Princeton's `index.noun`,
/// `data.noun` and `noun.exc`, as installed by Debian's `wordnet-base` in /usr/share/wordnet;
/// format: the wndb(5WN) manual page). It is the offline lexicon behind the target resolver
/// (text/resolver.hpp): lemmas with morphology, noun senses in frequency order, synonyms,
/// hypernym paths and glosses, and the Wu–Palmer and path similarities.
///
/// The database is optional at run time: every caller works without it (locate_wordnet()
/// returns nothing and the resolver skips its WordNet steps). The two large files are
/// memory-mapped and parsed only where a lookup touches them: the index by binary search over
/// its sorted lines, a synset by seeking to its byte offset. Opening reads only noun.exc
/// (38 KB), so it costs about a millisecond. A WordNet object is immutable: its const methods
/// may be called from any number of threads.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csg/limits.hpp"

namespace csg::text {

/// One pointer of a synset (wndb: `pointer_symbol synset_offset pos source/target`).
struct WordNetPointer {
  std::string symbol;        ///< "@" hypernym, "@i" instance hypernym, "~" hyponym, "#p" part holonym, ...
  std::uint32_t offset = 0;  ///< byte offset of the target synset in data.<pos>
  char pos = 'n';            ///< the target's part of speech: n, v, a, s or r
  std::uint16_t source = 0;  ///< source word number (0: the pointer is semantic, between synsets)
  std::uint16_t target = 0;  ///< target word number
};

/// One line of data.noun: a synset.
struct Synset {
  std::uint32_t offset = 0;        ///< its byte offset in data.noun (its identity)
  int lex_filenum = 0;             ///< lexicographer file (lexnames(5WN)); 6 = noun.artifact, 13 = noun.food
  char type = 'n';                 ///< n for every noun synset
  std::vector<std::string> words;  ///< the synonyms as written, '_' between the words of a collocation
  std::vector<WordNetPointer> pointers;
  std::string gloss;  ///< definition and examples as in the file (after "| ")

  /// The gloss without its quoted examples: "a small fireproof dish used for baking and serving".
  std::string definition() const;
  /// The targets of the hypernym ("@") and instance hypernym ("@i") pointers, in file order.
  std::vector<std::uint32_t> hypernyms() const;
};

/// One line of index.noun: a lemma and its senses.
struct WordNetIndexEntry {
  std::string lemma;  ///< lower case, '_' between words
  char pos = 'n';
  std::vector<std::string> pointer_symbols;  ///< the pointer kinds its senses have
  std::uint32_t tagged_senses = 0;           ///< senses ranked by corpus frequency (the first ones)
  std::vector<std::uint32_t> offsets;        ///< synset offsets, sense 1 first
};

/// Parses one index line. Throws Error(parse) naming `file`, `where` (e.g. "line 31") and the field.
WordNetIndexEntry parse_wordnet_index_line(std::string_view line, const std::string& file, const std::string& where);
/// Parses one data line. Throws Error(parse) naming `file`, the synset offset and the field.
Synset parse_wordnet_data_line(std::string_view line, const std::string& file);
/// Parses one exception-list line ("mice mouse"): the inflected form and its base forms.
/// Throws Error(parse) naming `file` and `where`.
std::pair<std::string, std::vector<std::string>> parse_wordnet_exception_line(
    std::string_view line, const std::string& file, const std::string& where);

/// The WordNet noun database of one folder.
class WordNet {
 public:
  /// Opens `dir`/index.noun, data.noun and noun.exc. Throws Error(io) naming the missing or
  /// unreadable file, Error(version) if index.noun does not look like a WordNet index,
  /// Error(parse) for a malformed exception list, Error(limit) beyond `limits.max_file_bytes`.
  static std::shared_ptr<const WordNet> open(const std::string& dir, const Limits& limits = {});

  ~WordNet();
  WordNet(const WordNet&) = delete;
  WordNet& operator=(const WordNet&) = delete;

  /// The folder it was opened from.
  const std::string& directory() const noexcept { return dir_; }

  /// The index entry of an exact lemma (lower case, '_' or ' ' between words), or nothing.
  std::optional<WordNetIndexEntry> index(std::string_view lemma) const;
  /// The lemmas of index.noun a word or phrase can be an inflection of (WordNet's morphology
  /// for nouns): the phrase itself, its noun.exc base forms ("mice" -> "mouse"), and the
  /// detachment rules -s, -ses, -xes, -zes, -ches, -shes, -men, -ies applied to its last
  /// word. Words may be separated by spaces, '_' or '-'; a phrase of several words is also tried
  /// hyphenated ("t shirt" -> "t-shirt") and written as one word ("tooth brush" -> "toothbrush").
  /// In that order, without repeats.
  std::vector<std::string> lemmas(std::string_view phrase) const;
  /// The noun synsets of every lemma of `phrase`, most frequent sense first (the senses of the
  /// first lemma, then those of the next that are new).
  std::vector<std::uint32_t> senses(std::string_view phrase) const;
  /// The synset at `offset`. Throws Error(parse) if no synset starts there or it is malformed.
  Synset synset(std::uint32_t offset) const;
  /// Every hypernym path of a synset, root ("entity") first and the synset itself last,
  /// following hypernym and instance-hypernym pointers. Throws Error(invalid) for a cycle or a
  /// path longer than 100 synsets (a damaged database), Error(limit) beyond 1,000 paths.
  std::vector<std::vector<std::uint32_t>> hypernym_paths(std::uint32_t offset) const;
  /// "pressure_cooker.n.01": the synset's first word and its sense number for that word.
  std::string sense_name(std::uint32_t offset) const;
  /// The synset a sense name ("mouse.n.04", "computer_mouse.n.01") denotes, or nothing.
  std::optional<std::uint32_t> find_sense(std::string_view name) const;

 private:
  struct Mapped;
  WordNet() = default;
  std::string dir_;
  std::unique_ptr<Mapped> index_, data_;
  std::size_t index_begin_ = 0;  // first byte after the licence header
  std::unordered_map<std::string, std::vector<std::string>> exceptions_;
};

/// Wu–Palmer similarity of two synsets given their hypernym paths (as hypernym_paths()
/// returns them): the maximum over path pairs of 2·c / (|p_a| + |p_b|), c the length of the
/// pair's common prefix (the depth of their deepest common ancestor, root = 1). 1 for the
/// same synset, 0 when the paths share no root. Symmetric.
double wu_palmer(const std::vector<std::vector<std::uint32_t>>& paths_a,
    const std::vector<std::vector<std::uint32_t>>& paths_b) noexcept;
/// Path similarity 1 / (1 + d), d the fewest hypernym / hyponym links between the two synsets
/// through a common ancestor; 0 when they have none.
double path_similarity(const std::vector<std::vector<std::uint32_t>>& paths_a,
    const std::vector<std::vector<std::uint32_t>>& paths_b) noexcept;

/// Where the WordNet database is: `explicit_dir` if not empty (which must then hold it, else
/// Error(io) naming it), else $CSG_WORDNET_DIR if set (the same), else the first of
/// `search_dirs` + "/wordnet", /usr/share/wordnet and /usr/local/share/wordnet that has
/// index.noun and data.noun; nothing if none does. $CSG_WORDNET_DIR=none disables the search.
std::optional<std::string> locate_wordnet(
    const std::string& explicit_dir = {}, const std::vector<std::string>& search_dirs = {});

}  // namespace csg::text
