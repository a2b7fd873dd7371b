// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Reader for STL, ASCII and binary. STL stores each triangle with its own three corners, so
/// corners at exactly the same position are welded into one vertex (first occurrence order),
/// which makes the result an indexed mesh with real topology. Facet normals are ignored (the
/// corner order defines orientation). Facets whose corners weld together are kept, so
/// validate() can report them; drop them with drop_degenerate_faces (mesh/cleanup.hpp).
///
/// A file is binary when its size is exactly 84 + 50 * (triangle count in bytes 80..83), else
/// ASCII if it starts with `solid`; a binary header may itself start with "solid".

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <istream>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"
#include "descry/io/triangulate_polygon.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

namespace detail {

/// Welds corners by exact position (-0.0 and 0.0 are the same point).
class Welder {
 public:
  explicit Welder(std::size_t expected) { map_.reserve(expected); }
  Index add(const Vector3& p) {
    const Key k{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    const auto [it, inserted] = map_.try_emplace(k, static_cast<Index>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  std::size_t size() const { return points_.size(); }
  const Vector3& point(Index i) const { return points_[static_cast<std::size_t>(i)]; }
  VertexMatrix matrix() const {
    VertexMatrix V(static_cast<Index>(points_.size()), 3);
    for (std::size_t i = 0; i < points_.size(); ++i) V.row(static_cast<Index>(i)) = points_[i].transpose();
    return V;
  }

 private:
  using Key = std::array<double, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const double d : k) {
        h ^= std::bit_cast<std::uint64_t>(d) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<Key, Index, Hash> map_;
  std::vector<Vector3> points_;
};

inline EigenMesh finish(const Welder& w, const std::vector<Index>& tris) {
  EigenMesh m;
  m.V = w.matrix();
  m.F.resize(static_cast<Index>(tris.size() / 3), 3);
  for (std::size_t t = 0; t < tris.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) m.F(static_cast<Index>(t), k) = tris[3 * t + k];
  return m;
}

inline EigenMesh parse_binary(std::string_view b, const std::string& name) {
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  if (n > static_cast<std::uint32_t>(std::numeric_limits<Index>::max() / 3))
    throw IoError(name, "byte 80",
                  "binary STL announces " + std::to_string(n) + " triangles, more than supported");
  Welder w(static_cast<std::size_t>(n) * 3 / 2 + 1);
  std::vector<Index> tris;
  tris.reserve(static_cast<std::size_t>(n) * 3);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t base = 84 + 50 * static_cast<std::size_t>(t);
    for (int c = 0; c < 3; ++c) {
      Vector3 p;
      for (int k = 0; k < 3; ++k) {
        const std::size_t at = base + 12 + 12 * c + 4 * k;
        std::uint32_t bits;
        std::memcpy(&bits, b.data() + at, 4);
        if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
        const float f = std::bit_cast<float>(bits);
        if (!std::isfinite(f))
          throw IoError(name, "byte " + std::to_string(at),
                        "triangle " + std::to_string(t) + " has a non-finite coordinate");
        p[k] = static_cast<double>(f);
      }
      tris.push_back(w.add(p));
    }
  }
  return finish(w, tris);
}

inline EigenMesh parse_ascii(std::string_view text, const std::string& name) {
  using detail::quote;
  detail::LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  auto fail = [&](const std::string& reason) -> void { throw IoError(name, cur.where(), reason); };
  // Any line holds at least a keyword and a newline: bounds the reservation by the file size.
  Welder w(text.size() / 64 + 1);
  std::vector<Index> tris, poly;
  enum class State { before_solid, in_solid, in_facet, in_loop, after_loop, done };
  State st = State::before_solid;
  std::int64_t facets = 0;
  auto pos = [&](Index i) -> Vector3 { return w.point(i); };
  while (cur.next(line)) {
    detail::split(line, tok);
    const std::string kw = detail::to_lower(tok[0]);
    switch (st) {
      case State::before_solid:
      case State::done:
        if (kw != "solid") fail("expected 'solid', found " + quote(tok[0]));
        st = State::in_solid;
        break;
      case State::in_solid:
        if (kw == "endsolid") {
          st = State::done;
        } else if (kw == "facet") {
          st = State::in_facet;
        } else {
          fail("expected 'facet' or 'endsolid', found " + quote(tok[0]));
        }
        break;
      case State::in_facet:
        if (kw != "outer" || tok.size() < 2 || detail::to_lower(tok[1]) != "loop")
          fail("expected 'outer loop', found " + quote(line));
        st = State::in_loop;
        poly.clear();
        break;
      case State::in_loop:
        if (kw == "vertex") {
          if (tok.size() != 4) fail("expected 'vertex x y z'");
          Vector3 p;
          for (int k = 0; k < 3; ++k) {
            const auto x = detail::parse_double(tok[k + 1]);
            if (!x) fail("coordinate " + quote(tok[k + 1]) + " is not a number");
            if (!std::isfinite(*x)) fail(detail::nonfinite_coordinate(tok[k + 1]));
            p[k] = *x;
          }
          poly.push_back(w.add(p));
        } else if (kw == "endloop") {
          if (poly.size() < 3)
            fail("facet " + std::to_string(facets) + " has " + std::to_string(poly.size()) +
                 " vertices (a polygon needs at least 3)");
          triangulate_polygon(poly, pos, tris);
          st = State::after_loop;
        } else {
          fail("expected 'vertex' or 'endloop', found " + quote(tok[0]));
        }
        break;
      case State::after_loop:
        if (kw != "endfacet") fail("expected 'endfacet', found " + quote(tok[0]));
        ++facets;
        st = State::in_solid;
        break;
    }
  }
  if (st != State::done) fail("file ends inside a solid (missing 'endsolid'; truncated?)");
  return finish(w, tris);
}

}  // namespace detail

/// Parses STL bytes (ASCII or binary) held in memory.
/// \param bytes the file's bytes
/// \param name  file name used in error messages
/// \returns the welded triangle mesh; V in the file's units (metres by descry's convention)
/// \throws IoError naming `name`, the line (ASCII) or byte offset (binary) and the reason for:
///   a binary size that does not match its triangle count (truncated or garbage), ASCII
///   keywords out of order, non-numeric or NaN/Inf coordinates, facets with fewer than 3
///   vertices, or a missing `endsolid`.
inline EigenMesh parse_stl(std::string_view bytes, const std::string& name = "<memory>") {
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (84 + 50 * static_cast<std::uint64_t>(n) == bytes.size()) return detail::parse_binary(bytes, name);
  }
  const std::string_view head = detail::trim(bytes.substr(0, std::min<std::size_t>(bytes.size(), 512)));
  if (detail::to_lower(head.substr(0, std::min<std::size_t>(head.size(), 5))) == "solid") {
    // A binary file whose header starts with "solid" but whose size is wrong: report as binary.
    const bool looks_binary = bytes.find('\0') != std::string_view::npos;
    if (!looks_binary) return detail::parse_ascii(bytes, name);
  }
  if (bytes.size() < 84)
    throw IoError(name, "", "not an STL file (too short for binary, no 'solid' keyword)");
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  throw IoError(name, "byte 80",
                "binary STL announces " + std::to_string(n) + " triangles (" +
                    std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes) but the file has " +
                    std::to_string(bytes.size()) + " bytes (truncated or not STL)");
}

/// Reads STL from a stream (read to its end). \throws IoError as parse_stl, or if the stream is empty.
inline EigenMesh read_stl(std::istream& in, const std::string& name = "<stream>") {
  return parse_stl(detail::load_stream(in, name), name);
}

/// Reads an STL file. \throws IoError as parse_stl, or for a missing/unreadable/empty file.
inline EigenMesh read_stl(const std::filesystem::path& path) {
  return parse_stl(detail::load_file(path), path.string());
}

}  // namespace descry
