#include "csg/text/bundle.hpp"

namespace csg::text {

std::shared_ptr<const KnowledgeBundle> KnowledgeBundle::load(const std::string& vectors_path,
    const std::vector<std::string>& knowledge_paths, const Limits& limits, const std::string& wordnet_dir,
    ResolverOptions resolver_options) {
  auto k = std::make_shared<KnowledgeBundle>();
  k->vectors = VectorTable::load(vectors_path, limits);
  k->encoder = std::make_unique<SentenceEncoder>(k->vectors);
  k->kb = KnowledgeBase::load(knowledge_paths, MergePolicy::error, limits);
  if (!wordnet_dir.empty()) k->wordnet = WordNet::open(wordnet_dir, limits);
  // The resolver points into *k, which make_shared never moves.
  k->resolver = std::make_unique<Resolver>(k->kb, k->encoder.get(), k->wordnet, resolver_options);
  return k;
}

}  // namespace csg::text
