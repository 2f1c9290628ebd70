#pragma once
/// @file llm/sha256.hpp
/// SHA-256 (FIPS 180-4), used to address the LLM reply cache by content.
///
/// A small self-contained implementation so that the llm component depends on nothing but
/// libcurl; it is not meant for secrets (no constant-time guarantees are needed for cache keys).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace csg::llm {

/// Incremental SHA-256: update() any number of times, then digest() once.
class Sha256 {
 public:
  Sha256() noexcept;
  /// Feeds more message bytes.
  void update(std::string_view bytes) noexcept;
  /// Pads, finishes and returns the 32-byte digest. The object must not be updated afterwards.
  std::array<std::uint8_t, 32> digest() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;

  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_bytes_ = 0;
};

/// SHA-256 of `bytes` as 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace csg::llm
