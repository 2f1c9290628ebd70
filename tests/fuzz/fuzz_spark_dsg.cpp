// Spark-DSG JSON scene graphs (current and legacy) and label files. Input: the graph; if it
// contains a line "----", what follows is a label file (Hydra YAML, or CSV when it has no
// label_names line) whose names replace the graph's label space.
#include "csg/io/spark_dsg.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return csg::fuzz::guarded([&] {
    const std::string_view in = csg::fuzz::bytes(data, size);
    const auto sep = in.find("\n----\n");
    csg::io::SparkDsgOptions opts;
    if (sep != std::string_view::npos) {
      const std::string_view labels = in.substr(sep + 6);
      opts.object_labels = csg::io::parse_label_names(
          labels, labels.find("label_names") != std::string_view::npos ? "labels.yaml" : "labels.csv");
    }
    const csg::Scene s = csg::io::import_spark_dsg_json(
        csg::io::parse_json(in.substr(0, sep), "graph_dsg.json"), "graph_dsg.json", opts);
    // What was read must also write and read back.
    (void)csg::io::import_spark_dsg_json(
        csg::io::parse_json(csg::io::spark_dsg_to_json(s).dump(), "again_dsg.json"), "again_dsg.json");
  });
}
