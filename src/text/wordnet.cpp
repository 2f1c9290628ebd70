#include "csg/text/wordnet.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>
#include <unordered_set>

#include "csg/error.hpp"
#include "csg/io/files.hpp"
#include "csg/io/json.hpp"
#include "csg/words.hpp"

namespace csg::text {

namespace {

constexpr std::size_t kMaxPathLength = 100;
constexpr std::size_t kMaxPaths = 1000;
// A synset line lists at most 255 words (2 hex digits) and 999 pointers (3 digits); a real
// line is under 20 KB, so anything longer is a damaged file, not a reason to read on.
constexpr std::size_t kMaxLineBytes = 1 << 20;
// noun.exc: WordNet 3.0's is 36 KB, its longest line under 100 bytes.
constexpr std::uint64_t kMaxExceptionFileBytes = std::uint64_t{4} << 20;
constexpr std::size_t kMaxExceptionLineBytes = 4096;
constexpr std::size_t kMaxBaseForms = 64;  // per inflected form (WordNet 3.0: at most 3)

std::string line_field(const std::string& where, const char* what) { return where + "." + what; }

// Space-separated fields of a line, without allocating.
class Fields {
 public:
  explicit Fields(std::string_view s) : s_(s) {}
  bool next(std::string_view& out) {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
    if (pos_ >= s_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && s_[pos_] != ' ') ++pos_;
    out = s_.substr(b, pos_ - b);
    return true;
  }
  std::string_view rest() const { return pos_ < s_.size() ? s_.substr(pos_) : std::string_view(); }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

template <class T>
bool parse_number(std::string_view s, T& out, int base = 10) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string trim(std::string_view s) { return std::string(trim_space(s)); }

std::string lower_key(std::string_view s) {
  std::string k(s);
  for (char& c : k) {
    if (c == ' ')
      c = '_';
    else if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
  }
  return k;
}

std::string offset_name(std::uint32_t offset) {
  std::string s = std::to_string(offset);
  return std::string(s.size() < 8 ? 8 - s.size() : 0, '0') + s;
}

}  // namespace

// ---- line parsers ------------------------------------------------------------------------

WordNetIndexEntry parse_wordnet_index_line(std::string_view line, const std::string& file, const std::string& line_no) {
  WordNetIndexEntry e;
  Fields f(line);
  std::string_view tok;
  auto need = [&](const char* what) {
    if (!f.next(tok)) throw Error(ErrorCode::parse, file, line_field(line_no, what), "missing (truncated index line)");
    return tok;
  };
  auto count = [&](const char* what, std::uint32_t max) {
    std::uint32_t n = 0;
    const std::string_view t = need(what);
    if (!parse_number(t, n) || n > max)
      throw Error(ErrorCode::parse, file, line_field(line_no, what),
          "expected a count up to " + std::to_string(max) + ", got '" + std::string(t.substr(0, 40)) + "'");
    return n;
  };
  e.lemma = std::string(need("lemma"));
  const std::string_view pos = need("pos");
  if (pos.size() != 1 || std::string_view("nvasr").find(pos[0]) == std::string_view::npos)
    throw Error(ErrorCode::parse, file, line_field(line_no, "pos"),
        "expected n, v, a, s or r, got '" + std::string(pos.substr(0, 8)) + "'");
  e.pos = pos[0];
  const std::uint32_t synsets = count("synset_cnt", 10'000);
  const std::uint32_t pointers = count("p_cnt", 100);
  for (std::uint32_t i = 0; i < pointers; ++i) e.pointer_symbols.emplace_back(need("ptr_symbol"));
  const std::uint32_t senses = count("sense_cnt", 10'000);
  if (senses != synsets)
    throw Error(ErrorCode::parse, file, line_field(line_no, "sense_cnt"),
        "sense_cnt " + std::to_string(senses) + " differs from synset_cnt " + std::to_string(synsets));
  e.tagged_senses = count("tagsense_cnt", synsets);
  e.offsets.reserve(synsets);
  for (std::uint32_t i = 0; i < synsets; ++i) {
    std::uint32_t off = 0;
    const std::string_view t = need("synset_offset");
    if (t.size() != 8 || !parse_number(t, off))
      throw Error(ErrorCode::parse, file, line_field(line_no, "synset_offset"),
          "expected an 8-digit byte offset, got '" + std::string(t.substr(0, 40)) + "'");
    e.offsets.push_back(off);
  }
  return e;
}

Synset parse_wordnet_data_line(std::string_view line, const std::string& file) {
  Synset s;
  const std::size_t bar = line.find('|');
  Fields f(bar == std::string_view::npos ? line : line.substr(0, bar));
  std::string_view tok;
  std::string where = "synset";
  auto fail = [&](const std::string& field, const std::string& problem) -> void {
    throw Error(ErrorCode::parse, file, where + "." + field, problem);
  };
  auto need = [&](const char* what) {
    if (!f.next(tok)) fail(what, "missing (truncated data line)");
    return tok;
  };
  const std::string_view off = need("synset_offset");
  if (off.size() != 8 || !parse_number(off, s.offset)) fail("synset_offset", "expected an 8-digit byte offset");
  where = "synset " + std::string(off);
  if (!parse_number(need("lex_filenum"), s.lex_filenum) || s.lex_filenum < 0 || s.lex_filenum > 99)
    fail("lex_filenum", "expected a two-digit number");
  const std::string_view type = need("ss_type");
  if (type.size() != 1 || std::string_view("nvasr").find(type[0]) == std::string_view::npos)
    fail("ss_type", "expected n, v, a, s or r");
  s.type = type[0];
  unsigned words = 0;
  if (!parse_number(need("w_cnt"), words, 16) || words == 0 || words > 255)
    fail("w_cnt", "expected a hexadecimal count of 1 to ff");
  s.words.reserve(words);
  for (unsigned i = 0; i < words; ++i) {
    s.words.emplace_back(need("word"));
    unsigned lex_id = 0;
    if (!parse_number(need("lex_id"), lex_id, 16)) fail("lex_id", "expected a hexadecimal digit");
  }
  unsigned pointers = 0;
  if (!parse_number(need("p_cnt"), pointers) || pointers > 999) fail("p_cnt", "expected a count of 0 to 999");
  s.pointers.reserve(pointers);
  for (unsigned i = 0; i < pointers; ++i) {
    WordNetPointer p;
    p.symbol = std::string(need("pointer_symbol"));
    const std::string_view po = need("pointer offset");
    if (po.size() != 8 || !parse_number(po, p.offset))
      fail("pointers[" + std::to_string(i) + "]", "expected an 8-digit synset offset");
    const std::string_view pp = need("pointer pos");
    if (pp.size() != 1 || std::string_view("nvasr").find(pp[0]) == std::string_view::npos)
      fail("pointers[" + std::to_string(i) + "].pos", "expected n, v, a, s or r");
    p.pos = pp[0];
    const std::string_view st = need("source/target");
    unsigned v = 0;
    if (st.size() != 4 || !parse_number(st, v, 16))
      fail("pointers[" + std::to_string(i) + "].source_target", "expected four hexadecimal digits");
    p.source = static_cast<std::uint16_t>(v >> 8);
    p.target = static_cast<std::uint16_t>(v & 0xff);
    s.pointers.push_back(std::move(p));
  }
  // Verb lines carry sentence frames between the pointers and the gloss; nouns do not.
  if (s.type == 'v' && f.next(tok)) {
    unsigned frames = 0;
    if (!parse_number(tok, frames) || frames > 99) fail("f_cnt", "expected a two-digit frame count");
    for (unsigned i = 0; i < 3 * frames; ++i) need("frame");
  }
  if (f.next(tok)) fail("gloss", "unexpected '" + std::string(tok.substr(0, 40)) + "' before the gloss");
  if (bar == std::string_view::npos) fail("gloss", "missing (no '|')");
  s.gloss = trim(line.substr(bar + 1));
  return s;
}

std::pair<std::string, std::vector<std::string>> parse_wordnet_exception_line(
    std::string_view line, const std::string& file, const std::string& line_no) {
  Fields f(line);
  std::string_view tok;
  std::pair<std::string, std::vector<std::string>> r;
  if (!f.next(tok)) throw Error(ErrorCode::parse, file, line_field(line_no, "inflected form"), "empty line");
  r.first = std::string(tok);
  while (f.next(tok)) r.second.emplace_back(tok);
  if (r.second.empty())
    throw Error(
        ErrorCode::parse, file, line_field(line_no, "base form"), "'" + r.first.substr(0, 40) + "' has no base form");
  return r;
}

std::string Synset::definition() const {
  // Examples follow the definition as `; "..."`; a definition may itself contain ';'.
  const std::size_t q = gloss.find("; \"");
  std::string d = trim(q == std::string::npos ? std::string_view(gloss) : std::string_view(gloss).substr(0, q));
  if (d.size() >= 2 && d.front() == '"') d.clear();  // a gloss that is only an example
  return d;
}

std::vector<std::uint32_t> Synset::hypernyms() const {
  std::vector<std::uint32_t> h;
  for (const auto& p : pointers)
    if ((p.symbol == "@" || p.symbol == "@i") && p.pos == 'n') h.push_back(p.offset);
  return h;
}

// ---- the mapped files --------------------------------------------------------------------

struct WordNet::Mapped {
  std::string path;
  const char* data = nullptr;
  std::size_t size = 0;
  Mapped(std::string file, const Limits& limits) : path(std::move(file)) {
    io::require_regular_file(path);  // a FIFO is refused, not waited on
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw Error(ErrorCode::io, path, "", std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw Error(ErrorCode::io, path, "", "not a regular file");
    }
    size = static_cast<std::size_t>(st.st_size);
    if (size > limits.max_file_bytes) {
      ::close(fd);
      throw Error(ErrorCode::limit, path, "",
          "file of " + std::to_string(size) + " bytes (limit " + std::to_string(limits.max_file_bytes) + ")");
    }
    if (size == 0) {
      ::close(fd);
      throw Error(ErrorCode::parse, path, "", "empty file");
    }
    void* m = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (m == MAP_FAILED) throw Error(ErrorCode::io, path, "", std::string("cannot map: ") + std::strerror(errno));
    data = static_cast<const char*>(m);
  }
  ~Mapped() {
    if (data) ::munmap(const_cast<char*>(data), size);
  }
  Mapped(const Mapped&) = delete;
  Mapped& operator=(const Mapped&) = delete;
  std::string_view view() const { return {data, size}; }
  // The line that starts at `begin` (without its '\n').
  std::string_view line_at(std::size_t begin) const {
    const std::string_view v = view();
    const std::size_t e = v.find('\n', begin);
    return v.substr(begin, (e == std::string_view::npos ? v.size() : e) - begin);
  }
};

WordNet::~WordNet() = default;

std::shared_ptr<const WordNet> WordNet::open(const std::string& dir, const Limits& limits) {
  std::shared_ptr<WordNet> wn(new WordNet());
  wn->dir_ = dir;
  const std::string index_path = dir + "/index.noun";
  wn->index_ = std::make_unique<Mapped>(index_path, limits);
  wn->data_ = std::make_unique<Mapped>(dir + "/data.noun", limits);
  // Both files open with a licence header whose lines start with two spaces (so that they sort
  // before every lemma); it names the database.
  const std::string_view iv = wn->index_->view();
  std::size_t pos = 0;
  bool named = false;
  while (pos < iv.size() && iv[pos] == ' ') {
    const std::string_view l = wn->index_->line_at(pos);
    named = named || l.find("WordNet") != std::string_view::npos;
    pos += l.size() + 1;
  }
  if (!named)
    throw Error(ErrorCode::version, index_path, "header",
        "not a WordNet index (no licence header naming WordNet); expected the WordNet 3.0 database files");
  wn->index_begin_ = std::min(pos, iv.size());
  // A file cut short would make every lemma after the cut unknown, and the first sense the
  // knowledge base pins would be blamed: check that both files end with a whole line, and that
  // the index's last line reads and points inside data.noun.
  const std::string data_path = dir + "/data.noun";
  for (const Mapped* m : {wn->index_.get(), wn->data_.get()})
    if (m->view().back() != '\n')
      throw Error(ErrorCode::parse, m->path, "end of file",
          "the last line has no end (the file is truncated?); expected the WordNet 3.0 database files");
  if (wn->index_begin_ < iv.size()) {
    std::size_t last = iv.size() - 1;
    while (last > wn->index_begin_ && iv[last - 1] != '\n') --last;
    const std::string_view l = wn->index_->line_at(last);
    if (l.size() > kMaxLineBytes)
      throw Error(ErrorCode::parse, index_path, "line at byte " + std::to_string(last), "line too long");
    const WordNetIndexEntry e = parse_wordnet_index_line(l, index_path, "line at byte " + std::to_string(last));
    for (const std::uint32_t off : e.offsets)
      if (off >= wn->data_->size)
        throw Error(ErrorCode::parse, index_path, "line at byte " + std::to_string(last) + ".synset_offset",
            "offset " + std::to_string(off) + " is beyond the end of " + data_path + " (" +
                std::to_string(wn->data_->size) + " bytes): a truncated or mismatched data.noun");
  }

  const std::string exc_path = dir + "/noun.exc";
  // WordNet 3.0's noun.exc is 36 KB of 2,054 short lines; far larger is no exception list, and
  // parsing it would cost tens of times its size in memory.
  if (const std::uint64_t bytes = io::regular_file_size(exc_path); bytes > kMaxExceptionFileBytes)
    throw Error(ErrorCode::limit, exc_path, "",
        "file of " + std::to_string(bytes) + " bytes; a WordNet exception list is far smaller (limit " +
            std::to_string(kMaxExceptionFileBytes) + " bytes)");
  const std::string exc = io::read_file(exc_path, limits);
  std::size_t line_no = 0;
  for (std::size_t b = 0; b < exc.size();) {
    std::size_t e = exc.find('\n', b);
    if (e == std::string::npos) e = exc.size();
    ++line_no;
    const std::string_view l = std::string_view(exc).substr(b, e - b);
    if (l.size() > kMaxExceptionLineBytes)
      throw Error(ErrorCode::parse, exc_path, "line " + std::to_string(line_no),
          "line of " + std::to_string(l.size()) + " bytes; an exception line is a word and its base forms (limit " +
              std::to_string(kMaxExceptionLineBytes) + " bytes)");
    if (l.find_first_not_of(" \r") != std::string_view::npos) {
      auto [form, bases] = parse_wordnet_exception_line(l, exc_path, "line " + std::to_string(line_no));
      auto& v = wn->exceptions_[form];
      for (auto& b2 : bases)
        if (std::find(v.begin(), v.end(), b2) == v.end()) v.push_back(std::move(b2));
      if (v.size() > kMaxBaseForms)
        throw Error(ErrorCode::parse, exc_path, "line " + std::to_string(line_no),
            "'" + form.substr(0, 40) + "' has more than " + std::to_string(kMaxBaseForms) +
                " base forms; not a WordNet exception list");
    }
    b = e + 1;
  }
  return wn;
}

std::optional<WordNetIndexEntry> WordNet::index(std::string_view lemma) const {
  const std::string key = lower_key(lemma);
  if (key.empty() || key.find_first_of("\n") != std::string::npos) return std::nullopt;
  const std::string_view v = index_->view();
  // Lines are sorted by lemma in byte order (wndb: "alphabetized"); bisect on byte offsets and
  // widen each probe to its whole line.
  std::size_t lo = index_begin_, hi = v.size();
  while (lo < hi) {
    std::size_t s = lo + (hi - lo) / 2;
    while (s > lo && v[s - 1] != '\n') --s;
    const std::string_view l = index_->line_at(s);
    if (l.size() > kMaxLineBytes)
      throw Error(ErrorCode::parse, index_->path, "line at byte " + std::to_string(s), "line too long");
    const std::string_view k = l.substr(0, l.find(' '));
    const int c = k.compare(key);
    if (c == 0) return parse_wordnet_index_line(l, index_->path, "line at byte " + std::to_string(s));
    if (c < 0)
      lo = s + l.size() + 1;
    else
      hi = s;
  }
  return std::nullopt;
}

std::vector<std::string> WordNet::lemmas(std::string_view phrase) const {
  // Words of the phrase, lower case, whatever separated them.
  std::vector<std::string> words;
  std::string cur;
  for (char c : phrase) {
    if (c == ' ' || c == '_' || c == '-' || c == '\t') {
      if (!cur.empty()) words.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    }
  }
  if (!cur.empty()) words.push_back(std::move(cur));
  std::vector<std::string> out;
  if (words.empty()) return out;
  auto add = [&](const std::string& lemma) {
    if (std::find(out.begin(), out.end(), lemma) == out.end() && index(lemma)) out.push_back(lemma);
  };
  // The last word carries a noun phrase's inflection ("pressure cookers").
  auto inflections = [&](const std::string& w) {
    std::vector<std::string> bases{w};
    if (auto it = exceptions_.find(w); it != exceptions_.end())
      for (const auto& b : it->second) bases.push_back(b);
    static const std::pair<const char*, const char*> rules[] = {{"s", ""}, {"ses", "s"}, {"xes", "x"}, {"zes", "z"},
        {"ches", "ch"}, {"shes", "sh"}, {"men", "man"}, {"ies", "y"}};
    for (const auto& [suffix, repl] : rules) {
      const std::string_view sfx(suffix);
      if (w.size() <= sfx.size() || !w.ends_with(sfx)) continue;
      if (sfx == "s" && w.ends_with("ss")) continue;  // "glass" is no plural of "glas"
      bases.push_back(w.substr(0, w.size() - sfx.size()) + repl);
    }
    return bases;
  };
  auto joined = [&](const std::vector<std::string>& ws, const char* sep) {
    std::string s;
    for (std::size_t i = 0; i < ws.size(); ++i) s += (i ? sep : "") + ws[i];
    return s;
  };
  add(joined(words, "_"));
  // Collocations with an irregular plural inside ("attorneys_general") are listed whole.
  if (auto it = exceptions_.find(joined(words, "_")); it != exceptions_.end())
    for (const auto& b : it->second) add(b);
  const std::vector<std::string> last = inflections(words.back());
  for (const char* sep : {"_", "-", ""}) {
    if (*sep != '_' && words.size() < 2) break;
    for (const auto& b : last) {
      std::vector<std::string> ws = words;
      ws.back() = b;
      add(joined(ws, sep));
    }
  }
  return out;
}

std::vector<std::uint32_t> WordNet::senses(std::string_view phrase) const {
  std::vector<std::uint32_t> out;
  for (const auto& l : lemmas(phrase))
    if (auto e = index(l))
      for (std::uint32_t o : e->offsets)
        if (std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
  return out;
}

Synset WordNet::synset(std::uint32_t offset) const {
  const std::string_view v = data_->view();
  if (offset >= v.size() || (offset > 0 && v[offset - 1] != '\n'))
    throw Error(
        ErrorCode::parse, data_->path, "synset " + offset_name(offset), "no synset line starts at this byte offset");
  const std::string_view l = data_->line_at(offset);
  if (l.size() > kMaxLineBytes)
    throw Error(ErrorCode::parse, data_->path, "synset " + offset_name(offset), "line too long");
  Synset s = parse_wordnet_data_line(l, data_->path);
  if (s.offset != offset)
    throw Error(ErrorCode::parse, data_->path, "synset " + offset_name(offset),
        "the line at this offset says it is synset " + offset_name(s.offset) + " (index and data files disagree)");
  return s;
}

std::vector<std::vector<std::uint32_t>> WordNet::hypernym_paths(std::uint32_t offset) const {
  // Depth-first upwards; each synset's hypernyms are read once per call.
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> up;
  auto parents = [&](std::uint32_t o) -> const std::vector<std::uint32_t>& {
    auto it = up.find(o);
    if (it == up.end()) it = up.emplace(o, synset(o).hypernyms()).first;
    return it->second;
  };
  std::vector<std::vector<std::uint32_t>> paths;
  std::vector<std::uint32_t> stack{offset};  // current path, leaf first
  auto walk = [&](auto&& self) -> void {
    const std::uint32_t top = stack.back();
    const auto ps = parents(top);  // copy: `up` may rehash during recursion
    if (ps.empty()) {
      if (paths.size() >= kMaxPaths)
        throw Error(ErrorCode::limit, data_->path, "synset " + offset_name(offset), "more than 1000 hypernym paths");
      paths.emplace_back(stack.rbegin(), stack.rend());
      return;
    }
    for (std::uint32_t p : ps) {
      if (std::find(stack.begin(), stack.end(), p) != stack.end())
        throw Error(ErrorCode::invalid, data_->path, "synset " + offset_name(top),
            "hypernym cycle through synset " + offset_name(p));
      if (stack.size() >= kMaxPathLength)
        throw Error(
            ErrorCode::invalid, data_->path, "synset " + offset_name(offset), "hypernym path longer than 100 synsets");
      stack.push_back(p);
      self(self);
      stack.pop_back();
    }
  };
  walk(walk);
  return paths;
}

std::string WordNet::sense_name(std::uint32_t offset) const {
  const Synset s = synset(offset);
  const std::string word = lower_key(s.words.front());
  // Adjective-like markers such as "(a)" never occur in nouns, but a damaged line may have them.
  const std::string lemma = word.substr(0, word.find('('));
  std::size_t n = 0;
  if (auto e = index(lemma)) {
    const auto it = std::find(e->offsets.begin(), e->offsets.end(), offset);
    if (it != e->offsets.end()) n = static_cast<std::size_t>(it - e->offsets.begin()) + 1;
  }
  std::string num = std::to_string(n);
  if (num.size() < 2) num = "0" + num;
  return lemma + ".n." + num;
}

std::optional<std::uint32_t> WordNet::find_sense(std::string_view name) const {
  const std::size_t dot = name.rfind(".n.");
  if (dot == std::string_view::npos || dot == 0) return std::nullopt;
  unsigned n = 0;
  if (!parse_number(name.substr(dot + 3), n) || n == 0) return std::nullopt;
  const auto e = index(name.substr(0, dot));
  if (!e || n > e->offsets.size()) return std::nullopt;
  return e->offsets[n - 1];
}

// ---- similarities ------------------------------------------------------------------------

namespace {
std::size_t common_prefix(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) noexcept {
  std::size_t c = 0;
  while (c < a.size() && c < b.size() && a[c] == b[c]) ++c;
  return c;
}
}  // namespace

double wu_palmer(
    const std::vector<std::vector<std::uint32_t>>& pa, const std::vector<std::vector<std::uint32_t>>& pb) noexcept {
  double best = 0;
  for (const auto& a : pa)
    for (const auto& b : pb) {
      if (a.empty() || b.empty()) continue;
      const std::size_t c = common_prefix(a, b);
      best = std::max(best, 2.0 * static_cast<double>(c) / static_cast<double>(a.size() + b.size()));
    }
  return best;
}

double path_similarity(
    const std::vector<std::vector<std::uint32_t>>& pa, const std::vector<std::vector<std::uint32_t>>& pb) noexcept {
  // The shortest route between a and b through a common ancestor x: (depth(a) - depth(x)) +
  // (depth(b) - depth(x)), minimised over every ancestor x both paths contain.
  std::size_t best = static_cast<std::size_t>(-1);
  for (const auto& a : pa)
    for (const auto& b : pb)
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
          if (a[i] == b[j]) best = std::min(best, (a.size() - 1 - i) + (b.size() - 1 - j));
  return best == static_cast<std::size_t>(-1) ? 0.0 : 1.0 / (1.0 + static_cast<double>(best));
}

// ---- locating the database ---------------------------------------------------------------

std::optional<std::string> locate_wordnet(
    const std::string& explicit_dir, const std::vector<std::string>& search_dirs) {
  namespace fs = std::filesystem;
  auto has_db = [](const fs::path& d) {
    std::error_code ec;
    return fs::is_regular_file(d / "index.noun", ec) && fs::is_regular_file(d / "data.noun", ec);
  };
  auto required = [&](const std::string& dir, const char* from) -> std::string {
    if (!has_db(dir))
      throw Error(ErrorCode::io, dir, from,
          "no WordNet database here (index.noun and data.noun of WordNet 3.0; Debian package wordnet-base)");
    return dir;
  };
  if (!explicit_dir.empty()) return required(explicit_dir, "--wordnet");
  if (const char* env = std::getenv("CSG_WORDNET_DIR"); env != nullptr && *env != '\0') {
    if (std::string_view(env) == "none") return std::nullopt;
    return required(env, "CSG_WORDNET_DIR");
  }
  std::vector<fs::path> dirs;
  for (const auto& d : search_dirs) dirs.push_back(fs::path(d) / "wordnet");
  dirs.emplace_back("/usr/share/wordnet");
  dirs.emplace_back("/usr/local/share/wordnet");
  for (const auto& d : dirs)
    if (has_db(d)) return d.string();
  return std::nullopt;
}

}  // namespace csg::text
