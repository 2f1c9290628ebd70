// Label files of Spark-DSG graphs (Hydra label-space YAML, label,name CSV) through
// parse_label_names(). The first byte picks the file name, and so the syntax: .yaml, .csv, or
// neither (chosen by the content). What is read must be a map of non-empty names within the text
// limit; a refusal must name the file; an error's message quotes at most a short excerpt of the
// input (a 100 MB line must not become a 100 MB message).
#include <cstring>

#include "csg/io/spark_dsg.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* kNames[] = {"labels.yaml", "labels.csv", "labels.txt", "uhumans2_label_space.yml"};
  const std::string file = kNames[data[0] % 4];
  const std::string_view text = csg::fuzz::bytes(data + 1, size - 1);
  csg::Limits limits;
  limits.max_text_bytes = 256;
  limits.max_objects = 1000;
  try {
    const csg::io::LabelNames names = csg::io::parse_label_names(text, file, limits);
    if (names.empty()) csg::fuzz::finding("an empty label map was accepted");
    for (const auto& [label, name] : names)
      if (name.empty() || name.size() > limits.max_text_bytes) csg::fuzz::finding("a bad name was accepted:", name);
  } catch (const csg::Error& e) {
    if (e.file() != file || e.problem().empty()) csg::fuzz::finding("error without file or problem:", e.what());
    if (std::strlen(e.what()) > 1024 + limits.max_text_bytes * 2)
      csg::fuzz::finding("an error message quotes too much of the input:", std::to_string(std::strlen(e.what())));
  }
  return 0;
}
