// ScanNet: the over-segmentation JSON (segIndices) of a scan, imported with the fixture's other files.
#include "scannet_fixture.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csg::io::ScanNetInputs in = csg::fuzz::scannet_scratch_inputs();
  csg::fuzz::write_file(in.segs, csg::fuzz::bytes(data, size));
  return csg::fuzz::guarded([&] { (void)csg::io::import_scannet(in); });
}
