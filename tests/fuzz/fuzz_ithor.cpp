// AI2-THOR object metadata (list, dict by objectId, or a metadata dict with "objects").
#include "csg/io/ithor.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const auto doc = csg::io::parse_json(csg::fuzz::bytes(data, size), "FloorPlan1_physics.json");
    csg::io::ThorImportOptions opts;
    opts.keep_structural = size % 2 == 1;  // both structural modes, without spending input bytes
    (void)csg::io::import_ithor_json(doc, "FloorPlan1_physics.json", opts);
  });
}
