// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Reader for Stanford PLY: `ascii`, `binary_little_endian` and `binary_big_endian`.
///
/// The `vertex` element must have scalar properties x, y, z (any numeric type); the `face`
/// element's list property `vertex_indices` (or `vertex_index`) gives the polygons, which are
/// triangulated. Every other element and property (normals, colours, edges, materials, ...) is
/// skipped by its size. Elements may come in any order.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <istream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"
#include "descry/io/triangulate_polygon.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

namespace detail {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

inline std::optional<Type> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::i8;
  if (s == "uchar" || s == "uint8") return Type::u8;
  if (s == "short" || s == "int16") return Type::i16;
  if (s == "ushort" || s == "uint16") return Type::u16;
  if (s == "int" || s == "int32") return Type::i32;
  if (s == "uint" || s == "uint32") return Type::u32;
  if (s == "float" || s == "float32") return Type::f32;
  if (s == "double" || s == "float64") return Type::f64;
  return std::nullopt;
}
inline std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 0;
}
inline bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f32;  // item type for lists
  bool is_list = false;
  Type count_type = Type::u8;  // lists only
  std::int64_t line = 0;       // header line, for error messages
};
struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> props;
  std::int64_t line = 0;  // header line, for error messages
};
enum class Format { ascii, binary_le, binary_be };

/// What is being read, for error messages; the text is only assembled when an error occurs
/// (building it per value would dominate the reading time).
struct What {
  What(const char* t) : text(t) {}  // NOLINT(google-explicit-constructor): plain labels
  What(const char* t, const std::string& p, const std::string& e, std::int64_t i)
      : text(t), prop(&p), element(&e), index(i) {}
  const char* text;
  const std::string* prop = nullptr;
  const std::string* element = nullptr;
  std::int64_t index = -1;
  std::string str() const {
    std::string s = text;
    if (prop) {
      s += " '";
      s += *prop;
      s += '\'';
    }
    if (element) {
      s += " of ";
      s += *element;
      s += ' ';
      s += std::to_string(index);
    }
    return s;
  }
};

/// Sequential reader of the body, binary or ASCII, that reports positions in errors.
class Body {
 public:
  Body(std::string_view data, std::size_t start, Format fmt, std::int64_t first_line, const std::string& name)
      : data_(data), pos_(start), fmt_(fmt), line_(first_line), name_(name) {}

  std::size_t remaining() const { return data_.size() - pos_; }

  [[noreturn]] void fail(const std::string& reason) const { throw IoError(name_, where(), reason); }
  std::string where() const { return where({pos_, line_}); }
  /// A position to report later (cheap, unlike formatting where() in advance).
  struct Mark {
    std::size_t pos;
    std::int64_t line;
  };
  Mark mark() {
    if (fmt_ == Format::ascii) skip_space();  // so the mark names the line of the next token
    return {pos_, line_};
  }
  std::string where(Mark m) const {
    return fmt_ == Format::ascii ? "line " + std::to_string(m.line) : "byte " + std::to_string(m.pos);
  }

  /// Reads one value of type t as a double (integers are exact up to 2^53).
  double value(Type t, const What& what) {
    if (fmt_ == Format::ascii) {
      const std::string_view tok = token(what);
      if (is_integer(t)) {
        const auto v = detail::parse_int(tok);
        if (!v) fail(what.str() + ": " + detail::quote(tok) + " is not an integer");
        return static_cast<double>(*v);
      }
      const auto v = detail::parse_double(tok);
      if (!v) fail(what.str() + ": " + detail::quote(tok) + " is not a number");
      return *v;
    }
    const std::size_t n = size_of(t);
    if (remaining() < n) fail("file ends inside " + what.str() + " (truncated)");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    if ((fmt_ == Format::binary_be) == (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    pos_ += n;
    switch (t) {
      case Type::i8: {
        std::int8_t v;
        std::memcpy(&v, b, 1);
        return v;
      }
      case Type::u8:
        return b[0];
      case Type::i16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::u16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::i32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::u32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::f32: {
        float v;
        std::memcpy(&v, b, 4);
        return static_cast<double>(v);
      }
      case Type::f64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }
  /// Reads an integer-typed value (list counts, indices) exactly: an ASCII token is parsed as a
  /// 64-bit integer (never through a double, which could not hold it), a binary one is at most
  /// 32 bits wide.
  std::int64_t integer(Type t, const What& what) {
    if (fmt_ == Format::ascii) {
      const std::string_view tok = token(what);
      const auto v = detail::parse_int(tok);
      if (!v) fail(what.str() + ": " + detail::quote(tok) + " is not an integer");
      return *v;
    }
    return static_cast<std::int64_t>(value(t, what));
  }

  /// Skips n items of type t, after checking that they can be there.
  void skip(Type t, std::int64_t n, const What& what) {
    if (n < 0) fail(what.str() + ": negative list length " + std::to_string(n));
    if (fmt_ == Format::ascii) {
      if (static_cast<std::uint64_t>(n) > remaining() / 2 + 1)
        fail(what.str() + ": list longer than the file");
      for (std::int64_t i = 0; i < n; ++i) token(what);
      return;
    }
    if (static_cast<std::uint64_t>(n) > remaining() / size_of(t))
      fail(what.str() + ": list of " + std::to_string(n) +
           " items runs past the end of the file (truncated)");
    pos_ += static_cast<std::size_t>(n) * size_of(t);
  }

  /// True if only whitespace (ASCII) or nothing (binary) is left.
  bool at_end() {
    if (fmt_ == Format::binary_le || fmt_ == Format::binary_be) return pos_ == data_.size();
    skip_space();
    return pos_ == data_.size();
  }

 private:
  void skip_space() {
    while (pos_ < data_.size() && detail::is_space(data_[pos_])) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view token(const What& what) {
    skip_space();
    if (pos_ == data_.size()) fail("file ends inside " + what.str() + " (truncated)");
    const std::size_t b = pos_;
    while (pos_ < data_.size() && !detail::is_space(data_[pos_])) ++pos_;
    return data_.substr(b, pos_ - b);
  }

  std::string_view data_;
  std::size_t pos_;
  Format fmt_;
  std::int64_t line_;
  const std::string& name_;
};

}  // namespace detail

namespace detail {

// Which element holds the vertices and faces, and which of their properties are x, y, z and the
// corner list. \throws IoError naming the header line of the problem.
struct PlyLayout {
  const Element* vertex_el = nullptr;
  const Element* face_el = nullptr;
  int xyz[3] = {-1, -1, -1};
  int face_list = -1;
};
inline PlyLayout ply_layout(const std::vector<Element>& elements, std::int64_t end_header_line,
                            const std::string& name) {
  auto header_fail = [&](std::int64_t at, const std::string& reason) -> void {
    throw IoError(name, "line " + std::to_string(at), reason);
  };
  PlyLayout L;
  const Element*& vertex_el = L.vertex_el;
  const Element*& face_el = L.face_el;
  int* xyz = L.xyz;
  int& face_list = L.face_list;
  for (const Element& el : elements) {
    if (el.name == "vertex") {
      vertex_el = &el;
      for (std::size_t i = 0; i < el.props.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (el.props[i].name == std::string(1, static_cast<char>('x' + k))) {
            if (el.props[i].is_list)
              header_fail(el.props[i].line, "vertex property '" + el.props[i].name + "' is a list");
            xyz[k] = static_cast<int>(i);
          }
    } else if (el.name == "face") {
      face_el = &el;
      for (std::size_t i = 0; i < el.props.size(); ++i) {
        const Property& p = el.props[i];
        if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
        if (!p.is_list) header_fail(p.line, "face property '" + p.name + "' is not a list");
        if (face_list >= 0)
          header_fail(p.line, "face element has both 'vertex_indices' and 'vertex_index' (line " +
                                  std::to_string(el.props[static_cast<std::size_t>(face_list)].line) + ")");
        if (!is_integer(p.type)) header_fail(p.line, "face vertex indices have a floating-point type");
        face_list = static_cast<int>(i);
      }
      if (face_list < 0 && el.count > 0)
        header_fail(el.line, "face element has no 'vertex_indices' list property");
    }
  }
  if (!vertex_el) header_fail(end_header_line, "no 'vertex' element");
  for (int k = 0; k < 3; ++k)
    if (xyz[k] < 0)
      header_fail(vertex_el->line, std::string("vertex element has no '") + char('x' + k) + "' property");
  return L;
}

// Every element's minimum size times its count must fit in the bytes that follow the header, so a
// forged count is refused before anything is allocated. \throws IoError.
inline void check_ply_counts(const std::vector<Element>& elements, const Body& body, bool binary,
                             const std::string& name) {
  std::uint64_t need = 0;
  for (const Element& el : elements) {
    std::uint64_t min_bytes = 0;
    for (const Property& p : el.props) min_bytes += binary ? size_of(p.is_list ? p.count_type : p.type) : 2;
    if (el.count > std::numeric_limits<Index>::max())
      throw IoError(name, "",
                    "header announces " + std::to_string(el.count) + " '" + el.name +
                        "' elements, more than descry's index type supports");
    need += min_bytes * static_cast<std::uint64_t>(el.count);
    if (need > body.remaining() + 1)
      throw IoError(name, body.where(),
                    "header announces " + std::to_string(el.count) + " '" + el.name + "' elements but only " +
                        std::to_string(body.remaining()) + " bytes follow (file truncated or count wrong)");
  }
}

// The polygons (corner lists `corners` split at `offsets`) triangulated into mesh.F, after checking
// every index against the vertex count (faces read before the vertices are checked only here).
// \throws IoError for an index outside [0, nv) or too many corners.
inline void ply_triangulate(EigenMesh& mesh, const std::vector<Index>& corners,
                            const std::vector<Index>& offsets, Index nv, const std::string& name) {
  if (corners.size() > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
    throw IoError(name, "", "too many face corners");
  std::vector<Index> tris;
  tris.reserve(corners.size());
  auto pos_of = [&](Index v) -> Vector3 { return mesh.V.row(v).transpose(); };
  for (std::size_t f = 0; f + 1 < offsets.size(); ++f) {
    const std::span<const Index> poly(corners.data() + offsets[f], corners.data() + offsets[f + 1]);
    for (const Index v : poly)  // faces read before the vertex element are checked here
      if (v >= nv)
        throw IoError(name, "",
                      "face " + std::to_string(f) + ": vertex index " + std::to_string(v) + " outside [0, " +
                          std::to_string(nv) + ")");
    triangulate_polygon(poly, pos_of, tris);
  }
  mesh.F.resize(static_cast<Index>(tris.size() / 3), 3);
  for (std::size_t t = 0; t < tris.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) mesh.F(static_cast<Index>(t), k) = tris[3 * t + k];
}

// The n corner indices of face i (its list length already read at `before`), appended to
// `corners`; nv < 0 while the vertex element is still unread. \throws IoError.
inline void read_ply_face(Body& body, Body::Mark before, Type type, std::int64_t n, std::int64_t i, Index nv,
                          bool binary, const std::string& name, std::vector<Index>& corners) {
  if (n < 3)
    throw IoError(
        name, body.where(before),
        "face " + std::to_string(i) + " has " + std::to_string(n) + " corners (a polygon needs at least 3)");
  const std::uint64_t min_item = binary ? size_of(type) : 2;
  if (static_cast<std::uint64_t>(n) > (body.remaining() + 1) / min_item)
    throw IoError(name, body.where(before),
                  "face " + std::to_string(i) + " announces " + std::to_string(n) +
                      " corners, more than the file holds (truncated)");
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t d = body.integer(type, "face vertex index");
    if (d < 0 || (nv >= 0 && d >= nv) || d > std::numeric_limits<Index>::max())
      throw IoError(name, body.where(),
                    "face " + std::to_string(i) + ": vertex index " + std::to_string(d) + " outside [0, " +
                        (nv >= 0 ? std::to_string(nv) : std::string("#V")) + ")");
    corners.push_back(static_cast<Index>(d));
  }
}

}  // namespace detail

namespace detail {

/// A PLY header as read: the format, the elements in file order, where the body starts.
struct PlyHeader {
  Format fmt = Format::ascii;
  std::vector<Element> elements;
  std::size_t body_pos = 0;   ///< offset of the first body byte (may equal the file size)
  std::int64_t end_line = 0;  ///< line number of `end_header`
};

/// Throws the header's IoError: `name`, "line N", `reason`.
[[noreturn]] inline void ply_header_fail(const std::string& name, std::int64_t line,
                                         const std::string& reason) {
  throw IoError(name, "line " + std::to_string(line), reason);
}

/// One `format` line (tokens `tok`) into `fmt`. \throws IoError for a second format line, a
/// wrong token count, an unknown format or a version other than 1.0.
inline void ply_header_format(const std::vector<std::string_view>& tok, std::int64_t line_no,
                              std::int64_t& format_line, std::optional<Format>& fmt,
                              const std::string& name) {
  auto fail = [&](const std::string& reason) { ply_header_fail(name, line_no, reason); };
  if (fmt) fail("second 'format' line (the first is line " + std::to_string(format_line) + ")");
  if (tok.size() != 3) fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
  if (tok[1] == "ascii")
    fmt = Format::ascii;
  else if (tok[1] == "binary_little_endian")
    fmt = Format::binary_le;
  else if (tok[1] == "binary_big_endian")
    fmt = Format::binary_be;
  else
    fail("unknown PLY format " + quote(tok[1]));
  if (tok[2] != "1.0" && tok[2] != "1") fail("PLY version " + quote(tok[2]) + " is not supported (only 1.0)");
  format_line = line_no;
}

/// One `element NAME COUNT` line appended to `elements`. \throws IoError for a malformed or
/// negative count or a name declared twice (which one would hold the vertices is ambiguous, so
/// it is refused rather than one of them being ignored or half read).
inline void ply_header_element(const std::vector<std::string_view>& tok, std::int64_t line_no,
                               std::vector<Element>& elements, const std::string& name) {
  auto fail = [&](const std::string& reason) { ply_header_fail(name, line_no, reason); };
  if (tok.size() != 3) fail("expected 'element NAME COUNT'");
  const auto c = parse_int(tok[2]);
  if (!c) fail("element count " + quote(tok[2]) + " is not an integer");
  if (*c < 0) fail("negative element count " + std::to_string(*c) + " for '" + std::string(tok[1]) + "'");
  for (const Element& e : elements)
    if (e.name == tok[1])
      fail("element " + quote(tok[1]) + " declared twice (first on line " + std::to_string(e.line) + ")");
  elements.push_back({std::string(tok[1]), *c, {}, line_no});
}

/// One `property TYPE NAME` or `property list COUNT_TYPE ITEM_TYPE NAME` line, added to the last
/// element. \throws IoError for a property before any element, a malformed line, an unknown type,
/// a non-integer list count type or a name declared twice in the element.
inline void ply_header_property(const std::vector<std::string_view>& tok, std::int64_t line_no,
                                std::vector<Element>& elements, const std::string& name) {
  auto fail = [&](const std::string& reason) { ply_header_fail(name, line_no, reason); };
  if (elements.empty()) fail("property before any element");
  Property p;
  if (tok.size() >= 2 && tok[1] == "list") {
    if (tok.size() != 5) fail("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
    const auto ct = parse_type(tok[2]), it = parse_type(tok[3]);
    if (!ct) fail("unknown PLY property type " + quote(tok[2]));
    if (!it) fail("unknown PLY property type " + quote(tok[3]));
    if (!is_integer(*ct)) fail("list count type " + quote(tok[2]) + " is not an integer type");
    p = {std::string(tok[4]), *it, true, *ct, line_no};
  } else {
    if (tok.size() != 3) fail("expected 'property TYPE NAME'");
    const auto t = parse_type(tok[1]);
    if (!t) fail("unknown PLY property type " + quote(tok[1]));
    p = {std::string(tok[2]), *t, false, Type::u8, line_no};
  }
  Element& el = elements.back();
  for (const Property& q : el.props)
    if (q.name == p.name)
      fail("property " + quote(p.name) + " of element '" + el.name + "' declared twice (first on line " +
           std::to_string(q.line) + ")");
  el.props.push_back(std::move(p));
}

/// The header (always ASCII lines, \n or \r\n), from the magic line to `end_header`.
/// \throws IoError naming the line for anything the line parsers refuse, an unknown keyword, a
/// missing magic, `end_header` or `format` line.
inline PlyHeader parse_ply_header(std::string_view bytes, const std::string& name) {
  std::size_t pos = 0;
  std::int64_t line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= bytes.size()) return false;
    std::size_t e = bytes.find('\n', pos);
    if (e == std::string_view::npos) e = bytes.size();
    line = bytes.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = e + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (bytes.size() < 3 || bytes.substr(0, 3) != "ply" || !next_line(line) || trim(line) != "ply")
    throw IoError(name, "line 1", "not a PLY file (first line is not 'ply')");
  std::optional<Format> fmt;
  std::int64_t format_line = 0;
  PlyHeader h;
  std::vector<std::string_view> tok;
  bool ended = false;
  while (next_line(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      ended = true;
      break;
    }
    if (kw == "format")
      ply_header_format(tok, line_no, format_line, fmt, name);
    else if (kw == "element")
      ply_header_element(tok, line_no, h.elements, name);
    else if (kw == "property")
      ply_header_property(tok, line_no, h.elements, name);
    else
      ply_header_fail(name, line_no, "unknown PLY header line starting with " + quote(kw));
  }
  if (!ended) ply_header_fail(name, line_no, "header has no 'end_header' (truncated or not PLY)");
  if (!fmt) ply_header_fail(name, line_no, "header has no 'format' line");
  h.fmt = *fmt;
  h.body_pos = std::min(pos, bytes.size());
  h.end_line = line_no;
  return h;
}

/// One scalar property value of element row `i`: stored into `mesh.V` when it is a vertex's
/// x, y or z. \throws IoError (from `body`) for a malformed value, or for a non-finite coordinate.
inline void read_ply_scalar(Body& body, const Property& p, const Element& el, std::int64_t i, int pi,
                            const int* xyz, bool is_v, EigenMesh& mesh, const std::string& name) {
  const double d = body.value(p.type, What("property", p.name, el.name, i));
  if (!is_v) return;
  for (int k = 0; k < 3; ++k)
    if (pi == xyz[k]) {
      if (!std::isfinite(d))
        throw IoError(name, body.where(),
                      "vertex " + std::to_string(i) + " has a non-finite coordinate '" + p.name +
                          "' (NaN, infinite or beyond +-1.8e308)");
      mesh.V(static_cast<Index>(i), k) = d;
    }
}

/// The body: every element in file order; vertex coordinates into `mesh.V`, the face element's
/// corner lists into `corners`/`offsets` (CSR), everything else skipped. Returns #V.
/// \throws IoError (from `body`) naming the line or byte offset for malformed or truncated data.
inline Index read_ply_body(Body& body, const std::vector<Element>& elements, const PlyLayout& L, bool binary,
                           EigenMesh& mesh, std::vector<Index>& corners, std::vector<Index>& offsets,
                           const std::string& name) {
  Index nv = -1;  // known once the vertex element is read
  for (const Element& el : elements) {
    const bool is_v = &el == L.vertex_el, is_f = &el == L.face_el;
    if (is_v) mesh.V.resize(static_cast<Index>(el.count), 3);
    if (is_f) offsets.reserve(static_cast<std::size_t>(el.count) + 1);
    // An element without properties occupies no bytes: nothing to read however large its count.
    const std::int64_t count = el.props.empty() ? 0 : el.count;
    for (std::int64_t i = 0; i < count; ++i) {
      for (std::size_t pi = 0; pi < el.props.size(); ++pi) {
        const Property& p = el.props[pi];
        if (!p.is_list) {
          read_ply_scalar(body, p, el, i, static_cast<int>(pi), L.xyz, is_v, mesh, name);
          continue;
        }
        const Body::Mark before = body.mark();
        const std::int64_t n = body.integer(p.count_type, "list length");
        if (is_f && static_cast<int>(pi) == L.face_list) {
          read_ply_face(body, before, p.type, n, i, nv, binary, name, corners);
          offsets.push_back(static_cast<Index>(corners.size()));
        } else {
          body.skip(p.type, n, What("list", p.name, el.name, i));
        }
      }
    }
    if (is_v) nv = static_cast<Index>(el.count);
  }
  return nv;
}

}  // namespace detail

/// Parses PLY bytes held in memory.
/// \param bytes the file's bytes
/// \param name  file name used in error messages
/// \returns the triangulated mesh; V in the file's units (metres by descry's convention)
/// \throws IoError naming `name`, the header line, body line (ASCII) or byte offset (binary)
///   and the reason for: missing magic or format, unknown property types, malformed header
///   lines, negative counts or counts that cannot fit in the remaining bytes, truncation,
///   non-numeric or NaN/Inf coordinates, faces with fewer than 3 corners or indices outside
///   [0, #V), a missing vertex element or x/y/z property, and bytes after the last element.
inline EigenMesh parse_ply(std::string_view bytes, const std::string& name = "<memory>") {
  const detail::PlyHeader h = detail::parse_ply_header(bytes, name);
  // Which element/property is what (names are unique per level, checked by the header parser).
  const detail::PlyLayout L = detail::ply_layout(h.elements, h.end_line, name);
  detail::Body body(bytes, h.body_pos, h.fmt, h.end_line + 1, name);
  const bool binary = h.fmt != detail::Format::ascii;
  detail::check_ply_counts(h.elements, body, binary, name);  // before anything is allocated
  EigenMesh mesh;
  std::vector<Index> corners, offsets{0};
  const Index nv = detail::read_ply_body(body, h.elements, L, binary, mesh, corners, offsets, name);
  if (!body.at_end())
    throw IoError(name, body.where(), "unexpected data after the last element (counts wrong?)");
  detail::ply_triangulate(mesh, corners, offsets, nv, name);
  return mesh;
}

/// Reads PLY from a stream (read to its end). \throws IoError as parse_ply, or if the stream is empty.
inline EigenMesh read_ply(std::istream& in, const std::string& name = "<stream>") {
  return parse_ply(detail::load_stream(in, name), name);
}

/// Reads a PLY file. \throws IoError as parse_ply, or for a missing/unreadable/empty file.
inline EigenMesh read_ply(const std::filesystem::path& path) {
  return parse_ply(detail::load_file(path), path.string());
}

}  // namespace descry
