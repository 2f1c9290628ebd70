// WordNet database files (wndb(5WN)): the index / data / exception line parsers, and a whole
// database (index.noun, data.noun and noun.exc separated by lines "----") opened from a scratch
// folder and walked: lookups with morphology, synsets at the index's offsets, hypernym paths and
// similarities. A damaged database must give a csg::Error, never a crash or a hang.
#include <string>
#include <vector>

#include "csg/text/wordnet.hpp"
#include "fuzz_common.hpp"

namespace {

std::vector<std::string> split(std::string_view s, std::string_view sep) {
  std::vector<std::string> parts;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = s.find(sep, b);
    parts.emplace_back(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) return parts;
    b = e + sep.size();
  }
}

void lines(std::string_view text) {
  std::size_t n = 0;
  for (const std::string& line : split(text, "\n")) {
    const std::string where = "line " + std::to_string(++n);
    csg::fuzz::guarded([&] { csg::text::parse_wordnet_index_line(line, "fuzz-index", where); });
    csg::fuzz::guarded([&] {
      const auto s = csg::text::parse_wordnet_data_line(line, "fuzz-data");
      (void)s.definition();
      (void)s.hypernyms();
    });
    csg::fuzz::guarded([&] { csg::text::parse_wordnet_exception_line(line, "fuzz-exc", where); });
  }
}

void database(const std::vector<std::string>& parts) {
  const auto dir = csg::fuzz::scratch_dir() / "wordnet";
  std::filesystem::create_directories(dir);
  csg::fuzz::write_file(dir / "index.noun", parts[0]);
  csg::fuzz::write_file(dir / "data.noun", parts[1]);
  csg::fuzz::write_file(dir / "noun.exc", parts.size() > 2 ? parts[2] : "");
  csg::fuzz::guarded([&] {
    const auto wn = csg::text::WordNet::open(dir.string());
    std::vector<std::vector<std::vector<std::uint32_t>>> paths;
    // Every lemma the index names, as written and inflected.
    for (const std::string& line : split(parts[0], "\n")) {
      if (line.empty() || line[0] == ' ') continue;
      const std::string lemma = line.substr(0, line.find(' '));
      for (const std::string& form : {lemma, lemma + "s", lemma + "es"}) {
        for (const auto& l : wn->lemmas(form)) (void)wn->index(l);
        for (std::uint32_t o : wn->senses(form)) {
          csg::fuzz::guarded([&] {
            const auto s = wn->synset(o);
            (void)wn->sense_name(o);
            if (paths.size() < 16) paths.push_back(wn->hypernym_paths(o));
            for (const auto& w : s.words) (void)wn->find_sense(w + ".n.01");
          });
        }
      }
    }
    for (std::size_t i = 0; i + 1 < paths.size(); ++i) {
      const double w = csg::text::wu_palmer(paths[i], paths[i + 1]);
      const double p = csg::text::path_similarity(paths[i], paths[i + 1]);
      if (!(w >= 0.0 && w <= 1.0) || !(p >= 0.0 && p <= 1.0)) csg::fuzz::finding("similarity outside [0, 1]");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = csg::fuzz::bytes(data, size);
  const auto parts = split(in, "\n----\n");
  if (parts.size() >= 2)
    database(parts);
  else
    lines(in);
  return 0;
}
