// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Geodesic farthest-point sampling with any `GeodesicBackend`: each new sample is the vertex
/// farthest from the samples so far. The samples cover the surface evenly, so they are the
/// landmarks of landmark MDS and the point subsets of subsampled canonical forms.
///
/// Cost: n distance queries; each query after the first is bounded by the current covering
/// radius (a new sample can only lower distances that are smaller than that radius), which makes
/// the queries of Dijkstra and fast marching shrink as the sampling proceeds.

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/distance_matrix.hpp"
#include "descry/geodesic/geodesic_backend.hpp"

namespace descry {

/// Distances within this fraction of the current maximum count as tied, and a tie goes to the
/// smallest vertex index. Why: a rigid motion of the mesh changes geodesic distances only by
/// rounding (~1e-15 relative), which must not change the sample; 1e-9 is far above rounding and
/// far below any real difference in distance on a mesh.
inline constexpr double kFarthestPointTieTolerance = 1e-9;

/// Options of farthest_point_sampling().
struct FarthestPointOptions {
  /// The first sample.
  Index seed = 0;
  /// Bound each query by the covering radius (same result, faster for bounded backends).
  bool bounded_queries = true;
  /// Keep the whole distance field of the first `keep_fields` samples (their queries are then
  /// unbounded; the samples are the same): rows of FarthestPointResult::fields, e.g. the landmark
  /// rows of landmark MDS, which then need no query of their own. In [0, n].
  Index keep_fields = 0;
  /// The seed's distance field (#V entries) when the caller has it already (it is then not
  /// queried again), else empty.
  VertexField seed_distance;
};

/// Result of farthest_point_sampling().
struct FarthestPointResult {
  /// Sample vertices in the order picked (samples[0] = seed).
  std::vector<Index> samples;
  /// Distance (metres) from every vertex to its nearest sample; +inf on components without one.
  VertexField distance;
  /// covering_radius[k] = max distance to the first k+1 samples (non-increasing; +inf while a
  /// component has no sample).
  std::vector<double> covering_radius;
  /// Row k: the distances (metres) from samples[k] to every vertex, for k < keep_fields.
  DistanceMatrix fields;
};

/// Picks `n` samples by farthest-point sampling. Ties, distances within kFarthestPointTieTolerance
/// of the maximum, go to the lowest vertex index, so a rigidly moved copy of a mesh gets the same
/// samples. Vertices of another connected component are at +inf and therefore picked first (one
/// per component).
/// Memory: keep_fields x #V doubles for the kept fields.
/// \throws InvalidArgument if n < 1, n > #V, `seed` is out of range, keep_fields is outside
///         [0, n] or seed_distance is neither empty nor #V long; whatever the backend throws.
template <GeodesicBackend B>
FarthestPointResult farthest_point_sampling(const B& backend, Index n,
                                            const FarthestPointOptions& opts = {}) {
  const Index nv = backend_num_vertices(backend);
  if (n < 1 || n > nv)
    throw InvalidArgument("farthest_point_sampling: sample count " + std::to_string(n) + " outside [1, " +
                          std::to_string(nv) + "]");
  const std::array<Index, 1> first{opts.seed};
  check_sources(first, nv, "farthest_point_sampling (seed)");
  if (opts.keep_fields < 0 || opts.keep_fields > n)
    throw InvalidArgument("farthest_point_sampling: keep_fields " + std::to_string(opts.keep_fields) +
                          " outside [0, " + std::to_string(n) + "]");
  if (opts.seed_distance.size() != 0 && opts.seed_distance.size() != nv)
    throw InvalidArgument("farthest_point_sampling: the seed's distance field has " +
                          std::to_string(opts.seed_distance.size()) + " entries, the mesh " +
                          std::to_string(nv) + " vertices");
  FarthestPointResult r;
  r.samples.reserve(static_cast<std::size_t>(n));
  r.samples.push_back(opts.seed);
  r.distance =
      opts.seed_distance.size() ? opts.seed_distance : backend.distance(std::span<const Index>(first));
  r.fields.resize(opts.keep_fields, nv);
  if (opts.keep_fields > 0) r.fields.row(0) = r.distance.transpose();
  // Never pick a vertex twice, even when distances are 0 (coincident vertices).
  std::vector<char> picked(static_cast<std::size_t>(nv), 0);
  picked[opts.seed] = 1;
  // Two passes: the maximum, then the first vertex within the tie tolerance of it.
  auto farthest = [&](Index& arg) {
    double m = -1;
    for (Index v = 0; v < nv; ++v)
      if (!picked[v] && r.distance[v] > m) m = r.distance[v];
    const double floor = std::isfinite(m) ? m - kFarthestPointTieTolerance * m : m;
    for (Index v = 0; v < nv; ++v)
      if (!picked[v] && r.distance[v] >= floor) {
        arg = v;
        break;
      }
    return m;
  };
  Index arg = 0;
  double radius = farthest(arg);
  r.covering_radius.push_back(nv > 1 ? radius : 0.0);
  while (static_cast<Index>(r.samples.size()) < n) {
    r.samples.push_back(arg);
    picked[arg] = 1;
    const std::array<Index, 1> s{arg};
    // A bounded query agrees with the unbounded one wherever the minimum can change (<= radius).
    const auto k = static_cast<Index>(r.samples.size()) - 1;
    const bool keep = k < opts.keep_fields;
    const double bound = opts.bounded_queries && !keep ? radius : infinity;
    const VertexField d = backend.distance(std::span<const Index>(s), bound);
    if (keep) r.fields.row(k) = d.transpose();
    r.distance = r.distance.cwiseMin(d);
    r.distance[arg] = 0.0;
    radius = static_cast<Index>(r.samples.size()) < nv ? farthest(arg) : 0.0;
    r.covering_radius.push_back(radius);
  }
  return r;
}

}  // namespace descry
