// JSON Lines of scenes (ProcTHOR-10K's one house per line) through SceneLoader: the input is the
// file's text, written to a scratch `.jsonl` with a small asset database beside it. Bad lines are
// reported one by one; neither they nor the line reader may do anything but refuse.
#include "csg/io/load.hpp"
#include "fuzz_common.hpp"

namespace {

const char* kDb = R"({
  "Dresser": [{"assetId": "Dresser_1", "objectType": "Dresser", "primaryProperty": "Moveable",
               "boundingBox": {"x": 2.0, "y": 0.8, "z": 0.5}, "secondaryProperties": ["Receptacle", "CanOpen"]}],
  "Mug": [{"assetId": "Mug_1", "objectType": "Mug", "primaryProperty": "Static",
           "boundingBox": {"x": 0.1, "y": 0.1, "z": 0.1}}],
  "ToiletPaper": [{"assetId": "TP_1", "objectType": "ToiletPaper", "primaryProperty": "CanPickup",
                   "boundingBox": {"x": 0.1, "y": 0.12, "z": 0.1}}]
})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    const auto d = csg::fuzz::scratch_dir();
    csg::fuzz::write_file(d / "asset-database.json", kDb);
    return d;
  }();
  const std::filesystem::path file = dir / "houses.jsonl";
  csg::fuzz::write_file(file, csg::fuzz::bytes(data, size));
  return csg::fuzz::guarded([&] {
    csg::io::LoadOptions opts;
    opts.limits.max_file_bytes = 1 << 20;
    csg::io::SceneLoader loader(opts);
    loader.for_each(
        file.string(), [](csg::Scene&&, const csg::io::SceneInfo&) {},
        [](const csg::Error& e) {
          if (e.file().empty() || e.problem().empty())
            csg::fuzz::finding("line error without file or problem:", e.what());
        });
  });
}
