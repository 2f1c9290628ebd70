// csg-vectors files: parse; a table that loads must serialise and load again.
#include "csg/text/vectors.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const auto t = csg::text::VectorTable::parse(csg::fuzz::bytes(data, size), "fuzz.csgv");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t.find(t.word_at(i)) == nullptr) csg::fuzz::finding("a loaded word cannot be found");
    try {
      const auto again = csg::text::VectorTable::parse(t.serialize(t.quantization()), "roundtrip.csgv");
      if (again.size() != t.size() || again.dim() != t.dim()) csg::fuzz::finding("vector round trip changed the table");
    } catch (const csg::Error& e) {
      csg::fuzz::finding("saved vector table does not parse again:", e.what());
    }
  });
}
