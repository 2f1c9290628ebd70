#pragma once
// The ScanNet harnesses fuzz one file of a scan and take the others from the committed fixture
// (tests/data/scannet/scene0999_00), copied once into a private scratch folder.
#include "csg/io/scannet.hpp"
#include "fuzz_common.hpp"

namespace csg::fuzz {

inline io::ScanNetInputs scannet_scratch_inputs() {
  const auto dir = scratch_dir();
  const std::string fx = "tests/data/scannet/scene0999_00/";
  io::ScanNetInputs in;
  in.aggregation = (dir / "scene0999_00.aggregation.json").string();
  in.segs = (dir / "scene0999_00_vh_clean_2.0.010000.segs.json").string();
  in.ply = (dir / "scene0999_00_vh_clean_2.ply").string();
  in.info_txt = (dir / "scene0999_00.txt").string();
  in.label_map = (dir / "scannetv2-labels.tsv").string();
  write_file(in.aggregation, read_source_file(fx + "scene0999_00.aggregation.json"));
  write_file(in.segs, read_source_file(fx + "scene0999_00_vh_clean_2.0.010000.segs.json"));
  write_file(in.ply, read_source_file(fx + "scene0999_00_vh_clean_2.ply"));
  write_file(in.info_txt, read_source_file(fx + "scene0999_00.txt"));
  write_file(in.label_map, read_source_file("tests/data/scannet/scannetv2-labels.fixture.tsv"));
  return in;
}

}  // namespace csg::fuzz
