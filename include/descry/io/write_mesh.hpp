// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Writers for OFF, OBJ and PLY (ASCII or binary), for any TriangleMesh, and `write_mesh(path,
/// mesh)` choosing the format by extension. Coordinates are written in the shortest decimal form
/// that reads back to the same double (std::to_chars), so text round trips are exact; binary
/// PLY stores doubles and 32-bit indices.

#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include "descry/core/atomic_file.hpp"
#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"

namespace descry {

/// Encoding of a PLY file.
enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

/// Options of write_mesh().
struct WriteOptions {
  /// Used for .ply files.
  PlyEncoding ply_encoding = PlyEncoding::binary_little_endian;
};

namespace detail {

/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices: a file our own
/// readers would refuse is never written.
template <TriangleMesh M>
void check_writable(const M& mesh, const char* who) {
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  for (Index v = 0; v < nv; ++v)
    if (!Vector3(position(mesh, v)).allFinite())
      throw InvalidMeshError(
          std::string(who) + ": vertex " + std::to_string(v) + " has a non-finite coordinate", {v});
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    for (const Index i : t)
      if (i < 0 || i >= nv)
        throw InvalidMeshError(std::string(who) + ": face " + std::to_string(f) + " has vertex index " +
                                   std::to_string(i) + " outside [0, " + std::to_string(nv) + ")",
                               {f});
  }
}

inline void put(std::ostream& out, double d) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  out.write(buf, r.ptr - buf);
}

template <TriangleMesh M>
void put_vertex(std::ostream& out, const M& mesh, Index v) {
  const Vector3 p = position(mesh, v);
  put(out, p.x());
  out << ' ';
  put(out, p.y());
  out << ' ';
  put(out, p.z());
}

template <class T>
void put_binary(std::ostream& out, T value, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big_endian == (std::endian::native == std::endian::little))
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.write(reinterpret_cast<const char*>(b), sizeof(T));
}

inline void check_stream(std::ostream& out, const std::string& name) {
  if (!out) throw IoError(name, "", "write failed");
}

}  // namespace detail

/// Writes OFF ("OFF", counts, vertices, "3 a b c" faces).
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices;
///         IoError if the stream fails.
template <TriangleMesh M>
void write_off(std::ostream& out, const M& mesh, const std::string& name = "<stream>") {
  detail::check_writable(mesh, "write_off");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  out << "OFF\n" << nv << ' ' << nf << " 0\n";
  for (Index v = 0; v < nv; ++v) {
    detail::put_vertex(out, mesh, v);
    out << '\n';
  }
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  detail::check_stream(out, name);
}

/// Writes OBJ (`v x y z` and 1-based `f a b c` lines).
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices;
///         IoError if the stream fails.
template <TriangleMesh M>
void write_obj(std::ostream& out, const M& mesh, const std::string& name = "<stream>") {
  detail::check_writable(mesh, "write_obj");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  out << "# written by descry\n";
  for (Index v = 0; v < nv; ++v) {
    out << "v ";
    detail::put_vertex(out, mesh, v);
    out << '\n';
  }
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  detail::check_stream(out, name);
}

/// Writes PLY with `double x, y, z` vertices and `list uchar int vertex_indices` faces.
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices;
///         IoError if the stream fails.
template <TriangleMesh M>
void write_ply(std::ostream& out, const M& mesh, PlyEncoding encoding = PlyEncoding::binary_little_endian,
               const std::string& name = "<stream>") {
  detail::check_writable(mesh, "write_ply");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  out << "ply\nformat "
      << (encoding == PlyEncoding::ascii                  ? "ascii"
          : encoding == PlyEncoding::binary_little_endian ? "binary_little_endian"
                                                          : "binary_big_endian")
      << " 1.0\ncomment written by descry\n"
      << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  if (encoding == PlyEncoding::ascii) {
    for (Index v = 0; v < nv; ++v) {
      detail::put_vertex(out, mesh, v);
      out << '\n';
    }
    for (Index f = 0; f < nf; ++f) {
      const std::array<Index, 3> t = face(mesh, f);
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
  } else {
    const bool be = encoding == PlyEncoding::binary_big_endian;
    for (Index v = 0; v < nv; ++v) {
      const Vector3 p = position(mesh, v);
      for (int k = 0; k < 3; ++k) detail::put_binary<double>(out, p[k], be);
    }
    for (Index f = 0; f < nf; ++f) {
      const std::array<Index, 3> t = face(mesh, f);
      detail::put_binary<std::uint8_t>(out, 3, be);
      for (const Index i : t) detail::put_binary<std::int32_t>(out, i, be);
    }
  }
  detail::check_stream(out, name);
}

/// Writes a mesh file, the format chosen by extension (case-insensitive): .off, .obj, .ply.
/// \param path  output file (overwritten)
/// \param mesh  any TriangleMesh with finite coordinates and valid indices
/// \param opts  PLY encoding
/// \throws IoError for an unknown extension, a file that cannot be created or a failed write;
///         InvalidMeshError for non-finite coordinates or out-of-range indices.
template <TriangleMesh M>
void write_mesh(const std::filesystem::path& path, const M& mesh, const WriteOptions& opts = {}) {
  const std::string name = path.string();
  const std::string ext = detail::to_lower(path.extension().string());
  if (ext != ".off" && ext != ".obj" && ext != ".ply")
    throw IoError(name, "",
                  "cannot write extension '" + path.extension().string() + "' (expected .off, .obj or .ply)");
  detail::check_writable(mesh, "write_mesh");  // before the file is created or truncated
  AtomicFile file(path);  // an interrupted write never leaves a truncated mesh under `path`
  std::ostream& out = file.stream();
  if (ext == ".off")
    write_off(out, mesh, name);
  else if (ext == ".obj")
    write_obj(out, mesh, name);
  else
    write_ply(out, mesh, opts.ply_encoding, name);
  file.commit();
}

}  // namespace descry
