#include "csg/text/vectors.hpp"
#include "csg/io/files.hpp"

#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <new>
#include <random>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"

namespace csg::text {

namespace {

// Layout (docs/vectors-format.md): a 64-byte header, the vocabulary, the vectors.
constexpr char kMagic[8] = {'c', 's', 'g', 'v', 'e', 'c', 's', '\0'};
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kHeaderCrcOffset = 52;  // the header checksum covers bytes [0, 52)
constexpr std::size_t kMaxDim = 4096;
constexpr std::size_t kMaxWordBytes = 1024;

void put_u16(std::string& s, std::uint16_t v) {
  s.push_back(static_cast<char>(v & 0xFF));
  s.push_back(static_cast<char>(v >> 8));
}
void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put_f32(std::string& s, float f) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, 4);
  put_u32(s, bits);
}

std::uint16_t get_u16(const unsigned char* p) noexcept { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const unsigned char* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t get_u64(const unsigned char* p) noexcept {
  return static_cast<std::uint64_t>(get_u32(p)) | (static_cast<std::uint64_t>(get_u32(p + 4)) << 32);
}
float get_f32(const unsigned char* p) noexcept {
  const std::uint32_t bits = get_u32(p);
  float f = 0;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::uint32_t crc32_of(std::string_view s) noexcept {
  uLong crc = crc32(0L, Z_NULL, 0);
  const auto* p = reinterpret_cast<const Bytef*>(s.data());
  std::size_t left = s.size();
  while (left > 0) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    crc = crc32(crc, p, chunk);
    p += chunk;
    left -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint64_t fnv1a(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h ^ (h >> 29);
}

// Version 2 stores, per int8 word, a CRC-32 of its codes beside its scale (checked when the word is
// first decoded), so that loading need not read the codes at all.
std::uint64_t vector_bytes_for(Quantization q, std::uint64_t count, std::uint64_t dim, std::uint32_t version) {
  if (q != Quantization::int8) return count * dim * 4;
  return count * ((version >= 2 ? 8 : 4) + dim);
}

// The index's size for `count` words: the smallest power of two >= 16 and >= 2 count (load <= 1/2).
std::size_t index_slots_for(std::size_t count) noexcept {
  std::size_t cap = 16;
  while (cap < 2 * count) cap *= 2;
  return cap;
}

VectorFileInfo parse_header(std::string_view bytes, const std::string& name) {
  if (bytes.size() < kHeaderBytes) {
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kMagic, 8) != 0)
      throw Error(ErrorCode::version, name, "header.magic", "not a csg-vectors file (wrong magic bytes)");
    throw Error(ErrorCode::parse, name, "header",
        "file is truncated: " + std::to_string(bytes.size()) + " bytes, a header alone has 64");
  }
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (std::memcmp(p, kMagic, 8) != 0)
    throw Error(ErrorCode::version, name, "header.magic",
        "not a csg-vectors file (wrong magic bytes); convert word vectors with `csg-vectors convert`");
  VectorFileInfo info;
  info.format_version = get_u32(p + 8);
  if (info.format_version != 1 && info.format_version != kVectorFormatVersion)
    throw Error(ErrorCode::version, name, "header.version",
        "format version " + std::to_string(info.format_version) + " is not supported (this libcsg reads 1 and " +
            std::to_string(kVectorFormatVersion) + "); regenerate the file with scripts/make-vectors.sh");
  if (get_u32(p + kHeaderCrcOffset) != crc32_of(bytes.substr(0, kHeaderCrcOffset)))
    throw Error(ErrorCode::verify, name, "header.checksum", "header checksum mismatch: the file is corrupt");
  info.digest = get_u32(p + kHeaderCrcOffset);
  info.dim = get_u32(p + 12);
  info.count = get_u32(p + 16);
  const std::uint32_t q = get_u32(p + 20);
  if (q != static_cast<std::uint32_t>(Quantization::int8) && q != static_cast<std::uint32_t>(Quantization::float32))
    throw Error(ErrorCode::unsupported, name, "header.quantization", "unknown quantisation kind " + std::to_string(q));
  info.quantization = static_cast<Quantization>(q);
  info.source_vocabulary = get_u32(p + 24);
  if (info.dim == 0 || info.dim > kMaxDim)
    throw Error(ErrorCode::parse, name, "header.dim", "dimension " + std::to_string(info.dim) + " is not in 1..4096");
  if (info.source_vocabulary < info.count)
    throw Error(ErrorCode::parse, name, "header.source_vocabulary", "smaller than the word count");
  const std::uint64_t vocab_bytes = get_u64(p + 32);
  const std::uint64_t vec_bytes = get_u64(p + 40);
  if (vec_bytes != vector_bytes_for(info.quantization, info.count, info.dim, info.format_version))
    throw Error(ErrorCode::parse, name, "header.vector_bytes", "does not match count and dim");
  if (vocab_bytes > 0xFFFFFFFFull || vocab_bytes < std::uint64_t{7} * info.count)
    throw Error(ErrorCode::parse, name, "header.vocabulary_bytes", "inconsistent with the word count");
  if (info.format_version >= 2) {
    info.index_slots = get_u64(p + 56);
    if (info.index_slots != index_slots_for(info.count))
      throw Error(ErrorCode::parse, name, "header.index_slots",
          std::to_string(info.index_slots) + " slots; " + std::to_string(info.count) + " words need " +
              std::to_string(index_slots_for(info.count)));
  }
  info.file_bytes = kHeaderBytes + vocab_bytes + 4 * info.index_slots + vec_bytes;
  return info;
}

}  // namespace

namespace detail {

namespace {
constexpr std::size_t kLarge = std::size_t{4} << 20;
constexpr std::size_t kHuge = std::size_t{2} << 20;
}  // namespace

void* large_alloc(std::size_t bytes) {
  if (bytes < kLarge) {
    void* p = std::malloc(std::max<std::size_t>(bytes, 1));
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, rounded);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure just means small pages
#endif
  return p;
}

void large_free(void* p) noexcept { std::free(p); }

struct LazyVectors {
  std::shared_ptr<const void> owner;  // keeps scales / codes alive (the mapping or a copy)
  const unsigned char* scales = nullptr;
  const unsigned char* row_crcs = nullptr;  // version 2: CRC-32 of each word's codes; null for version 1
  const std::int8_t* codes = nullptr;
  std::string file;
  std::size_t n = 0, dim = 0;
  std::unique_ptr<float[]> values;  // n x dim, not initialised: pages are touched only when decoded
  std::unique_ptr<std::atomic<std::uint8_t>[]> ready;
  std::mutex mu;

  const float* get(std::size_t i) {
    float* out = values.get() + i * dim;
    if (ready[i].load(std::memory_order_acquire)) return out;
    const std::lock_guard<std::mutex> lock(mu);
    if (!ready[i].load(std::memory_order_relaxed)) {
      const float s = get_f32(scales + 4 * i);
      const std::int8_t* c = codes + i * dim;
      if (row_crcs && get_u32(row_crcs + 4 * i) != crc32_of({reinterpret_cast<const char*>(c), dim}))
        throw Error(ErrorCode::verify, file, "vectors[" + std::to_string(i) + "]",
            "checksum mismatch in the codes of word " + std::to_string(i) + ": the file is corrupt");
      for (std::size_t d = 0; d < dim; ++d) out[d] = s * static_cast<float>(c[d]);
      ready[i].store(1, std::memory_order_release);
    }
    return out;
  }
};

}  // namespace detail

const char* to_string(Quantization q) noexcept {
  switch (q) {
    case Quantization::int8: return "int8";
    case Quantization::float32: return "float32";
  }
  return "?";
}

VectorTable::VectorTable(std::size_t dim, std::size_t source_vocabulary)
    : dim_(dim), source_vocabulary_(source_vocabulary) {}

void VectorTable::add(std::string word, std::uint32_t rank, std::span<const float> v) {
  if (v.size() != dim_)
    throw Error(ErrorCode::invalid, "", word,
        "vector has " + std::to_string(v.size()) + " values, expected " + std::to_string(dim_));
  if (word.empty() || word.size() > kMaxWordBytes)
    throw Error(ErrorCode::invalid, "", word, "a word must have 1 to 1024 bytes");
  if (rank >= source_vocabulary_)
    throw Error(ErrorCode::invalid, "", word, "rank " + std::to_string(rank) + " >= source vocabulary size");
  if (!ranks_.empty() && rank <= ranks_.back())
    throw Error(ErrorCode::invalid, "", word, "words must be added in increasing rank");
  if (lookup(word)) throw Error(ErrorCode::invalid, "", word, "duplicate word");
  materialize();
  for (const float x : v)
    if (!std::isfinite(x)) throw Error(ErrorCode::invalid, "", word, "vector has a non-finite value");
  if (pool_.size() + word.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::limit, "", word, "vocabulary exceeds 4 GiB");
  pool_ += word;
  offsets_.push_back(static_cast<std::uint32_t>(pool_.size()));
  ranks_.push_back(rank);
  values_.insert(values_.end(), v.begin(), v.end());
  if (2 * ranks_.size() > slots_.size())
    rehash(std::max<std::size_t>(16, 4 * ranks_.size()));
  else
    insert_slot(static_cast<std::uint32_t>(ranks_.size() - 1));
}

void VectorTable::rehash(std::size_t capacity) {
  std::size_t cap = 16;
  while (cap < capacity) cap *= 2;
  slots_.assign(cap, 0);
  for (std::size_t i = 0; i < ranks_.size(); ++i) insert_slot(static_cast<std::uint32_t>(i));
}

void VectorTable::insert_slot(std::uint32_t i) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t h = static_cast<std::size_t>(fnv1a(word_at(i))) & mask;
  while (slots_[h] != 0) h = (h + 1) & mask;
  slots_[h] = i + 1;
}

// One probe sequence both finds a repeat and the free slot: loading 100,000 words is one hash
// and one walk each.
bool VectorTable::insert_new_slot(std::uint32_t i) {
  const std::size_t mask = slots_.size() - 1;
  const std::string_view w = word_at(i);
  std::size_t h = static_cast<std::size_t>(fnv1a(w)) & mask;
  for (; slots_[h] != 0; h = (h + 1) & mask)
    if (word_at(slots_[h] - 1) == w) return false;
  slots_[h] = i + 1;
  return true;
}

std::optional<std::size_t> VectorTable::lookup(std::string_view word) const noexcept {
  if (slots_.empty()) return std::nullopt;
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t h = static_cast<std::size_t>(fnv1a(word)) & mask;; h = (h + 1) & mask) {
    const std::uint32_t s = slots_[h];
    if (s == 0) return std::nullopt;
    if (word_at(s - 1) == word) return s - 1;
  }
}

std::string VectorTable::serialize(Quantization q, std::uint32_t version) const {
  if (version != 1 && version != kVectorFormatVersion)
    throw Error(ErrorCode::usage, "", "version", "csg-vectors writes format versions 1 and 2");
  const std::size_t n = size();
  std::string vocab;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string_view w = word_at(i);
    put_u32(vocab, ranks_[i]);
    put_u16(vocab, static_cast<std::uint16_t>(w.size()));
    vocab += w;
  }
  // The index a reader would build (the same hash, size and probing), stored so it need not.
  std::string index;
  if (version >= 2) {
    std::vector<std::uint32_t> slots(index_slots_for(n), 0);
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t h = static_cast<std::size_t>(fnv1a(word_at(i))) & mask;
      while (slots[h] != 0) h = (h + 1) & mask;
      slots[h] = static_cast<std::uint32_t>(i + 1);
    }
    index.reserve(4 * slots.size());
    for (const std::uint32_t v : slots) put_u32(index, v);
  }
  std::string checked;  // what the body checksum covers: all but version 2's int8 codes
  std::string codes;
  if (q == Quantization::int8) {
    std::vector<float> scales(n);
    for (std::size_t i = 0; i < n; ++i) {
      float m = 0;
      const float* v = vector_at(i);
      for (std::size_t d = 0; d < dim_; ++d) m = std::max(m, std::fabs(v[d]));
      // Symmetric max-abs scaling: 0 stays exactly 0 and the sign is kept.
      scales[i] = m / 127.0f;
      put_f32(checked, scales[i]);
    }
    codes.reserve(n * dim_);
    for (std::size_t i = 0; i < n; ++i) {
      const float inv = scales[i] > 0 ? 1.0f / scales[i] : 0.0f;
      const float* v = vector_at(i);
      for (std::size_t d = 0; d < dim_; ++d) {
        const float c = std::clamp(std::nearbyint(v[d] * inv), -127.0f, 127.0f);
        codes.push_back(static_cast<char>(static_cast<std::int8_t>(c)));
      }
    }
    if (version >= 2)
      for (std::size_t i = 0; i < n; ++i) put_u32(checked, crc32_of(std::string_view(codes).substr(i * dim_, dim_)));
    else
      checked += codes, codes.clear();
  } else {
    checked.reserve(n * dim_ * 4);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t d = 0; d < dim_; ++d) put_f32(checked, vector_at(i)[d]);
  }
  const std::string body = vocab + index + checked;
  std::string out;
  out.reserve(kHeaderBytes + body.size() + codes.size());
  out.append(kMagic, 8);
  put_u32(out, version);
  put_u32(out, static_cast<std::uint32_t>(dim_));
  put_u32(out, static_cast<std::uint32_t>(n));
  put_u32(out, static_cast<std::uint32_t>(q));
  put_u32(out, static_cast<std::uint32_t>(source_vocabulary_));
  put_u32(out, 0);  // flags
  put_u64(out, vocab.size());
  put_u64(out, checked.size() + codes.size());
  put_u32(out, crc32_of(body));
  put_u32(out, crc32_of(out));
  put_u64(out, index.size() / 4);  // version 1: reserved, 0
  out += body;
  out += codes;
  return out;
}

void VectorTable::save(const std::string& path, Quantization q) const { io::write_file_atomic(path, serialize(q)); }

std::string vectors_digest_string(std::uint32_t digest) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "crc32:";
  for (int i = 7; i >= 0; --i) s.push_back(kHex[(digest >> (4 * i)) & 0xF]);
  return s;
}

VectorFileInfo VectorTable::read_info(const std::string& path) {
  io::require_regular_file(path);  // a folder, FIFO or device by name, never opened
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::io, path, "", "cannot open for reading");
  std::string head(kHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(kHeaderBytes));
  head.resize(static_cast<std::size_t>(in.gcount()));
  VectorFileInfo info = parse_header(head, path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(ErrorCode::io, path, "", "cannot stat: " + ec.message());
  if (size != info.file_bytes)
    throw Error(ErrorCode::parse, path, "",
        "file has " + std::to_string(size) + " bytes, its header says " + std::to_string(info.file_bytes) +
            " (truncated or damaged)");
  return info;
}

VectorTable VectorTable::load(const std::string& path, const Limits& limits) {
  // Memory-mapped (io::FileView): the parse reads the page cache directly instead of a copy, and
  // the table keeps the view while it decodes int8 vectors on demand. No MAP_POPULATE: loading
  // reads the vocabulary, index and scales, not the codes (most of the file), so their pages are
  // mapped only for the words that are decoded.
  auto view = std::make_shared<const io::FileView>(path, limits);
  const std::string_view bytes = view->bytes();
  return parse_owned(bytes, path, limits, std::move(view));
}

VectorTable VectorTable::parse(std::string_view bytes, const std::string& name, const Limits& limits) {
  return parse_owned(bytes, name, limits, nullptr);
}

const float* VectorTable::lazy_vector(std::size_t i) const { return lazy_->get(i); }

void VectorTable::materialize() {
  if (!lazy_) return;
  values_.resize(lazy_->n * dim_);
  for (std::size_t i = 0; i < lazy_->n; ++i)
    std::memcpy(values_.data() + i * dim_, lazy_->get(i), dim_ * sizeof(float));
  lazy_.reset();
}

VectorTable VectorTable::parse_owned(
    std::string_view bytes, const std::string& name, const Limits& limits, std::shared_ptr<const void> owner) {
  if (bytes.size() > limits.max_file_bytes)
    throw Error(
        ErrorCode::limit, name, "", "input exceeds the limit of " + std::to_string(limits.max_file_bytes) + " bytes");
  const VectorFileInfo info = parse_header(bytes, name);
  if (bytes.size() != info.file_bytes)
    throw Error(ErrorCode::parse, name, "",
        "file has " + std::to_string(bytes.size()) + " bytes, its header says " + std::to_string(info.file_bytes) +
            (bytes.size() < info.file_bytes ? " (truncated)" : " (trailing data)"));
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool v2 = info.format_version >= 2;
  const std::uint64_t index_bytes = 4 * info.index_slots;
  const std::size_t codes_at = v2 && info.quantization == Quantization::int8
                                   ? bytes.size() - static_cast<std::size_t>(info.count) * info.dim
                                   : bytes.size();
  if (get_u32(p + 48) != crc32_of(bytes.substr(kHeaderBytes, codes_at - kHeaderBytes)))
    throw Error(ErrorCode::verify, name, "checksum", "body checksum mismatch: the file is corrupt");

  VectorTable t(info.dim, info.source_vocabulary);
  t.quantization_ = info.quantization;
  t.digest_ = info.digest;
  const std::size_t n = info.count;
  const std::size_t dim = info.dim;
  const std::uint64_t vocab_bytes = get_u64(p + 32);
  t.ranks_.reserve(n);
  t.offsets_.reserve(n + 1);
  t.pool_.reserve(static_cast<std::size_t>(vocab_bytes));
  std::size_t off = kHeaderBytes;
  const std::size_t vocab_end = kHeaderBytes + static_cast<std::size_t>(vocab_bytes);
  for (std::size_t i = 0; i < n; ++i) {
    if (off + 6 > vocab_end)
      throw Error(ErrorCode::parse, name, "vocabulary[" + std::to_string(i) + "]", "vocabulary ends early");
    const std::uint32_t rank = get_u32(p + off);
    const std::size_t len = get_u16(p + off + 4);
    off += 6;
    if (len == 0 || off + len > vocab_end)
      throw Error(ErrorCode::parse, name, "vocabulary[" + std::to_string(i) + "]", "bad word length");
    if (rank >= info.source_vocabulary || (!t.ranks_.empty() && rank <= t.ranks_.back()))
      throw Error(ErrorCode::parse, name, "vocabulary[" + std::to_string(i) + "]",
          "ranks must increase and stay below the source vocabulary size");
    t.pool_.append(bytes.substr(off, len));
    off += len;
    t.offsets_.push_back(static_cast<std::uint32_t>(t.pool_.size()));
    t.ranks_.push_back(rank);
  }
  if (off != vocab_end) throw Error(ErrorCode::parse, name, "vocabulary", "has trailing bytes");
  if (v2) {
    // The stored index, checked to hold every word once (so every probe ends at an empty
    // slot); that a word sits where its hash leads is the writer's part, and the checksum's.
    t.slots_.resize(static_cast<std::size_t>(info.index_slots));
    std::vector<bool> seen(n, false);
    const unsigned char* ix = p + vocab_end;
    std::size_t used = 0;
    for (std::size_t k = 0; k < t.slots_.size(); ++k) {
      const std::uint32_t v = get_u32(ix + 4 * k);
      if (v != 0) {
        if (v > n || seen[v - 1])
          throw Error(ErrorCode::parse, name, "index[" + std::to_string(k) + "]",
              v > n ? "names no word" : "names a word twice");
        seen[v - 1] = true;
        ++used;
      }
      t.slots_[k] = v;
    }
    if (used != n) throw Error(ErrorCode::parse, name, "index", "does not hold every word");
  } else {
    t.slots_.assign(index_slots_for(n), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (!t.insert_new_slot(static_cast<std::uint32_t>(i)))
        throw Error(ErrorCode::invalid, name, "vocabulary[" + std::to_string(i) + "]",
            "duplicate word \"" + std::string(t.word_at(i)) + "\"");
  }

  const unsigned char* v = p + vocab_end + index_bytes;
  if (info.quantization == Quantization::int8) {
    for (std::size_t i = 0; i < n; ++i) {
      const float s = get_f32(v + 4 * i);
      if (!std::isfinite(s) || s < 0)
        throw Error(ErrorCode::parse, name, "scales[" + std::to_string(i) + "]", "not a finite non-negative number");
    }
    auto lazy = std::make_shared<detail::LazyVectors>();
    const std::size_t section = n * ((v2 ? 8 : 4) + dim);
    if (!owner) {  // parse() of bytes the caller keeps: copy the scales and codes
      auto copy = std::shared_ptr<unsigned char[]>(new unsigned char[std::max<std::size_t>(section, 1)]);
      std::memcpy(copy.get(), v, section);
      v = copy.get();
      owner = std::move(copy);
    }
    lazy->owner = std::move(owner);
    lazy->scales = v;
    lazy->row_crcs = v2 ? v + 4 * n : nullptr;
    lazy->codes = reinterpret_cast<const std::int8_t*>(v + (v2 ? 8 : 4) * n);
    lazy->file = name;
    lazy->n = n;
    lazy->dim = dim;
    lazy->values.reset(new float[std::max<std::size_t>(n * dim, 1)]);
    lazy->ready.reset(new std::atomic<std::uint8_t>[std::max<std::size_t>(n, 1)]());
    t.lazy_ = std::move(lazy);
  } else {
    t.values_.resize(n * dim);
    for (std::size_t k = 0; k < n * dim; ++k) {
      const float x = get_f32(v + 4 * k);
      if (!std::isfinite(x))
        throw Error(ErrorCode::parse, name, "vectors[" + std::to_string(k / dim) + "]", "non-finite value");
      t.values_[k] = x;
    }
  }
  return t;
}

std::optional<std::size_t> VectorTable::index(std::string_view word) const {
  if (auto i = lookup(word)) return i;
  if (std::any_of(word.begin(), word.end(), [](char c) { return c >= 'A' && c <= 'Z'; })) {
    std::string low(word);
    for (char& c : low)
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (auto i = lookup(low)) return i;
  }
  return std::nullopt;
}

const float* VectorTable::find(std::string_view word) const {
  const auto i = index(word);
  return i ? vector_at(*i) : nullptr;
}

std::optional<std::uint32_t> VectorTable::rank(std::string_view word) const {
  const auto i = index(word);
  if (!i) return std::nullopt;
  return ranks_[*i];
}

std::vector<std::pair<std::string, float>> VectorTable::nearest(
    const float* v, std::size_t k, std::optional<std::size_t> skip) const {
  std::vector<std::pair<float, std::size_t>> scored;
  scored.reserve(size());
  for (std::size_t i = 0; i < size(); ++i)
    if (!skip || *skip != i) scored.emplace_back(cosine(v, vector_at(i), dim_), i);
  k = std::min(k, scored.size());
  // Ties broken by rank so the answer does not depend on the sort implementation.
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(k), scored.end(),
      [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  std::vector<std::pair<std::string, float>> out;
  for (std::size_t i = 0; i < k; ++i) out.emplace_back(std::string(word_at(scored[i].second)), scored[i].first);
  return out;
}

float cosine(const float* a, const float* b, std::size_t dim) noexcept {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t d = 0; d < dim; ++d) {
    const auto x = static_cast<double>(a[d]);
    const auto y = static_cast<double>(b[d]);
    ab += x * y;
    aa += x * x;
    bb += y * y;
  }
  if (aa <= 0 || bb <= 0) return 0.0f;
  return static_cast<float>(ab / std::sqrt(aa * bb));
}

SimilarityError similarity_error(const VectorTable& a, const VectorTable& b, std::size_t pairs, std::uint64_t seed) {
  if (a.dim() != b.dim()) throw Error(ErrorCode::invalid, "", "dim", "the two tables have different dimensions");
  std::vector<std::pair<std::size_t, std::size_t>> common;  // (index in a, index in b)
  for (std::size_t i = 0; i < a.size(); ++i)
    if (auto j = b.index(a.word_at(i))) common.emplace_back(i, *j);
  SimilarityError r;
  if (common.size() < 2 || pairs == 0) return r;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, common.size() - 1);
  double sum = 0, sum2 = 0;
  for (std::size_t k = 0; k < pairs; ++k) {
    const auto x = common[pick(rng)];
    auto y = common[pick(rng)];
    while (y.first == x.first) y = common[pick(rng)];
    const double d = static_cast<double>(cosine(a.vector_at(x.first), a.vector_at(y.first), a.dim())) -
                     static_cast<double>(cosine(b.vector_at(x.second), b.vector_at(y.second), b.dim()));
    sum += std::fabs(d);
    sum2 += d * d;
    r.max_abs = std::max(r.max_abs, std::fabs(d));
  }
  r.pairs = pairs;
  r.mean_abs = sum / static_cast<double>(pairs);
  r.rms = std::sqrt(sum2 / static_cast<double>(pairs));
  return r;
}

}  // namespace csg::text
