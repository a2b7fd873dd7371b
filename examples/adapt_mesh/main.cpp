// SPDX-License-Identifier: MPL-2.0
// Adapting your own mesh type to descry without copying it.
//
// descry's algorithms are written against the `descry::TriangleMesh` concept, which asks for four
// free functions found by argument-dependent lookup. Define them next to your type (in its own
// namespace) and every algorithm accepts it as it is: no inheritance, no conversion, no copy.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <descry/core/concepts.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/topology.hpp>
#include <descry/mesh/validate.hpp>
#include <vector>

namespace user {

/// A typical engine/game mesh: packed float positions and 32-bit triangle indices.
struct SoupMesh {
  std::vector<float> xyz;           // 3 floats per vertex
  std::vector<std::uint32_t> tris;  // 3 indices per triangle
};

// The four functions of the concept. They read the arrays in place; position() converts one
// vertex to double on the fly.
inline descry::Index num_vertices(const SoupMesh& m) { return static_cast<descry::Index>(m.xyz.size() / 3); }
inline descry::Index num_faces(const SoupMesh& m) { return static_cast<descry::Index>(m.tris.size() / 3); }
inline descry::Vector3 position(const SoupMesh& m, descry::Index v) {
  const float* p = m.xyz.data() + 3 * static_cast<std::size_t>(v);
  return {p[0], p[1], p[2]};
}
inline std::array<descry::Index, 3> face(const SoupMesh& m, descry::Index f) {
  const std::uint32_t* t = m.tris.data() + 3 * static_cast<std::size_t>(f);
  return {static_cast<descry::Index>(t[0]), static_cast<descry::Index>(t[1]),
          static_cast<descry::Index>(t[2])};
}

}  // namespace user

static_assert(descry::TriangleMesh<user::SoupMesh>);

namespace {

/// A regular octahedron of "radius" 1, outward counter-clockwise faces.
user::SoupMesh octahedron() {
  user::SoupMesh m;
  m.xyz = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  m.tris = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  return m;
}

}  // namespace

int main() {
  user::SoupMesh mesh = octahedron();

  // Any descry algorithm takes the user's type directly.
  const descry::MeshReport report = descry::validate(mesh);
  const descry::MeshTopology topo = descry::analyze_topology(mesh);
  std::printf("octahedron: %d vertices, %d faces, %d edges\n", report.num_vertices, report.num_faces,
              report.num_edges);
  std::printf("  Euler characteristic %d, genus %d, %s, %s\n", report.euler_characteristic, report.genus,
              report.closed ? "closed" : "open", report.manifold ? "manifold" : "non-manifold");
  std::printf("  area %.6f m^2 (exact %.6f), volume %.6f m^3 (exact %.6f)\n", descry::surface_area(mesh),
              4 * std::sqrt(3.0), descry::signed_volume(mesh), 4.0 / 3.0);
  descry::require(report, {.manifold = true, .oriented = true, .closed = true}, "adapt_mesh");

  // Remove the four lower faces: the user's arrays change, descry sees the change at once.
  mesh.tris.resize(12);
  const descry::MeshReport open = descry::validate(mesh);
  std::printf("upper half: %zu boundary loop(s) of %zu vertices, unreferenced vertices: %zu\n",
              open.boundary_loops.size(),
              open.boundary_loops.empty() ? std::size_t{0} : open.boundary_loops[0].size(),
              open.unreferenced_vertices.size());
  try {
    descry::require(open, {.closed = true}, "adapt_mesh");
  } catch (const descry::InvalidMeshError& e) {
    std::printf("refused as expected: %s\n", e.what());
  }
  const bool ok = report.genus == 0 && topo.components.count == 1 && open.boundary_loops.size() == 1 &&
                  open.unreferenced_vertices.size() == 1;
  return ok ? 0 : 1;
}
