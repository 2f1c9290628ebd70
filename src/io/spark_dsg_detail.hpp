#pragma once
// What the Spark-DSG label-space parser, reader and writer (spark_dsg_labels.cpp, _read.cpp,
// _write.cpp) share: the layer ids, the node symbols and message excerpts.

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace csg::io::spark_dsg_detail {

constexpr std::int64_t kObjectsLayer = 2, kPlacesLayer = 3, kRoomsLayer = 4;
constexpr double kMaxCoordinate = 1e5;  // 100 km, as core validate(): beyond is a unit or parse error

/// At most the first 60 bytes of input text quoted in a message: a message never copies a
/// 100 MB line.
inline std::string excerpt(std::string_view s) {
  constexpr std::size_t kMax = 60;
  if (s.size() <= kMax) return std::string(s);
  return std::string(s.substr(0, kMax)) + "... (" + std::to_string(s.size()) + " bytes)";
}

inline std::string symbol_label(std::uint64_t id) {
  const auto c = static_cast<unsigned char>(id >> 56);
  const std::uint64_t index = id & ((std::uint64_t{1} << 56) - 1);
  if (c > 0x20 && c < 0x7f) return std::string(1, static_cast<char>(c)) + "(" + std::to_string(index) + ")";
  return std::to_string(id);
}

/// The inverse of symbol_label for "O(12)"; false for anything else.
inline bool parse_symbol(std::string_view s, std::uint64_t& id) {
  if (s.size() < 4 || s[1] != '(' || s.back() != ')') return false;
  const auto c = static_cast<unsigned char>(s[0]);
  if (c <= 0x20 || c >= 0x7f) return false;
  std::uint64_t index = 0;
  const std::string_view digits = s.substr(2, s.size() - 3);
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (ec != std::errc() || p != digits.data() + digits.size() || index >= (std::uint64_t{1} << 56)) return false;
  if (digits.size() > 1 && digits.front() == '0') return false;  // "O(07)" would not read back as written
  id = (std::uint64_t{c} << 56) | index;
  return true;
}

}  // namespace csg::io::spark_dsg_detail
