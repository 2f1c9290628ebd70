// Knowledge base documents (csg-knowledge v1): parse, validate, and to_json -> parse again.
#include "csg/text/knowledge.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const auto kb = csg::text::KnowledgeBase::parse(csg::fuzz::bytes(data, size), "fuzz-kb.json");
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
