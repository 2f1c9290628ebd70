// ProcTHOR house JSON joined with an asset database. Input: the house; if it contains a line
// "----", what follows is parsed as the asset database, else a built-in database is used.
#include "csg/io/procthor.hpp"
#include "fuzz_common.hpp"

namespace {

const char* kDb = R"({
  "Dresser": [{"assetId": "Dresser_1", "objectType": "Dresser", "primaryProperty": "Moveable",
               "boundingBox": {"x": 2.0, "y": 0.8, "z": 0.5}, "secondaryProperties": ["Receptacle", "CanOpen"]}],
  "Toilet": [{"assetId": "Toilet_1", "objectType": "Toilet", "primaryProperty": "Static",
              "boundingBox": {"x": 0.5, "y": 0.8, "z": 0.7}}],
  "ToiletPaper": [{"assetId": "TP_1", "objectType": "ToiletPaper", "primaryProperty": "CanPickup",
                   "boundingBox": {"x": 0.1, "y": 0.12, "z": 0.1}}],
  "Box": [{"assetId": "Box_1", "objectType": "Box", "primaryProperty": "Moveable",
           "boundingBox": {"x": 1.0, "y": 1.0, "z": 1.0}}]
})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csg::io::AssetDatabase builtin =
      csg::io::AssetDatabase::from_json(csg::io::parse_json(kDb, "builtin-db.json"), "builtin-db.json");
  return csg::fuzz::guarded([&] {
    const std::string_view in = csg::fuzz::bytes(data, size);
    const auto sep = in.find("\n----\n");
    const std::string_view house = in.substr(0, sep);
    csg::io::AssetDatabase local;
    const csg::io::AssetDatabase* db = &builtin;
    if (sep != std::string_view::npos) {
      local = csg::io::AssetDatabase::from_json(
          csg::io::parse_json(in.substr(sep + 6), "asset-database.json"), "asset-database.json");
      db = &local;
    }
    (void)csg::io::import_procthor_json(csg::io::parse_json(house, "house_1.json"), "house_1.json", *db);
  });
}
