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
/// | `backend_num_vertices(b)`| #V of the prepared mesh: the member `b.vertex_count()`, or `b.num_vertices()`
/// | | `b.distance(src)`        | #V distances in metres from the nearest of the source vertices `src` | |
/// `b.distance(src, r)`     | same, but the search may stop at radius `r`: vertices farther than `r` are
/// +infinity |
///
/// Conventions shared by all backends:
/// - multi-source distance is the minimum over the sources; sources have distance 0;
/// - vertices not reachable from any source (another connected component) are `+infinity`;
/// - `distance` is `const` and safe to call from several threads at once on one backend;
/// - an empty source list or a source index outside [0, #V) throws `InvalidArgument`.
///
/// #V may be a member `vertex_count()` or `num_vertices()`; generic code asks
/// `backend_num_vertices(b)`, never the member. A user's backend should name it `vertex_count()`:
/// a member `num_vertices()` hides the mesh's free `num_vertices(mesh)` inside the backend's own
/// member functions (unqualified lookup stops at the class). The built-in backends keep
/// `num_vertices()` for their callers.

#include <concepts>
#include <span>
#include <string>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

namespace detail {
template <class B>
concept has_vertex_count = requires(const B& b) {
  { b.vertex_count() } -> std::convertible_to<Index>;
};
template <class B>
concept has_num_vertices_member = requires(const B& b) {
  { b.num_vertices() } -> std::convertible_to<Index>;
};
}  // namespace detail

/// #V of a prepared backend: `b.vertex_count()` when it has that member, else `b.num_vertices()`.
/// O(1) for the built-in backends.
template <class B>
requires(detail::has_vertex_count<B> || detail::has_num_vertices_member<B>) Index
    backend_num_vertices(const B& b) {
  if constexpr (detail::has_vertex_count<B>)
    return static_cast<Index>(b.vertex_count());
  else
    return static_cast<Index>(b.num_vertices());
}

/// See the file comment.
template <class B>
concept GeodesicBackend = requires(const B& b, std::span<const Index> src, double radius) {
  typename B::Options;
  { backend_num_vertices(b) } -> std::convertible_to<Index>;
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
