#include "csg/io/ply.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "csg/error.hpp"
#include "csg/io/json.hpp"

namespace csg::io {

namespace {

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };
enum class Format : std::uint8_t { ascii, binary_le, binary_be };

std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

bool is_integral(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

std::optional<Scalar> parse_scalar(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::i8;
  if (t == "uchar" || t == "uint8") return Scalar::u8;
  if (t == "short" || t == "int16") return Scalar::i16;
  if (t == "ushort" || t == "uint16") return Scalar::u16;
  if (t == "int" || t == "int32") return Scalar::i32;
  if (t == "uint" || t == "uint32") return Scalar::u32;
  if (t == "float" || t == "float32") return Scalar::f32;
  if (t == "double" || t == "float64") return Scalar::f64;
  return std::nullopt;
}

struct Property {
  std::string name;
  bool is_list = false;
  Scalar type = Scalar::f32;       // the value type (the item type of a list)
  Scalar count_type = Scalar::u8;  // lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
};

[[noreturn]] void fail(ErrorCode code, const std::string& file, const std::string& field, const std::string& problem) {
  throw Error(code, file, field, problem);
}

std::vector<std::string_view> split_ws(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

// A PLY header is a few hundred bytes; this much text without end_header is not one.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

Header parse_header(std::string_view bytes, const std::string& file, const Limits& limits) {
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n")
    fail(ErrorCode::parse, file, "header", "not a PLY file: the first line must be 'ply'");

  Header h;
  bool have_format = false;
  std::size_t pos = bytes[3] == '\n' ? 4 : 5;
  std::size_t line_no = 1;
  for (;;) {
    const std::size_t nl = pos > kMaxHeaderBytes ? std::string_view::npos : bytes.find('\n', pos);
    if (nl == std::string_view::npos)
      fail(
          ErrorCode::parse, file, "header", "missing 'end_header' (the header is truncated or this is not a PLY file)");
    std::string_view line = bytes.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl + 1;
    ++line_no;
    const auto tok = split_ws(line);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") break;
    if (key == "format") {
      if (tok.size() != 3) fail(ErrorCode::parse, file, "header.format", "expected 'format <type> 1.0'");
      if (tok[1] == "ascii")
        h.format = Format::ascii;
      else if (tok[1] == "binary_little_endian")
        h.format = Format::binary_le;
      else if (tok[1] == "binary_big_endian")
        h.format = Format::binary_be;
      else
        fail(ErrorCode::parse, file, "header.format",
            "unknown format '" + std::string(tok[1]) + "' (expected ascii, binary_little_endian or binary_big_endian)");
      if (tok[2] != "1.0" && tok[2] != "1")
        fail(ErrorCode::unsupported, file, "header.format",
            "PLY version '" + std::string(tok[2]) + "' is not supported (only 1.0)");
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3)
        fail(ErrorCode::parse, file, "header.line " + std::to_string(line_no), "expected 'element <name> <count>'");
      Element e;
      e.name = std::string(tok[1]);
      const std::string field = "header.element " + e.name;
      const std::string_view c = tok[2];
      const auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), e.count);
      if (ec == std::errc::result_out_of_range)
        fail(ErrorCode::limit, file, field, "element count '" + std::string(c) + "' is absurdly large");
      if (ec != std::errc() || ptr != c.data() + c.size())
        fail(ErrorCode::parse, file, field, "element count '" + std::string(c) + "' is not a non-negative integer");
      const std::size_t max = e.name == "vertex" ? limits.max_ply_vertices : limits.max_ply_faces;
      if (e.count > max)
        fail(ErrorCode::limit, file, field,
            "the header declares " + std::to_string(e.count) + " '" + e.name + "' elements, more than the limit of " +
                std::to_string(max));
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty())
        fail(ErrorCode::parse, file, "header.line " + std::to_string(line_no), "'property' before any 'element'");
      Element& e = h.elements.back();
      const std::string field = "header.element " + e.name + ".property";
      Property p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5)
          fail(ErrorCode::parse, file, field, "expected 'property list <count type> <item type> <name>'");
        p.name = std::string(tok[4]);
        const auto ct = parse_scalar(tok[2]);
        const auto it = parse_scalar(tok[3]);
        if (!ct || !is_integral(*ct))
          fail(ErrorCode::parse, file, field + " " + p.name,
              "list count type '" + std::string(tok[2]) + "' is not an integer type");
        if (!it)
          fail(ErrorCode::parse, file, field + " " + p.name, "unknown property type '" + std::string(tok[3]) + "'");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
      } else {
        if (tok.size() != 3) fail(ErrorCode::parse, file, field, "expected 'property <type> <name>'");
        p.name = std::string(tok[2]);
        const auto t = parse_scalar(tok[1]);
        if (!t)
          fail(ErrorCode::parse, file, field + " " + p.name, "unknown property type '" + std::string(tok[1]) + "'");
        p.type = *t;
      }
      e.props.push_back(std::move(p));
    } else {
      fail(ErrorCode::parse, file, "header.line " + std::to_string(line_no),
          "unknown header keyword '" + std::string(key) + "'");
    }
  }
  if (!have_format) fail(ErrorCode::parse, file, "header.format", "the header has no 'format' line");
  h.data_offset = pos;
  return h;
}

// Reads the values of the data section; every read is bounds-checked.
class Reader {
 public:
  Reader(std::string_view data, Format f) : data_(data), format_(f) {}

  std::size_t remaining() const { return data_.size() - pos_; }

  /// Reads one value as double; false at the end of the data (or, for ascii, on a bad token).
  bool value(Scalar s, double& out) {
    if (format_ == Format::ascii) return ascii_value(out);
    const std::size_t n = size_of(s);
    if (remaining() < n) return false;
    std::array<unsigned char, 8> b{};
    std::memcpy(b.data(), data_.data() + pos_, n);
    pos_ += n;
    const bool file_le = format_ == Format::binary_le;
    if (file_le != (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (s) {
      case Scalar::i8: {
        std::int8_t v;
        std::memcpy(&v, b.data(), 1);
        out = v;
        break;
      }
      case Scalar::u8: {
        std::uint8_t v;
        std::memcpy(&v, b.data(), 1);
        out = v;
        break;
      }
      case Scalar::i16: {
        std::int16_t v;
        std::memcpy(&v, b.data(), 2);
        out = v;
        break;
      }
      case Scalar::u16: {
        std::uint16_t v;
        std::memcpy(&v, b.data(), 2);
        out = v;
        break;
      }
      case Scalar::i32: {
        std::int32_t v;
        std::memcpy(&v, b.data(), 4);
        out = v;
        break;
      }
      case Scalar::u32: {
        std::uint32_t v;
        std::memcpy(&v, b.data(), 4);
        out = v;
        break;
      }
      case Scalar::f32: {
        float v;
        std::memcpy(&v, b.data(), 4);
        out = static_cast<double>(v);
        break;
      }
      case Scalar::f64: {
        std::memcpy(&out, b.data(), 8);
        break;
      }
    }
    return true;
  }

  /// For ascii: the last read failed on a token that is not a number (not on the end of data).
  bool bad_token() const { return bad_token_; }
  std::string_view last_token() const { return token_; }

 private:
  bool ascii_value(double& out) {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    if (pos_ >= data_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    token_ = data_.substr(b, pos_ - b);
    const char* first = token_.data();
    const char* last = token_.data() + token_.size();
    if (*first == '+') ++first;  // from_chars rejects a leading '+', PLY writers may emit one
    const auto [ptr, ec] = std::from_chars(first, last, out);
    if (ec != std::errc() || ptr != last) {
      bad_token_ = true;
      return false;
    }
    return true;
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  std::string_view data_;
  Format format_;
  std::size_t pos_ = 0;
  bool bad_token_ = false;
  std::string_view token_;
};

}  // namespace

PlyMesh read_ply_buffer(std::string_view bytes, const std::string& file, const Limits& limits) {
  if (bytes.size() > limits.max_file_bytes)
    fail(ErrorCode::limit, file, "",
        "PLY data of " + std::to_string(bytes.size()) + " bytes exceeds the limit of " +
            std::to_string(limits.max_file_bytes));
  const Header h = parse_header(bytes, file, limits);

  const Element* vertex = nullptr;
  for (const Element& e : h.elements)
    if (e.name == "vertex" && !vertex) vertex = &e;
  if (!vertex) fail(ErrorCode::parse, file, "header", "the file has no 'vertex' element");
  static constexpr std::array<const char*, 3> kAxis = {"x", "y", "z"};
  std::array<std::size_t, 3> xyz{};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string field = std::string("header.element vertex.property ") + kAxis[a];
    const auto it =
        std::find_if(vertex->props.begin(), vertex->props.end(), [&](const Property& p) { return p.name == kAxis[a]; });
    if (it == vertex->props.end())
      fail(ErrorCode::parse, file, field, std::string("the vertex element has no '") + kAxis[a] + "' property");
    if (it->is_list) fail(ErrorCode::parse, file, field, "a vertex coordinate must be a scalar property, not a list");
    xyz[a] = static_cast<std::size_t>(it - vertex->props.begin());
  }

  PlyMesh mesh;
  Reader r(bytes.substr(h.data_offset), h.format);
  bool vertices_read = false;
  for (const Element& e : h.elements) {
    if (e.props.empty() || e.count == 0) continue;
    // The least bytes one element can take; a header promising more elements than the data can
    // hold is rejected here, before anything is reserved.
    std::uint64_t min_bytes = 0;
    for (const Property& p : e.props) min_bytes += p.is_list ? size_of(p.count_type) : size_of(p.type);
    std::uint64_t avail = r.remaining();
    if (h.format == Format::ascii) {
      min_bytes = 2 * e.props.size();  // a digit and a separator per value
      avail += 1;                      // the last value needs no separator
    }
    if (e.count > avail / min_bytes)
      fail(ErrorCode::parse, file, e.name,
          "truncated: the header declares " + std::to_string(e.count) + " '" + e.name + "' elements (at least " +
              std::to_string(min_bytes) + " bytes each) but only " + std::to_string(r.remaining()) +
              " bytes of data remain");
    const bool is_vertex = &e == vertex;
    const bool is_face = e.name == "face";
    const std::size_t nv = mesh.vertices.size();
    if (is_vertex) mesh.vertices.reserve(static_cast<std::size_t>(e.count));
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::array<double, 3> pos{0.0, 0.0, 0.0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        const auto field = [&] { return e.name + "[" + std::to_string(i) + "]." + p.name; };
        const auto fail_read = [&](const char* what) {
          if (r.bad_token())
            fail(ErrorCode::parse, file, field(), "'" + std::string(r.last_token()) + "' is not a number");
          fail(ErrorCode::parse, file, field(),
              std::string("truncated: the data ends inside ") + what + " (the header declares " +
                  std::to_string(e.count) + " '" + e.name + "' elements)");
        };
        double v = 0.0;
        if (!p.is_list) {
          if (!r.value(p.type, v)) fail_read("this value");
          if (is_vertex)
            for (std::size_t a = 0; a < 3; ++a)
              if (xyz[a] == k) pos[a] = v;
          continue;
        }
        if (!r.value(p.count_type, v)) fail_read("this list's length");
        if (v < 0 || v != std::floor(v) || v > 4294967295.0)
          fail(ErrorCode::parse, file, field(), "list length is not a non-negative integer");
        const auto n = static_cast<std::uint64_t>(v);
        if (h.format != Format::ascii && n > r.remaining() / size_of(p.type)) fail_read("this list");
        const bool check_index = is_face && vertices_read && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (std::uint64_t q = 0; q < n; ++q) {
          if (!r.value(p.type, v)) fail_read("this list");
          if (check_index && (v < 0 || v >= static_cast<double>(nv) || v != std::floor(v)))
            fail(ErrorCode::invalid, file, field() + "[" + std::to_string(q) + "]",
                "vertex index " + std::to_string(v) + " is outside [0, " + std::to_string(nv) + ")");
        }
      }
      if (is_vertex) {
        for (std::size_t a = 0; a < 3; ++a)
          if (!std::isfinite(pos[a]) || std::abs(pos[a]) > static_cast<double>(std::numeric_limits<float>::max()))
            fail(ErrorCode::invalid, file, "vertex[" + std::to_string(i) + "]." + kAxis[a],
                "coordinate is not a finite number");
        mesh.vertices.emplace_back(static_cast<float>(pos[0]), static_cast<float>(pos[1]), static_cast<float>(pos[2]));
      }
    }
    if (is_vertex) vertices_read = true;
    if (is_face) mesh.face_count += static_cast<std::size_t>(e.count);
  }
  return mesh;
}

PlyMesh read_ply(const std::string& path, const Limits& limits) {
  const std::string bytes = read_file(path, limits);
  return read_ply_buffer(bytes, path, limits);
}

}  // namespace csg::io
