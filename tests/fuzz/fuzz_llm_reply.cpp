// LLM reply contents, checked against the schema of every prompt libcsg sends.
#include "csg/llm/prompts.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csg::llm::Prompt prompts[] = {csg::llm::node_prompt("mug"), csg::llm::pair_prompt("mug", "table"),
      csg::llm::target_prompt("the cup I left in the kitchen", {"cup", "mug"})};
  const std::string_view content = csg::fuzz::bytes(data, size);
  for (const auto& p : prompts)
    csg::fuzz::guarded([&] {
      const auto j = csg::llm::validate_reply_content(content, p.schema, "reply", "choices[0].message.content");
      if (!j.is_object()) csg::fuzz::finding("validated reply is not an object");
      for (const auto& f : p.schema)
        if (f.required && !j.contains(f.name)) csg::fuzz::finding("validated reply lacks", f.name);
    });
  return 0;
}
