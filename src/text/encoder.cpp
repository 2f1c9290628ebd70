#include "csg/text/encoder.hpp"

#include <cmath>
#include <string>

#include "csg/error.hpp"
#include "csg/text/tokenize.hpp"

namespace csg::text {

namespace {

std::uint64_t fnv1a(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Fixed hash and generator (not std::hash / std::mt19937 distributions) so the fallback vectors
// are the same on every platform and standard library.
void add_ngram_vectors(const std::string& word, Eigen::VectorXf& acc) {
  const std::string padded = "<" + word + ">";
  for (std::size_t i = 0; i + 3 <= padded.size(); ++i) {
    std::uint64_t state = fnv1a(std::string_view(padded).substr(i, 3));
    for (Eigen::Index d = 0; d < acc.size(); ++d) {
      const double u = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;  // [0, 1)
      acc[d] += static_cast<float>(2.0 * u - 1.0);
    }
  }
}

}  // namespace

SentenceEncoder::SentenceEncoder(const VectorTable& table, const Options& options) : table_(&table), opts_(options) {
  if (table.empty() || table.dim() == 0)
    throw Error(ErrorCode::invalid, "", "vectors", "the sentence encoder needs a non-empty vector table");
  if (!(opts_.sif_a > 0) || !std::isfinite(opts_.sif_a))
    throw Error(ErrorCode::invalid, "", "sif_a", "must be a positive number");
  if (!(opts_.zipf_k > 0) || !std::isfinite(opts_.zipf_k))
    throw Error(ErrorCode::invalid, "", "zipf_k", "must be a positive number");
  double sum = 0;
  const std::size_t n = std::max(table.source_vocabulary(), table.size());
  for (std::size_t i = n; i-- > 0;) sum += 1.0 / (static_cast<double>(i) + opts_.zipf_k);  // small terms first
  zipf_norm_ = sum;
}

double SentenceEncoder::probability(std::uint32_t rank) const noexcept {
  return 1.0 / ((static_cast<double>(rank) + opts_.zipf_k) * zipf_norm_);
}

double SentenceEncoder::weight(std::uint32_t rank) const noexcept {
  return opts_.sif_a / (opts_.sif_a + probability(rank));
}

Encoding SentenceEncoder::encode_ex(std::string_view text) const {
  const auto dim = static_cast<Eigen::Index>(table_->dim());
  Encoding e;
  e.vector = Eigen::VectorXf::Zero(dim);
  const auto words = tokenize(text);
  e.tokens = words.size();
  // Accumulated in double so the result does not depend on the order of float roundings.
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(dim);
  for (const auto& w : words) {
    const auto i = table_->index(w);
    if (!i) continue;
    ++e.known;
    const double wt = weight(table_->rank_at(*i));
    const float* v = table_->vector_at(*i);
    for (Eigen::Index d = 0; d < dim; ++d) acc[d] += wt * static_cast<double>(v[d]);
  }
  if (e.known > 0) {
    e.vector = (acc / static_cast<double>(e.known)).cast<float>();
  } else {
    e.fallback = true;
    if (opts_.fallback == UnknownFallback::char_ngram_hash)
      for (const auto& w : words) add_ngram_vectors(w, e.vector);
  }
  if (opts_.normalize) {
    const float norm = e.vector.norm();
    if (norm > 0) e.vector /= norm;
  }
  return e;
}

float cosine(const Eigen::VectorXf& a, const Eigen::VectorXf& b) noexcept {
  if (a.size() != b.size() || a.size() == 0) return 0.0f;
  return cosine(a.data(), b.data(), static_cast<std::size_t>(a.size()));
}

}  // namespace csg::text
