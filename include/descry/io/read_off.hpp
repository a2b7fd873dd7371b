// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Reader for Geomview's OFF format and its COFF/NOFF/CNOFF/STOFF variants (ASCII only).
///
/// The header keyword is optional; `#` starts a comment; blank lines are skipped. Extra tokens
/// after a vertex's x y z (normals, colours, texture coordinates) and after a face's indices
/// (face colours) are ignored. Polygons are triangulated (triangulate_polygon.hpp).

#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"
#include "descry/io/triangulate_polygon.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// Parses OFF text held in memory.
/// \param text the file's bytes
/// \param name file name used in error messages
/// \returns the triangulated mesh; V in the file's units (metres by descry's convention)
/// \throws IoError naming `name`, the line and the reason for: a missing or unknown header,
///   non-numeric or negative counts, counts that cannot fit in the remaining bytes, truncation,
///   non-numeric or NaN/Inf coordinates, faces with fewer than 3 corners or indices outside
///   [0, #V), and content after the announced faces (a wrong count). Binary OFF is refused.
inline EigenMesh parse_off(std::string_view text, const std::string& name = "<memory>") {
  using detail::quote;
  detail::LineCursor cur(text);
  std::vector<std::string_view> tok;
  std::string_view line;
  auto fail = [&](const std::string& reason) -> void { throw IoError(name, cur.where(), reason); };

  if (!cur.next(line)) throw IoError(name, "", "no content (only blanks or comments)");
  detail::split(line, tok);
  std::size_t t0 = 0;
  {
    const std::string_view kw = tok[0];
    if (kw.size() >= 3 && kw.substr(kw.size() - 3) == "OFF") {
      std::string_view prefix = kw.substr(0, kw.size() - 3);
      if (prefix.starts_with("ST")) prefix.remove_prefix(2);
      if (prefix.starts_with("C")) prefix.remove_prefix(1);
      if (prefix.starts_with("N")) prefix.remove_prefix(1);
      if (prefix.starts_with("4")) fail("4D OFF (" + std::string(kw) + ") is not supported");
      if (prefix.starts_with("n")) fail("n-dimensional OFF (" + std::string(kw) + ") is not supported");
      if (!prefix.empty()) fail("unknown OFF header keyword " + quote(kw));
      t0 = 1;
      if (tok.size() > 1 && detail::to_lower(tok[1]) == "binary") fail("binary OFF is not supported");
    } else if (!detail::parse_int(kw)) {
      fail("not an OFF file: expected the 'OFF' keyword or the counts, found " + quote(kw));
    }
  }
  if (t0 == tok.size()) {  // counts on their own line
    if (!cur.next(line)) fail("file ends before the vertex/face counts");
    detail::split(line, tok);
    t0 = 0;
  }
  if (tok.size() - t0 < 2) fail("expected '#vertices #faces [#edges]' in the header");
  std::int64_t counts[2];
  for (int k = 0; k < 2; ++k) {
    const auto c = detail::parse_int(tok[t0 + k]);
    if (!c) fail("count " + quote(tok[t0 + k]) + " is not an integer");
    counts[k] = *c;
  }
  const std::int64_t nv = counts[0], nf = counts[1];
  // Any vertex or face needs at least 2 bytes (a token and a separator). That bound is loose on
  // purpose: it only has to keep a forged count from driving the allocation below, while a
  // merely truncated file still gets the precise "file ends after k of n" message.
  const std::uint64_t avail = cur.remaining_bytes();
  detail::check_count(name, cur.where(), "vertices", nv, 2, avail);
  detail::check_count(name, cur.where(), "faces", nf, 2, avail);
  if (static_cast<std::uint64_t>(nv + nf) * 2 > avail + 1)
    fail("header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces but only " + std::to_string(avail) + " bytes follow (file truncated or counts wrong)");

  EigenMesh mesh;
  mesh.V.resize(nv, 3);
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!cur.next(line))
      fail("file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices (truncated)");
    detail::split(line, tok);
    if (tok.size() < 3) fail("vertex " + std::to_string(v) + " has fewer than 3 coordinates");
    for (int k = 0; k < 3; ++k) {
      const auto x = detail::parse_double(tok[k]);
      if (!x) fail("vertex " + std::to_string(v) + ": coordinate " + quote(tok[k]) + " is not a number");
      if (!std::isfinite(*x))
        fail("vertex " + std::to_string(v) + " has " + detail::nonfinite_coordinate(tok[k]));
      mesh.V(v, k) = *x;
    }
  }

  std::vector<Index> tris;
  tris.reserve(static_cast<std::size_t>(nf) * 3);
  std::vector<Index> poly;
  auto pos = [&](Index i) -> Vector3 { return mesh.V.row(i).transpose(); };
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!cur.next(line))
      fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces (truncated)");
    detail::split(line, tok);
    const auto n = detail::parse_int(tok[0]);
    if (!n) fail("face " + std::to_string(f) + ": corner count " + quote(tok[0]) + " is not an integer");
    if (*n < 3)
      fail("face " + std::to_string(f) + " has " + std::to_string(*n) +
           " corners (a polygon needs at least 3)");
    if (*n > static_cast<std::int64_t>(tok.size()) - 1)
      fail("face " + std::to_string(f) + " announces " + std::to_string(*n) + " corners but lists " +
           std::to_string(tok.size() - 1));
    poly.clear();
    for (std::int64_t k = 1; k <= *n; ++k) {
      const auto i = detail::parse_int(tok[k]);
      if (!i) fail("face " + std::to_string(f) + ": vertex index " + quote(tok[k]) + " is not an integer");
      if (*i < 0 || *i >= nv)
        fail("face " + std::to_string(f) + ": vertex index " + std::to_string(*i) + " outside [0, " +
             std::to_string(nv) + ")");
      poly.push_back(static_cast<Index>(*i));
    }
    triangulate_polygon(poly, pos, tris);
  }
  if (cur.next(line))
    fail("unexpected content after the " + std::to_string(nf) + " announced faces (wrong face count?)");
  mesh.F = detail::triangle_faces(tris, name);
  return mesh;
}

/// Reads OFF from a stream (read to its end). \throws IoError as parse_off, or if the stream is empty.
inline EigenMesh read_off(std::istream& in, const std::string& name = "<stream>") {
  return parse_off(detail::load_stream(in, name), name);
}

/// Reads an OFF file. \throws IoError as parse_off, or for a missing/unreadable/empty file.
inline EigenMesh read_off(const std::filesystem::path& path) {
  return parse_off(detail::load_file(path), path.string());
}

}  // namespace descry
