// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `canonical_form(mesh, opts)`: the bending-invariant signature of Elad & Kimmel. Geodesic
/// distances (a backend chosen at run time, or any GeodesicBackend with
/// `canonical_form(backend, mesh, opts)`) are embedded in R^3 by classical MDS of all
/// vertices (`MdsMethod::full`, O(#V^2) memory) or by landmark MDS from farthest-point landmarks
/// (`MdsMethod::landmark`, O(n #V)); `automatic` picks full up to `full_limit` vertices. The
/// result is centred and rotated to its principal axes (alignment.hpp).
///
/// \code
/// descry::CanonicalForm cf = descry::canonical_form(mesh, {.landmarks = 200});
/// // cf.points: #V x 3, cf.mds.stress, cf.mds.eigenvalues ...
/// \endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/geodesic/backend.hpp"
#include "descry/geodesic/distance_matrix.hpp"
#include "descry/mds/alignment.hpp"
#include "descry/mds/classical_mds.hpp"
#include "descry/mds/farthest_point_sampling.hpp"
#include "descry/mds/landmark_mds.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

enum class MdsMethod {
  automatic,  ///< full when #V <= full_limit and the full matrices fit, else landmark
  full,       ///< classical MDS of the #V x #V matrix
  landmark,   ///< landmark MDS with `landmarks` farthest-point landmarks
};

/// Options of canonical_form().
struct CanonicalFormOptions {
  /// Geodesic backend. Fast marching by default: it converges to surface distances, which is
  /// what bending invariance is about (Elad & Kimmel used fast marching); Dijkstra is faster.
  GeodesicMethod backend = GeodesicMethod::fmm;
  GeodesicBackendOptions backend_options = {};
  MdsMethod method = MdsMethod::automatic;
  /// Landmark count for landmark MDS (>= 4).
  Index landmarks = 150;
  /// `automatic` uses full MDS up to this many vertices.
  Index full_limit = 2000;
  /// > 0: keep only the embedding of the first `keep_points` farthest-point samples (an even
  /// subset, e.g. for compact descriptors); 0: all vertices.
  Index keep_points = 0;
  /// Rotate the result to its principal axes (centred, third-moment signs).
  bool principal_axes = true;
  unsigned threads = 0;
  /// Memory ceiling: full MDS needs 16 #V^2 bytes (D and B).
  std::size_t max_bytes = std::size_t{4} << 30;
};

/// Result of canonical_form().
struct CanonicalForm {
  /// Embedded points (metres): one row per entry of `vertices`.
  PointMatrix points;
  /// The mesh vertex of each row (0..#V-1 unless keep_points > 0).
  std::vector<Index> vertices;
  /// The landmarks used (landmark MDS) or empty (full MDS).
  std::vector<Index> landmarks;
  MdsMethod method_used = MdsMethod::full;
  GeodesicMethod backend = GeodesicMethod::fmm;
  /// Eigenvalues, strain, stress, negative eigenvalues (see MdsResult; points moved out).
  MdsResult mds;
};

/// Bytes full MDS needs for #V vertices: the distance matrix and B.
constexpr std::size_t full_mds_bytes(std::size_t nv) { return 2 * distance_matrix_bytes(nv, nv); }

namespace detail {

/// The checks of canonical_form that need only the mesh, made before any backend is built.
template <TriangleMesh M>
void check_canonical_form_input(const M& mesh, const CanonicalFormOptions& opts) {
  check_mesh(mesh, "canonical_form");
  check_nonempty(mesh, "canonical_form");
  const Index nv = num_vertices(mesh);
  if (nv < 4) throw InvalidMeshError("canonical_form: need at least 4 vertices");
  if (opts.keep_points < 0 || opts.keep_points > nv)
    throw InvalidArgument("canonical_form: keep_points " + std::to_string(opts.keep_points) +
                          " outside [0, " + std::to_string(nv) + "]");
}

/// The embedding of every vertex (principal axes if asked), its farthest-point samples (the
/// landmarks first) and the MDS quality numbers (points moved out).
struct Embedding {
  PointMatrix P;
  std::vector<Index> samples;
  std::vector<Index> landmarks;
  MdsMethod method_used = MdsMethod::full;
  MdsResult mds;
};

/// The embedding from a backend prepared on a checked mesh of nv vertices.
template <GeodesicBackend B>
Embedding embedding_of(const B& backend, Index nv, const CanonicalFormOptions& opts) {
  Embedding cf;
  const bool fits = full_mds_bytes(static_cast<std::size_t>(nv)) <= opts.max_bytes;
  MdsMethod m = opts.method;
  if (m == MdsMethod::automatic) m = (nv <= opts.full_limit && fits) ? MdsMethod::full : MdsMethod::landmark;
  if (m == MdsMethod::full && !fits)
    throw ResourceError("canonical_form: full MDS of " + std::to_string(nv) + " vertices needs " +
                        std::to_string(full_mds_bytes(static_cast<std::size_t>(nv)) >> 20) +
                        " MiB, more than the memory budget (" + std::to_string(opts.max_bytes >> 20) +
                        " MiB); use landmark MDS (descry mds --landmarks N, setting method=landmark)");
  cf.method_used = m;
  const Index n_land = m == MdsMethod::landmark ? opts.landmarks : 0;
  if (m == MdsMethod::landmark && (n_land < 4 || n_land > nv))
    throw InvalidArgument("canonical_form: landmarks " + std::to_string(n_land) + " outside [4, " +
                          std::to_string(nv) + "]");
  // Farthest-point samples: the landmarks and/or the kept subset. The first query also
  // proves connectivity before any heavy work; it is the sampling's seed (vertex 0) too.
  const Index n_fps = std::max(n_land, opts.keep_points);
  FarthestPointOptions fo;
  {
    const std::array<Index, 1> s0{0};
    fo.seed_distance = backend.distance(std::span<const Index>(s0));
    Index unreachable = 0, first = -1;
    for (Index v = 0; v < nv; ++v)
      if (!std::isfinite(fo.seed_distance[v])) {
        if (first < 0) first = v;
        ++unreachable;
      }
    if (unreachable)
      throw InvalidMeshError("canonical_form: the mesh is not connected: " + std::to_string(unreachable) +
                                 " vertices (first: " + std::to_string(first) +
                                 ") are unreachable from vertex 0, so geodesic distances are infinite; "
                                 "MDS needs one connected component (remove unreferenced vertices or "
                                 "split the components)",
                             {first});
  }
  LandmarkMdsOptions lo;
  lo.threads = opts.threads;
  // The landmarks are the first samples: their fields, kept by the sampling when they fit in the
  // row cache, are landmark MDS's rows (same values, n_land fewer queries).
  const bool share = m == MdsMethod::landmark &&
                     distance_matrix_bytes(static_cast<std::size_t>(n_land), static_cast<std::size_t>(nv)) <=
                         lo.row_cache_bytes;
  if (share) fo.keep_fields = n_land;
  FarthestPointResult fps;
  if (n_fps > 0) fps = farthest_point_sampling(backend, n_fps, fo);
  MdsResult res;
  if (m == MdsMethod::full) {
    DistanceMatrixOptions dm;
    dm.threads = opts.threads;
    dm.max_bytes = opts.max_bytes;
    dm.symmetrize = true;
    const DistanceMatrix D = distance_matrix(backend, dm);
    ClassicalMdsOptions co;
    co.max_bytes = opts.max_bytes;
    res = classical_mds(D, co);
  } else {
    cf.landmarks.assign(fps.samples.begin(), fps.samples.begin() + n_land);
    res = share ? landmark_mds_from_rows(fps.fields, cf.landmarks, lo)
                : landmark_mds(backend, cf.landmarks, lo);
  }
  cf.P = std::move(res.points);
  if (opts.principal_axes) cf.P = to_principal_axes(cf.P);
  cf.samples = std::move(fps.samples);
  res.points.resize(0, 3);
  cf.mds = std::move(res);
  return cf;
}

/// canonical_form from a backend prepared on a checked mesh of nv vertices.
template <GeodesicBackend B>
CanonicalForm canonical_form_of(const B& backend, Index nv, const CanonicalFormOptions& opts) {
  Embedding e = embedding_of(backend, nv, opts);
  CanonicalForm cf;
  cf.backend = opts.backend;
  cf.method_used = e.method_used;
  cf.landmarks = std::move(e.landmarks);
  if (opts.keep_points > 0) {
    cf.vertices.assign(e.samples.begin(), e.samples.begin() + opts.keep_points);
    cf.points.resize(opts.keep_points, 3);
    for (Index i = 0; i < opts.keep_points; ++i) cf.points.row(i) = e.P.row(cf.vertices[i]);
  } else {
    cf.vertices.resize(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) cf.vertices[v] = v;
    cf.points = std::move(e.P);
  }
  cf.mds = std::move(e.mds);
  return cf;
}

/// canonical_surface from a backend prepared on the checked mesh.
template <GeodesicBackend B, TriangleMesh M>
CanonicalSurface canonical_surface_of(const B& backend, const M& mesh, const CanonicalFormOptions& opts) {
  const Index nv = num_vertices(mesh);
  Embedding e = embedding_of(backend, nv, opts);
  std::vector<Index> samples;
  if (opts.keep_points > 0) {
    samples.assign(e.samples.begin(), e.samples.begin() + opts.keep_points);
  } else {
    samples.resize(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) samples[static_cast<std::size_t>(v)] = v;
  }
  const Index nf = num_faces(mesh);
  FaceMatrix F(nf, 3);
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> c = face(mesh, f);
    F.row(f) << c[0], c[1], c[2];
  }
  return CanonicalSurface(std::move(e.P), std::move(F), std::move(samples));
}

}  // namespace detail

/// Canonical surface of a connected triangle mesh (the value of BasicMds): the embedding of every
/// vertex in principal axes if `opts.principal_axes`, the mesh's triangles over it, and as
/// samples the first `keep_points` farthest-point samples (every vertex when 0). Cost and errors
/// as canonical_form; memory 24 #V + 12 #F bytes plus the BVH.
template <TriangleMesh M>
CanonicalSurface canonical_surface(const M& mesh, const CanonicalFormOptions& opts = {}) {
  detail::check_canonical_form_input(mesh, opts);
  GeodesicBackendOptions bo = opts.backend_options;
  bo.method = opts.backend;
  return visit_backend(
      opts.backend, mesh,
      [&](const auto& backend) { return detail::canonical_surface_of(backend, mesh, opts); }, bo);
}

/// Canonical form of a connected triangle mesh from a geodesic backend already prepared on it:
/// any GeodesicBackend, a user's own included (the backend is queried, never copied).
/// `opts.backend` and `opts.backend_options` are not used; `cf.backend` records `opts.backend`.
/// \throws InvalidArgument if the backend's #V is not the mesh's; otherwise as the overload below.
template <GeodesicBackend B, TriangleMesh M>
CanonicalForm canonical_form(const B& backend, const M& mesh, const CanonicalFormOptions& opts = {}) {
  detail::check_canonical_form_input(mesh, opts);
  const Index nv = num_vertices(mesh);
  if (backend_num_vertices(backend) != nv)
    throw InvalidArgument("canonical_form: the backend has " + std::to_string(backend_num_vertices(backend)) +
                          " vertices, the mesh " + std::to_string(nv));
  return detail::canonical_form_of(backend, nv, opts);
}

/// Canonical form of a connected triangle mesh, the backend `opts.backend` chosen at run time.
/// \throws InvalidMeshError for a bad, empty or disconnected mesh (infinite geodesic distances);
///         InvalidArgument for bad options (landmarks < 4 or > #V, keep_points > #V);
///         ResourceError when `method = full` and 16 #V^2 bytes exceed `max_bytes`;
///         ConvergenceError/NumericalError from the eigensolver.
template <TriangleMesh M>
CanonicalForm canonical_form(const M& mesh, const CanonicalFormOptions& opts = {}) {
  detail::check_canonical_form_input(mesh, opts);
  const Index nv = num_vertices(mesh);
  GeodesicBackendOptions bo = opts.backend_options;
  bo.method = opts.backend;
  return visit_backend(
      opts.backend, mesh, [&](const auto& backend) { return detail::canonical_form_of(backend, nv, opts); },
      bo);
}

}  // namespace descry
