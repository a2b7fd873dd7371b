// SPDX-License-Identifier: MPL-2.0
// Must not compile: a backend with no vertex count (neither vertex_count() nor num_vertices())
// is not a GeodesicBackend, so distance_matrix refuses it (the control build adds
// vertex_count() and compiles).
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/geodesic/geodesic_backend.hpp>
#include <span>

struct NoVertexCount {
  struct Options {};
#ifdef DESCRY_COMPILE_FAIL_CONTROL
  descry::Index vertex_count() const { return 1; }
#endif
  descry::VertexField distance(std::span<const descry::Index>) const { return descry::VertexField::Zero(1); }
  descry::VertexField distance(std::span<const descry::Index>, double) const {
    return descry::VertexField::Zero(1);
  }
};

descry::DistanceMatrix use(const NoVertexCount& b) { return descry::distance_matrix(b); }
