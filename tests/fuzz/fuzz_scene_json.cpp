// csg-scene documents: parse, validate, and load -> save -> load must be lossless.
#include "csg/io/scene_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const auto doc = csg::io::parse_json(csg::fuzz::bytes(data, size), "fuzz.json");
    const csg::Scene s = csg::io::scene_from_json(doc, "fuzz.json");
    // A scene that loaded must survive its own serialisation; a throw here is a finding.
    const auto again = csg::io::parse_json(csg::io::scene_to_json(s).dump(), "roundtrip.json");
    try {
      const csg::Scene t = csg::io::scene_from_json(again, "roundtrip.json");
      if (t.objects.size() != s.objects.size() || t.rooms.size() != s.rooms.size())
        csg::fuzz::finding("round trip lost items");
    } catch (const csg::Error& e) {
      csg::fuzz::finding("saved scene does not load again:", e.what());
    }
  });
}
