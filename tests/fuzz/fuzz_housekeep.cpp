// Housekeep episode files ({"episodes": [...]}): every episode imported; each scene must pass
// csg::validate and write and read back as a csg-scene document.
#include "csg/io/housekeep.hpp"
#include "csg/io/scene_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const auto doc = csg::io::parse_json(csg::fuzz::bytes(data, size), "val_Fuzz_0_int.json");
    for (const csg::Scene& s : csg::io::import_housekeep_json(doc, "val_Fuzz_0_int.json")) {
      csg::validate(s, "imported");
      (void)csg::io::scene_from_json(csg::io::parse_json(csg::io::scene_to_json(s).dump(), "again.json"), "again.json");
    }
  });
}
