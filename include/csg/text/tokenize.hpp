#pragma once
/// @file text/tokenize.hpp
/// Splitting names and sentences into the lower-case words the word vectors are keyed by.
///
/// One rule serves category names ("PaperTowelRoll", "kitchen_counter", "Shelf2") and free text
/// ("A mug sits under the coffee machine's spout."), so that a name and the words of a
/// knowledge text meet the same vocabulary. The rule is csg::split_words (csg/words.hpp, in core so
/// that importers spell categories the same way; also in docs/knowledge-format.md):
///  - ASCII letters and digits form words; every other ASCII character (space, '_', '-',
///    punctuation) separates words and is dropped. Bytes >= 0x80 (UTF-8) count as letters.
///  - A word also ends where a lower-case letter is followed by an upper-case one
///    ("CounterTop" -> counter, top), before the last capital of a run of capitals that is
///    followed by a lower-case letter ("TVStand" -> tv, stand), and between letters and digits
///    ("Shelf2" -> shelf, 2). A run of capitals on its own is one word ("CD" -> cd).
///  - The possessive "'s" is dropped ("machine's" -> machine); other apostrophes separate.
///  - Every word is lower-cased.

#include <string>
#include <string_view>
#include <vector>

namespace csg::text {

/// The words of `text`, in order, by the rule above.
std::vector<std::string> tokenize(std::string_view text);

/// The normalised form of a name: its tokens joined by single spaces
/// ("TVStand" -> "tv stand", "kitchen_counter" -> "kitchen counter"). Knowledge-base keys and
/// aliases are normalised names (docs/knowledge-format.md).
std::string normalize_name(std::string_view name);

}  // namespace csg::text
