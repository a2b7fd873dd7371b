// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Reader for Wavefront OBJ, parsed by tinyobjloader (double-precision build, linked through
/// descry::descry). Only geometry is read: `v` positions and `f` faces of every object/group;
/// normals, texture coordinates, materials, lines and points are ignored (`mtllib` files are
/// not opened). Polygons are triangulated by descry (triangulate_polygon.hpp).
///
/// tinyobjloader is lenient (a bad number becomes 0, a bad face is dropped with a warning), so
/// the text is first checked line by line here; every defect is an IoError with its line.

#include <tiny_obj_loader.h>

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

namespace detail {

/// Line-by-line check of an OBJ text; returns the `v` positions, parsed exactly.
inline std::vector<double> check_obj_text(std::string_view text, const std::string& name) {
  // Pass 1: binary bytes and the vertex count (positive indices may refer forward).
  std::int64_t total_v = 0;
  {
    std::int64_t line = 1;
    bool at_line_start = true;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v')
        throw IoError(name, "line " + std::to_string(line),
                      "binary data in a text file (byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
                          std::string(1, "0123456789abcdef"[c & 15]) + " at offset " + std::to_string(i) +
                          ")");
      if (at_line_start) {
        std::size_t j = i;
        while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
        if (j + 1 < text.size() && text[j] == 'v' && (text[j + 1] == ' ' || text[j + 1] == '\t')) ++total_v;
      }
      at_line_start = c == '\n';
      if (c == '\n') ++line;
    }
  }
  LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::int64_t nv = 0, nf = 0;
  std::vector<double> xyz;  // grows with the lines actually present, never from a count
  while (cur.next(line)) {
    split(line, tok);
    const std::string_view kw = tok[0];
    if (kw == "v") {
      if (tok.size() < 4)
        throw IoError(name, cur.where(), "vertex " + std::to_string(nv) + " has fewer than 3 coordinates");
      for (int k = 1; k <= 3; ++k) {
        const auto x = parse_double(tok[k]);
        if (!x)
          throw IoError(
              name, cur.where(),
              "vertex " + std::to_string(nv) + ": coordinate " + quote(tok[k]) + " is not a number");
        if (!std::isfinite(*x))
          throw IoError(name, cur.where(),
                        "vertex " + std::to_string(nv) + " has " + nonfinite_coordinate(tok[k]));
        xyz.push_back(*x);
      }
      ++nv;
    } else if (kw == "f") {
      const std::size_t corners = tok.size() - 1;
      if (corners < 3)
        throw IoError(name, cur.where(),
                      "face " + std::to_string(nf) + " has " + std::to_string(corners) +
                          " corners (a polygon needs at least 3)");
      if (corners > 255)
        throw IoError(name, cur.where(),
                      "face " + std::to_string(nf) + " has " + std::to_string(corners) +
                          " corners; at most 255 are supported (tinyobjloader)");
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view first = tok[k].substr(0, tok[k].find('/'));
        const auto i = parse_int(first);
        if (!i)
          throw IoError(
              name, cur.where(),
              "face " + std::to_string(nf) + ": vertex index " + quote(tok[k]) + " is not an integer");
        const std::int64_t idx = *i > 0 ? *i - 1 : nv + *i;  // negative: relative to the vertices so far
        const std::int64_t limit = *i > 0 ? total_v : nv;
        if (*i == 0 || idx < 0 || idx >= limit)
          throw IoError(name, cur.where(),
                        "face " + std::to_string(nf) + ": vertex index " + std::to_string(*i) +
                            " out of range (" + std::to_string(limit) + " vertices)");
      }
      ++nf;
    }
  }
  if (nv == 0 && nf == 0) throw IoError(name, "", "no vertices or faces ('v'/'f' lines): not an OBJ file?");
  return xyz;
}

}  // namespace detail

/// Parses OBJ text held in memory.
/// \param text the file's bytes
/// \param name file name used in error messages
/// \returns the triangulated mesh; V in the file's units (metres by descry's convention)
/// \throws IoError naming `name`, the line and the reason for: binary bytes, vertices with fewer
///   than 3, non-numeric or NaN/Inf coordinates, faces with fewer than 3 corners, non-numeric,
///   zero or out-of-range indices, a text with no `v`/`f` line, or a tinyobjloader failure.
inline EigenMesh parse_obj(std::string_view text, const std::string& name = "<memory>") {
  // Positions come from descry's own pass (std::from_chars, correctly rounded) because
  // tinyobjloader's number parser can be off in the last bits; it supplies the faces.
  const std::vector<double> xyz = detail::check_obj_text(text, name);
  const auto nv = static_cast<std::int64_t>(xyz.size() / 3);
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = false;  // descry triangulates in the polygon's plane, see triangulate_polygon
  cfg.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(std::string(text), std::string(), cfg)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
    throw IoError(name, "", "tinyobjloader: " + (err.empty() ? std::string("parse failed") : err));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  if (static_cast<std::int64_t>(attrib.vertices.size()) != 3 * nv)
    throw IoError(name, "",
                  "tinyobjloader read " + std::to_string(attrib.vertices.size() / 3) + " vertices, " +
                      std::to_string(nv) + " 'v' lines found");
  EigenMesh mesh;
  mesh.V.resize(static_cast<Index>(nv), 3);
  for (Index v = 0; v < static_cast<Index>(nv); ++v)
    for (int k = 0; k < 3; ++k) mesh.V(v, k) = xyz[3 * static_cast<std::size_t>(v) + k];
  auto pos = [&](Index i) -> Vector3 { return mesh.V.row(i).transpose(); };
  std::vector<Index> tris, poly;
  for (const tinyobj::shape_t& s : reader.GetShapes()) {
    std::size_t at = 0;
    for (const unsigned char n : s.mesh.num_face_vertices) {
      poly.clear();
      for (unsigned k = 0; k < n; ++k) {
        if (at >= s.mesh.indices.size())
          throw IoError(name, "", "tinyobjloader returned an inconsistent face list");
        const int vi = s.mesh.indices[at++].vertex_index;
        if (vi < 0 || vi >= nv)
          throw IoError(name, "", "face vertex index " + std::to_string(vi) + " out of range");
        poly.push_back(static_cast<Index>(vi));
      }
      if (poly.size() < 3) throw IoError(name, "", "face with fewer than 3 corners");
      triangulate_polygon(poly, pos, tris);
    }
  }
  mesh.F = detail::triangle_faces(tris, name);
  return mesh;
}

/// Reads OBJ from a stream (read to its end). \throws IoError as parse_obj, or if the stream is empty.
inline EigenMesh read_obj(std::istream& in, const std::string& name = "<stream>") {
  return parse_obj(detail::load_stream(in, name), name);
}

/// Reads an OBJ file. \throws IoError as parse_obj, or for a missing/unreadable/empty file.
inline EigenMesh read_obj(const std::filesystem::path& path) {
  return parse_obj(detail::load_file(path), path.string());
}

}  // namespace descry
