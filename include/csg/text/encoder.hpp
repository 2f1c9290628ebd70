#pragma once
/// @file text/encoder.hpp
/// Sentence encoder: the SIF-weighted average of word vectors (Arora et al. 2017, without the
/// common-component removal), used for the node features [x_cat, x_loc, x_usage] and the edge
/// features [e_geo, e_fun] (paper Sec. IV-A).
///
/// encode(text) = normalise( sum_w a / (a + p(w)) * v(w) / n ), over the known words w of
/// tokenize(text), n = number of known words. p(w) is estimated from w's frequency rank r in the
/// source vocabulary (0 = most frequent) by a Zipf law: p(r) = (r + k)^-1 / sum_{i<N} (i + k)^-1,
/// N = VectorTable::source_vocabulary(). Unknown words are skipped; if no word is known the
/// fallback (Options::fallback) applies. The result depends only on the text, the table and
/// the options (no randomness, no state).

#include <Eigen/Core>
#include <cstddef>
#include <string_view>

#include "csg/text/vectors.hpp"

namespace csg::text {

/// What encode() does when none of a text's words is in the vocabulary.
enum class UnknownFallback {
  zero,             ///< the zero vector (Encoding::known == 0 tells the caller)
  char_ngram_hash,  ///< a deterministic pseudo-random vector per character 3-gram of each word, averaged
};

/// One encoded text with what went into it.
struct Encoding {
  Eigen::VectorXf vector;  ///< dim() values
  std::size_t tokens = 0;  ///< words of the text
  std::size_t known = 0;   ///< of which found in the vocabulary
  bool fallback = false;   ///< true if no word was known and Options::fallback produced the vector
};

/// Encodes texts as dim()-vectors over a VectorTable (which must outlive the encoder).
class SentenceEncoder {
 public:
  struct Options {
    double sif_a = 1e-3;    ///< SIF smoothing a in a / (a + p(w))
    double zipf_k = 1.0;    ///< Zipf offset k in p(r) ∝ 1 / (r + k), r = 0-based rank
    bool normalize = true;  ///< scale the result to unit L2 norm (a zero vector stays zero)
    UnknownFallback fallback = UnknownFallback::zero;
  };

  explicit SentenceEncoder(const VectorTable& table) : SentenceEncoder(table, Options{}) {}
  /// Throws Error(invalid) for an empty table or options out of range (a <= 0, k <= 0).
  SentenceEncoder(const VectorTable& table, const Options& options);

  std::size_t dim() const noexcept { return table_->dim(); }
  const Options& options() const noexcept { return opts_; }

  /// The encoding of `text` (see the file comment).
  Eigen::VectorXf encode(std::string_view text) const { return encode_ex(text).vector; }
  /// encode() with counts of known / unknown words.
  Encoding encode_ex(std::string_view text) const;

  /// The SIF weight a / (a + p(r)) of a word of rank r.
  double weight(std::uint32_t rank) const noexcept;
  /// The Zipf probability estimate p(r).
  double probability(std::uint32_t rank) const noexcept;

 private:
  const VectorTable* table_;
  Options opts_;
  double zipf_norm_ = 1.0;  // sum_{i<N} 1 / (i + k)
};

/// Cosine similarity of two vectors of the same size (0 if either is zero).
float cosine(const Eigen::VectorXf& a, const Eigen::VectorXf& b) noexcept;

}  // namespace csg::text
