#pragma once
/// @file text/bundle.hpp
/// Everything the text side of CSG-TL reads, loaded once and shared by the scorers, the
/// trainer and the tools: word vectors, the sentence encoder over them, the knowledge base,
/// the optional WordNet database, and the one resolver over them (docs/method.md §2).

#include <memory>
#include <string>
#include <vector>

#include "csg/limits.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"
#include "csg/text/vectors.hpp"
#include "csg/text/wordnet.hpp"

namespace csg::text {

/// Word vectors, sentence encoder, knowledge base, the optional WordNet database and the one
/// resolver over them (text/resolver.hpp), loaded once and shared.
struct KnowledgeBundle {
  VectorTable vectors;
  std::unique_ptr<SentenceEncoder> encoder;
  KnowledgeBase kb;
  std::shared_ptr<const WordNet> wordnet;  ///< null when no database was given
  std::unique_ptr<Resolver> resolver;      ///< over kb, encoder and wordnet

  /// Loads the vector file and the knowledge files (merged in order; a category or pair in two of
  /// them, or one file given twice, is Error(invalid) naming both, as csg-knowledge reads them:
  /// one silently overriding the other hid mistakes), and the WordNet database in `wordnet_dir`
  /// if not empty (locate_wordnet() finds one).
  static std::shared_ptr<const KnowledgeBundle> load(const std::string& vectors_path,
      const std::vector<std::string>& knowledge_paths, const Limits& limits = {}, const std::string& wordnet_dir = {},
      ResolverOptions resolver_options = {});
};

}  // namespace csg::text
