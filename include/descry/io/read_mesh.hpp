// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `read_mesh(path)`: reads any mesh format descry knows, chosen by the file extension
/// (case-insensitive): .off, .obj, .ply, .stl. Output is always a triangle mesh. Also brings
/// `write_mesh(path, mesh)` (io/write_mesh.hpp) for .off, .obj and .ply.

#include <filesystem>
#include <string>

#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"
#include "descry/io/read_obj.hpp"
#include "descry/io/read_off.hpp"
#include "descry/io/read_ply.hpp"
#include "descry/io/read_stl.hpp"
#include "descry/io/write_mesh.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// Reads a mesh file, dispatching on its extension (case-insensitive).
/// \param path a .off, .obj, .ply or .stl file
/// \returns the triangulated mesh (positions in metres by descry's convention)
/// \throws IoError naming the file, the line or byte offset and the reason: missing or empty
///   file, unknown extension, or any format error of the specific reader (see read_off,
///   read_obj, read_ply, read_stl).
inline EigenMesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = detail::to_lower(path.extension().string());
  if (ext == ".off") return read_off(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".stl") return read_stl(path);
  throw IoError(
      path.string(), "",
      "unknown mesh extension '" + path.extension().string() + "' (expected .off, .obj, .ply or .stl)");
}

}  // namespace descry
