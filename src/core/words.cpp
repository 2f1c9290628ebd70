#include "csg/words.hpp"

namespace csg {

namespace {

enum class Kind { sep, upper, lower, digit };

Kind kind_of(unsigned char c) noexcept {
  if (c >= 'A' && c <= 'Z') return Kind::upper;
  if ((c >= 'a' && c <= 'z') || c >= 0x80) return Kind::lower;
  if (c >= '0' && c <= '9') return Kind::digit;
  return Kind::sep;
}

bool is_letter(Kind k) noexcept { return k == Kind::upper || k == Kind::lower; }

// "CDs", "TVs": a lone lower-case 's' ending a word after capitals is a plural, not a new word.
bool plural_s(std::string_view text, std::size_t i) noexcept {
  return text[i] == 's' && (i + 1 == text.size() || kind_of(static_cast<unsigned char>(text[i + 1])) != Kind::lower);
}

char lower(unsigned char c) noexcept { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); }

}  // namespace

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  const std::size_t n = text.size();
  auto flush = [&] {
    if (!cur.empty()) out.push_back(std::move(cur));
    cur.clear();
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const Kind k = kind_of(c);
    if (k == Kind::sep) {
      flush();
      // A possessive "'s" (followed by a non-word character) carries no meaning of its own.
      if (c == '\'' && i > 0 && kind_of(static_cast<unsigned char>(text[i - 1])) != Kind::sep && i + 1 < n &&
          (text[i + 1] == 's' || text[i + 1] == 'S') &&
          (i + 2 == n || kind_of(static_cast<unsigned char>(text[i + 2])) == Kind::sep))
        ++i;
      continue;
    }
    if (!cur.empty()) {
      const Kind prev = kind_of(static_cast<unsigned char>(text[i - 1]));
      bool split = false;
      if (is_letter(prev) != is_letter(k)) {
        split = true;  // letters <-> digits
      } else if (prev == Kind::lower && k == Kind::upper) {
        split = true;  // camelCase boundary
      } else if (prev == Kind::upper && k == Kind::upper && i + 1 < n &&
                 kind_of(static_cast<unsigned char>(text[i + 1])) == Kind::lower &&
                 static_cast<unsigned char>(text[i + 1]) < 0x80 && !plural_s(text, i + 1)) {
        split = true;  // "TVStand": the last capital of a run starts the next word
      }
      if (split) flush();
    }
    cur.push_back(lower(c));
  }
  flush();
  return out;
}

namespace {

// Lower-case ASCII letters in runs joined by single spaces are their own words: no rule of
// split_words() applies inside such a run. Nearly every name the knowledge base and the count
// tables hold is of this form, and they are normalised tens of thousands of times at start-up.
bool simple_words(std::string_view name) noexcept {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (!((c >= 'a' && c <= 'z') || (c == ' ' && name[i - 1] != ' '))) return false;
  }
  return true;
}

}  // namespace

std::string words_of(std::string_view name) {
  if (simple_words(name)) return std::string(name);
  std::string out;
  for (const auto& w : split_words(name)) {
    if (!out.empty()) out.push_back(' ');
    out += w;
  }
  return out;
}

bool is_words(std::string_view name) { return simple_words(name) || words_of(name) == name; }

std::string_view trim_space(std::string_view s) noexcept {
  constexpr std::string_view kSpace = " \t\n\v\f\r";
  const auto b = s.find_first_not_of(kSpace);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(kSpace) - b + 1);
}

}  // namespace csg
