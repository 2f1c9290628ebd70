// csg-model weights files, with verification (hash + self-test cases re-run).
#include "csg/model/weights_file.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded(
      [&] { (void)csg::model::parse_model(csg::fuzz::bytes(data, size), "fuzz.csgm", csg::model::Verify::checksum); });
}
