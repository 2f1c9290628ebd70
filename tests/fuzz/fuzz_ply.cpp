// PLY meshes (ascii and both binary byte orders). Small limits: a header may claim any count, the
// reader must refuse it before allocating.
#include "csg/io/ply.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const csg::io::PlyMesh m = csg::io::read_ply_buffer(csg::fuzz::bytes(data, size), "fuzz.ply");
    // Every vertex kept costs 12 bytes of input at least (ascii "0 0 0\n" is 6: 1 byte per number + separator).
    if (m.vertices.size() > size) csg::fuzz::finding("more vertices than input bytes");
  });
}
