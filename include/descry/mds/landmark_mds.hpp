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

namespace detail {
/// Classical MDS of the landmarks' n x n matrix L and what placing a vertex needs: the rows of
/// L# (v_k^T / sqrt(lambda_k)) scaled by -1/2 and the mean squared distance to each landmark.
struct LandmarkFrame {
  MdsResult res;
  Eigen::Matrix<double, 3, Eigen::Dynamic> c;  // column i: -1/2 L#(:, i)
  Eigen::VectorXd mean_sq;
};

inline LandmarkFrame landmark_frame(const DistanceMatrix& L, std::span<const Index> landmarks,
                                    const LandmarkMdsOptions& opts) {
  const auto n = static_cast<Index>(landmarks.size());
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      if (!std::isfinite(L(i, j))) unreachable_vertex(landmarks[j], landmarks[i]);
  LandmarkFrame fr;
  Eigen::Matrix<double, Eigen::Dynamic, 3> V;
  fr.res = classical_mds_impl(L, opts.mds, V);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Lsharp = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n);
  for (int k = 0; k < 3; ++k)
    if (fr.res.eigenvalues[k] > 0) Lsharp.row(k) = V.col(k).transpose() / std::sqrt(fr.res.eigenvalues[k]);
  fr.c.resize(3, n);
  for (Index i = 0; i < n; ++i) fr.c.col(i) = -0.5 * Lsharp.col(i);
  fr.mean_sq.resize(n);
  for (Index i = 0; i < n; ++i) {
    double s = 0;
    for (Index j = 0; j < n; ++j) s += 0.5 * (L(j, i) * L(j, i) + L(i, j) * L(i, j));
    fr.mean_sq[i] = s / n;
  }
  return fr;
}

// x_a += -1/2 Lsharp(:, i) (d_ia^2 - mean_sq_i) for one landmark's row.
inline void place_from_row(const LandmarkFrame& fr, Index i, Index landmark, std::span<const double> row,
                           PointMatrix& acc) {
  const Eigen::Vector3d c = fr.c.col(i);
  for (Index v = 0; v < acc.rows(); ++v) {
    const double d = row[static_cast<std::size_t>(v)];
    if (!std::isfinite(d)) unreachable_vertex(v, landmark);
    acc.row(v) += (d * d - fr.mean_sq[i]) * c.transpose();
  }
}

// Landmarks are placed exactly where classical MDS put them (up to rounding); keep those.
inline MdsResult finish_landmark_mds(LandmarkFrame& fr, std::span<const Index> landmarks, PointMatrix X) {
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    X.row(landmarks[i]) = fr.res.points.row(static_cast<Eigen::Index>(i));
  fr.res.points = std::move(X);
  return std::move(fr.res);
}
}  // namespace detail

/// Landmark MDS of every vertex from the landmarks' distance rows computed already:
/// rows(i, v) is the distance (metres) from landmarks[i] to vertex v (for example the kept fields
/// of farthest_point_sampling, FarthestPointOptions::keep_fields). No geodesic query; the result
/// is the one of the backend overload below whose queries gave these rows. Cost O(n #V + n^3).
/// \throws InvalidArgument for fewer than 4 landmarks, a bad index, or rows that are not
///         n x #V (#V = rows.cols()); InvalidMeshError for an infinite entry (disconnected mesh);
///         ResourceError, ConvergenceError as classical_mds.
inline MdsResult landmark_mds_from_rows(const DistanceMatrix& rows, std::span<const Index> landmarks,
                                        const LandmarkMdsOptions& opts = {}) {
  const auto n = static_cast<Index>(landmarks.size());
  if (n < 4)
    throw InvalidArgument("landmark_mds: need at least 4 landmarks for a 3D embedding (got " +
                          std::to_string(n) + ")");
  const auto nv = static_cast<Index>(rows.cols());
  check_sources(landmarks, nv, "landmark_mds");
  if (rows.rows() != n)
    throw InvalidArgument("landmark_mds: " + std::to_string(rows.rows()) + " distance rows for " +
                          std::to_string(n) + " landmarks");
  DistanceMatrix L(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) L(i, j) = rows(i, landmarks[j]);
  for (Index i = 0; i < n; ++i)
    for (Index v = 0; v < nv; ++v)
      if (!std::isfinite(rows(i, v))) detail::unreachable_vertex(v, landmarks[i]);
  detail::LandmarkFrame fr = detail::landmark_frame(L, landmarks, opts);
  PointMatrix X = PointMatrix::Zero(nv, 3);
  for (Index i = 0; i < n; ++i)
    detail::place_from_row(fr, i, landmarks[i],
                           std::span<const double>(rows.row(i).data(), static_cast<std::size_t>(nv)), X);
  return detail::finish_landmark_mds(fr, landmarks, std::move(X));
}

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
  if (distance_matrix_bytes(static_cast<std::size_t>(n), static_cast<std::size_t>(nv)) <=
      opts.row_cache_bytes) {
    dm.max_bytes = opts.row_cache_bytes;
    return landmark_mds_from_rows(distance_rows(backend, landmarks, dm), landmarks, opts);
  }
  detail::LandmarkFrame fr = detail::landmark_frame(distance_matrix(backend, landmarks, dm), landmarks, opts);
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
        detail::place_from_row(fr, static_cast<Index>(r), landmarks[r], s.row, partial[s.id]);
      });
  PointMatrix X = PointMatrix::Zero(nv, 3);
  for (const auto& p : partial) X += p;
  return detail::finish_landmark_mds(fr, landmarks, std::move(X));
}

}  // namespace descry
