// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The cheap checks every algorithm runs before touching a mesh: finite coordinates and face
/// indices in range. (The full report with topology is `validate()` in mesh/validate.hpp.)

#include <cmath>
#include <string>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"

namespace descry {

/// \throws InvalidMeshError naming the first vertex with a NaN/Inf coordinate, the first face
/// with an index outside [0, #V), or the first face that repeats a vertex.
/// `what` prefixes the message with the caller's name (e.g. "shape_histogram").
template <TriangleMesh M>
void check_mesh(const M& mesh, const char* what = "mesh") {
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  if (nv < 0 || nf < 0) throw InvalidMeshError(std::string(what) + ": negative element count");
  for (Index v = 0; v < nv; ++v) {
    const Vector3 p = position(mesh, v);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw InvalidMeshError(
          std::string(what) + ": vertex " + std::to_string(v) + " has a non-finite coordinate", {v});
  }
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InvalidMeshError(std::string(what) + ": face " + std::to_string(f) + " has vertex index " +
                                   std::to_string(t[k]) + " outside [0, " + std::to_string(nv) + ")",
                               {f});
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidMeshError(std::string(what) + ": face " + std::to_string(f) +
                                 " repeats a vertex (run drop_degenerate_faces first)",
                             {f});
  }
}

/// \throws InvalidMeshError if the mesh has no faces.
template <TriangleMesh M>
void check_nonempty(const M& mesh, const char* what = "mesh") {
  if (num_faces(mesh) == 0 || num_vertices(mesh) == 0)
    throw InvalidMeshError(std::string(what) + ": mesh is empty (no faces)");
}

}  // namespace descry
