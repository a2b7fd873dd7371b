// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `read_mesh(path)`: reads any mesh format descry knows, chosen by the file extension
/// (case-insensitive): .off. Output is always a triangle mesh.

#include <filesystem>
#include <string>

#include "descry/core/error.hpp"
#include "descry/io/detail/io_common.hpp"
#include "descry/io/read_off.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// Reads a mesh file, dispatching on its extension (case-insensitive).
/// \param path a .off file
/// \returns the triangulated mesh (positions in metres by descry's convention)
/// \throws IoError naming the file, the line or byte offset and the reason: missing or empty
///   file, unknown extension, or any format error of the specific reader.
inline EigenMesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = io_detail::to_lower(path.extension().string());
  if (ext == ".off") return read_off(path);
  throw IoError(path.string(), "", "unknown mesh extension '" + path.extension().string() + "' (expected .off)");
}

}  // namespace descry
