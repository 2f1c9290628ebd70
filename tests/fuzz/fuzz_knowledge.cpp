// Knowledge base documents (csg-knowledge): parse, validate, and to_json -> parse again; the
// automatic reader (simdjson for the usual form) gives what the tree reader gives, error or not.
#include "csg/text/knowledge.hpp"
#include "fuzz_common.hpp"

namespace {
std::string outcome(std::string_view text, csg::text::KnowledgeBase::Reader reader) {
  try {
    return "ok " + csg::text::KnowledgeBase::parse(text, "fuzz-kb.json", {}, reader).to_json();
  } catch (const csg::Error& e) {
    return "error " + std::string(e.what());
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = csg::fuzz::bytes(data, size);
  if (outcome(text, csg::text::KnowledgeBase::Reader::automatic) !=
      outcome(text, csg::text::KnowledgeBase::Reader::tree))
    csg::fuzz::finding("the fast knowledge reader and the tree reader disagree");
  return csg::fuzz::guarded([&] {
    const auto kb = csg::text::KnowledgeBase::parse(text, "fuzz-kb.json");
    kb.validate();
    try {
      const auto again = csg::text::KnowledgeBase::parse(kb.to_json(), "roundtrip-kb.json");
      if (again.categories().size() != kb.categories().size() || again.pairs().size() != kb.pairs().size())
        csg::fuzz::finding("knowledge round trip lost entries");
    } catch (const csg::Error& e) {
      csg::fuzz::finding("saved knowledge base does not parse again:", e.what());
    }
  });
}
