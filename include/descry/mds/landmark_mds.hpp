// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Landmark MDS (de Silva & Tenenbaum 2004; docs/algorithms.md, "MDS canonical forms"): classical
/// MDS of the n x n geodesic distances between landmarks, then every vertex a is placed by triangulation
/// from its squared distances delta_a to the landmarks: x_a = -1/2 L# (delta_a - mean_delta), where L# has
/// rows v_k^T / sqrt(lambda_k) and mean_delta is the column mean of the landmarks' squared
/// distances. Landmarks are embedded exactly as by classical MDS of their matrix.
///
/// Cost: n geodesic queries for the landmark rows (multithreaded) and O(n #V) for the placement;
/// memory O(n^2 + threads #V) when the rows are streamed, O(n #V) when they fit in
/// `LandmarkMdsOptions::row_cache_bytes` (then each landmark is queried once instead of twice).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/geodesic/distance_matrix.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mds/classical_mds.hpp"

namespace descry {

/// Options of landmark_mds().
struct LandmarkMdsOptions {
  ClassicalMdsOptions mds = {};
  /// Worker threads for the geodesic queries (0: hardware concurrency).
  unsigned threads = 0;
  /// Keep the n x #V landmark rows when they fit in this many bytes (one query per landmark);
  /// otherwise query each landmark twice and stream. Default 256 MiB.
  std::size_t row_cache_bytes = std::size_t{256} << 20;
};

/// Bytes landmark_mds() needs at most for n landmarks, #V vertices and `threads` workers.
inline std::size_t landmark_mds_bytes(std::size_t n, std::size_t nv, unsigned threads,
                                      std::size_t row_cache_bytes) {
  const std::size_t rows = distance_matrix_bytes(n, nv);
  const std::size_t base = 2 * distance_matrix_bytes(n, n) + distance_matrix_bytes(nv, 3);
  return base + (rows <= row_cache_bytes ? rows : distance_matrix_bytes(threads + 1, 4 * nv));
}

namespace detail {
[[noreturn]] inline void unreachable_vertex(Index v, Index landmark) {
  throw InvalidMeshError("landmark_mds: vertex " + std::to_string(v) +
                             " is unreachable from landmark vertex " + std::to_string(landmark) +
                             " (infinite geodesic distance): the mesh has more than one connected component",
                         {v});
}
}  // namespace detail

/// Landmark MDS of every vertex of the backend's mesh into R^3.
/// \param landmarks n >= 4 distinct vertices (farthest-point samples are the usual choice).
/// \returns points for all #V vertices (metres); eigenvalues, strain, stress (over landmark pairs)
///          and the negative eigenvalues are those of the landmarks' classical MDS.
/// \throws InvalidArgument for fewer than 4 landmarks or a bad index; InvalidMeshError when a
///         vertex is unreachable (disconnected mesh); ResourceError, ConvergenceError as
///         classical_mds; whatever the backend throws.
template <GeodesicBackend B>
MdsResult landmark_mds(const B& backend, std::span<const Index> landmarks,
                       const LandmarkMdsOptions& opts = {}) {
  const Index nv = backend_num_vertices(backend);
  const auto n = static_cast<Index>(landmarks.size());
  if (n < 4)
    throw InvalidArgument("landmark_mds: need at least 4 landmarks for a 3D embedding (got " +
                          std::to_string(n) + ")");
  check_sources(landmarks, nv, "landmark_mds");
  DistanceMatrixOptions dm;
  dm.threads = opts.threads;
  const bool cache = distance_matrix_bytes(static_cast<std::size_t>(n), static_cast<std::size_t>(nv)) <=
                     opts.row_cache_bytes;
  DistanceMatrix rows;
  DistanceMatrix L;
  if (cache) {
    dm.max_bytes = opts.row_cache_bytes;
    rows = distance_rows(backend, landmarks, dm);
    L.resize(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) L(i, j) = rows(i, landmarks[j]);
    for (Index i = 0; i < n; ++i)
      for (Index v = 0; v < nv; ++v)
        if (!std::isfinite(rows(i, v))) detail::unreachable_vertex(v, landmarks[i]);
  } else {
    L = distance_matrix(backend, landmarks, dm);
  }
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      if (!std::isfinite(L(i, j))) detail::unreachable_vertex(landmarks[j], landmarks[i]);

  Eigen::Matrix<double, Eigen::Dynamic, 3> V;
  MdsResult res = detail::classical_mds_impl(L, opts.mds, V);
  // L# and the mean squared distance to each landmark.
  Eigen::Matrix<double, 3, Eigen::Dynamic> Lsharp = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n);
  for (int k = 0; k < 3; ++k)
    if (res.eigenvalues[k] > 0) Lsharp.row(k) = V.col(k).transpose() / std::sqrt(res.eigenvalues[k]);
  Eigen::VectorXd mean_sq(n);
  for (Index i = 0; i < n; ++i) {
    double s = 0;
    for (Index j = 0; j < n; ++j) s += 0.5 * (L(j, i) * L(j, i) + L(i, j) * L(i, j));
    mean_sq[i] = s / n;
  }
  const PointMatrix landmark_points = res.points;

  // x_a = -1/2 sum_i Lsharp(:, i) (d_ia^2 - mean_sq_i): accumulate landmark by landmark.
  PointMatrix X = PointMatrix::Zero(nv, 3);
  auto accumulate = [&](Index i, std::span<const double> row, PointMatrix& acc) {
    const Eigen::Vector3d c = -0.5 * Lsharp.col(i);
    for (Index v = 0; v < nv; ++v) {
      const double d = row[static_cast<std::size_t>(v)];
      if (!std::isfinite(d)) detail::unreachable_vertex(v, landmarks[i]);
      acc.row(v) += (d * d - mean_sq[i]) * c.transpose();
    }
  };
  if (cache) {
    for (Index i = 0; i < n; ++i)
      accumulate(i, std::span<const double>(rows.row(i).data(), static_cast<std::size_t>(nv)), X);
  } else {
    // Stream: each thread queries its landmarks again and accumulates into its own copy.
    const unsigned threads = detail::resolve_threads(opts.threads, static_cast<std::size_t>(n));
    std::vector<PointMatrix> partial(threads, PointMatrix::Zero(nv, 3));
    std::atomic<unsigned> slot{0};
    const detail::RowQuery<B> q{backend, infinity};
    struct Scratch {
      decltype(q.make()) query;
      std::vector<double> row;
      unsigned id;
    };
    detail::parallel_rows(
        static_cast<std::size_t>(n), threads,
        [&] {
          return Scratch{q.make(), std::vector<double>(static_cast<std::size_t>(nv)), slot.fetch_add(1)};
        },
        [&](std::size_t r, Scratch& s) {
          q(landmarks[r], s.query, std::span<double>(s.row));
          accumulate(static_cast<Index>(r), s.row, partial[s.id]);
        });
    for (const auto& p : partial) X += p;
  }
  // Landmarks are placed exactly where classical MDS put them (up to rounding); keep those.
  for (Index i = 0; i < n; ++i) X.row(landmarks[i]) = landmark_points.row(i);
  res.points = std::move(X);
  return res;
}

}  // namespace descry
