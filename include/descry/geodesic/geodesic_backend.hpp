// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The concept every geodesic distance backend models.
///
/// A backend is prepared once per mesh (adjacency, factorisations) and then answers any number of
/// distance queries:
///
/// | expression               | meaning |
/// |--------------------------|---------|
/// | `B b(mesh, opts)`        | prepare for a TriangleMesh (`opts` is `typename B::Options`) |
/// | `b.num_vertices()`       | #V of the prepared mesh |
/// | `b.distance(src)`        | #V distances in metres from the nearest of the source vertices `src` |
/// | `b.distance(src, r)`     | same, but the search may stop at radius `r`: vertices farther than `r` are +infinity |
///
/// Conventions shared by all backends:
/// - multi-source distance is the minimum over the sources; sources have distance 0;
/// - vertices not reachable from any source (another connected component) are `+infinity`;
/// - `distance` is `const` and safe to call from several threads at once on one backend;
/// - an empty source list or a source index outside [0, #V) throws `InvalidArgument`.

#include <concepts>
#include <span>
#include <string>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

template <class B>
concept GeodesicBackend = requires(const B& b, std::span<const Index> src, double radius) {
  typename B::Options;
  { b.num_vertices() } -> std::convertible_to<Index>;
  { b.distance(src) } -> std::same_as<VertexField>;
  { b.distance(src, radius) } -> std::same_as<VertexField>;
};

/// Validates a source list against #V. \throws InvalidArgument naming the problem.
inline void check_sources(std::span<const Index> sources, Index nv, const char* who) {
  if (sources.empty()) throw InvalidArgument(std::string(who) + ": no source vertex given");
  for (Index s : sources)
    if (s < 0 || s >= nv)
      throw InvalidArgument(std::string(who) + ": source vertex " + std::to_string(s) + " outside [0, " +
                            std::to_string(nv) + ")");
}

}  // namespace descry
