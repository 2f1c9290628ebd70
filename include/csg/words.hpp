#pragma once
/// @file words.hpp
/// Splitting names and sentences into lower-case words: the one rule behind category names,
/// knowledge-base keys and the text encoder's vocabulary (text/tokenize.hpp forwards here), kept
/// in core so that importers can spell categories the way the knowledge base does.
///
/// The rule (also in docs/knowledge-format.md):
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

namespace csg {

/// The words of `text`, in order, by the rule above.
std::vector<std::string> split_words(std::string_view text);

/// The words of `name` joined by single spaces ("TVStand" -> "tv stand", "kitchen_counter" ->
/// "kitchen counter").
std::string words_of(std::string_view name);

/// True when `name` is already in that form (`words_of(name) == name`), without building the
/// words for the common case of lower-case ASCII words: the check behind every key of the
/// knowledge base and the co-occurrence tables, tens of thousands of them at start-up.
bool is_words(std::string_view name);

/// `s` without the ASCII white space (space, \t, \n, \v, \f, \r) at either end: the one trim
/// of the file readers (WordNet, ScanNet and Spark-DSG label files, LLM replies).
std::string_view trim_space(std::string_view s) noexcept;

}  // namespace csg
