// The line reader under every JSON Lines input (io::LineReader), on plain text and on gzip streams
// of several members. The input is a little program: byte 0 picks the mode, the rest is text cut
// into members at 0xFF bytes.
//   mode % 4 == 0: the text as a plain .jsonl
//   mode % 4 == 1: every member gzip-compressed, concatenated (.jsonl.gz): the lines must be
//                  exactly those of the concatenated text (an oracle)
//   mode % 4 == 2: as 1, then the last member cut short or followed by bytes that are no member:
//                  the lines read are a prefix of the text's, then Error(parse)
//   mode % 4 == 3: one line made long (the text repeated up to ~256 KiB, no newline) before the
//                  rest: linear, and the line limit (64 KiB here) is Error(limit)
// Bits 2-7 of the mode vary the compression level and where a cut falls.
#include <zlib.h>

#include <vector>

#include "csg/io/lines.hpp"
#include "fuzz_common.hpp"

namespace {

std::string gzip(std::string_view text, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) csg::fuzz::finding("deflateInit2");
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) csg::fuzz::finding("deflate");
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// The lines LineReader must give for `text`: split at '\n', a final "\r" dropped, no empty last line.
std::vector<std::string> expected_lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    const bool last = e == std::string_view::npos;
    if (last) e = text.size();
    std::string line(text.substr(b, e - b));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(std::move(line));
    b = e + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const unsigned mode = data[0];
  const std::string_view in = csg::fuzz::bytes(data + 1, size - 1);
  std::vector<std::string_view> members;
  for (std::size_t b = 0;;) {
    const std::size_t e = in.find('\xff', b);
    members.push_back(in.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  std::string text;
  for (const auto m : members) text += m;
  const int level = static_cast<int>((mode >> 2) % 10);
  static const std::filesystem::path dir = csg::fuzz::scratch_dir();
  std::filesystem::path file = dir / "lines.jsonl";
  std::string bytes;
  bool must_fail = false;
  csg::Limits limits;
  limits.max_file_bytes = 1 << 16;  // the line limit
  switch (mode % 4) {
    case 0: bytes = text; break;
    case 1:
    case 2:
      file = dir / "lines.jsonl.gz";
      for (const auto m : members) bytes += gzip(m, level);
      if (mode % 4 == 2) {
        if ((mode >> 6) & 1)
          bytes += std::string("no member here");
        else
          bytes.resize(bytes.size() - 1 - (mode >> 2) % std::min<std::size_t>(bytes.size() - 1, 8));
        must_fail = true;
      }
      break;
    default: {
      std::string long_line;
      while (!text.empty() && long_line.size() < (std::size_t{1} << 18)) long_line += text;
      for (char& c : long_line)
        if (c == '\n') c = ' ';
      text = long_line + "\n" + text;
      bytes = text;
      must_fail = long_line.size() > limits.max_file_bytes;
    }
  }
  csg::fuzz::write_file(file, bytes);
  std::vector<std::string> got;
  bool failed = false;
  try {
    csg::io::LineReader reader(file.string(), limits);
    std::string line;
    while (reader.next(line)) got.push_back(line);
  } catch (const csg::Error& e) {
    failed = true;
    if (e.file().rfind(file.string(), 0) != 0 || e.problem().empty())
      csg::fuzz::finding("error without file or problem:", e.what());
  }
  const std::vector<std::string> want = expected_lines(text);
  if (must_fail && !failed) csg::fuzz::finding("a damaged stream or an over-long line was read without an error");
  // Everything read is a prefix of the text's lines (all of them when nothing failed); a line
  // longer than the limit is refused, never returned.
  if (got.size() > want.size()) csg::fuzz::finding("more lines than the text has");
  for (std::size_t k = 0; k < got.size(); ++k) {
    const bool last_of_cut = failed && k + 1 == got.size();  // a cut member may end mid-line
    if (got[k] != want[k] && !(last_of_cut && want[k].rfind(got[k], 0) == 0))
      csg::fuzz::finding("a line differs from the text's:", std::to_string(k));
    if (got[k].size() > limits.max_file_bytes) csg::fuzz::finding("a line beyond the limit was returned");
  }
  if (!failed && got != want && (mode % 4 == 1 || mode % 4 == 0))
    csg::fuzz::finding("the lines are not the text's lines");
  return 0;
}
