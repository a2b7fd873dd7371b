// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Geodesic distance matrices from any `GeodesicBackend`: rows from a list of sources
/// (landmark-to-all), all pairs, or pairs within a vertex subset; computed in parallel with
/// core/parallel_for.hpp, one row per task. The memory is stated up front (`distance_matrix_bytes`) and a
/// request above `DistanceMatrixOptions::max_bytes` is refused with `ResourceError` before
/// anything is allocated.
///
/// \code
/// descry::DijkstraGeodesics dj(mesh);
/// descry::DistanceMatrix D = descry::distance_matrix(dj, {.symmetrize = true});  // #V x #V
/// descry::DistanceMatrix L = descry::distance_rows(dj, landmarks);            // n x #V
/// \endcode

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/parallel_for.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/geodesic_backend.hpp"

namespace descry {

/// Row-major so that each row (one source) is contiguous and written by one thread.
using DistanceMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Options of the distance-matrix builders.
struct DistanceMatrixOptions {
  /// Worker threads; 0 means std::thread::hardware_concurrency() (at least 1). Never more threads
  /// than rows.
  unsigned threads = 0;
  /// Refuse (ResourceError) when the result would need more bytes than this. Default 4 GiB.
  std::size_t max_bytes = std::size_t{4} << 30;
  /// Square results only (all pairs, subset pairs): replace D by (D + D^T) / 2, so that backends
  /// that are symmetric only approximately (fast marching, heat) give an exactly symmetric matrix.
  bool symmetrize = false;
  /// Early-stop radius passed to every query (metres); entries beyond are +inf.
  double radius = infinity;
};

/// Bytes of an n_rows x n_cols matrix of doubles (saturates at SIZE_MAX instead of overflowing).
constexpr std::size_t distance_matrix_bytes(std::size_t n_rows, std::size_t n_cols) {
  if (n_rows == 0 || n_cols == 0) return 0;
  constexpr std::size_t max = std::numeric_limits<std::size_t>::max();
  if (n_rows > max / sizeof(double) / n_cols) return max;
  return n_rows * n_cols * sizeof(double);
}

/// Backends with caller-provided scratch and in-place output (DijkstraGeodesics,
/// FastMarchingGeodesics); the matrix builders use it to avoid one allocation per row.
template <class B>
concept GeodesicBackendWithWorkspace = GeodesicBackend<B> &&
    requires(const B& b, typename B::Workspace& ws, std::span<const Index> src, double r,
             std::span<double> out) {
  {b.distance_into(src, r, ws, out)};
};

namespace detail {

inline void check_matrix_memory(std::size_t rows, std::size_t cols, const DistanceMatrixOptions& opts,
                                const char* who) {
  const std::size_t bytes = distance_matrix_bytes(rows, cols);
  if (bytes > opts.max_bytes) {
    auto mib = [](std::size_t b) {
      return std::to_string(static_cast<double>(b) / (1024.0 * 1024.0)) + " MiB";
    };
    throw ResourceError(std::string(who) + ": a " + std::to_string(rows) + " x " + std::to_string(cols) +
                        " distance matrix needs " + mib(bytes) + ", more than the limit of " +
                        mib(opts.max_bytes) +
                        " (DistanceMatrixOptions::max_bytes); use fewer sources or landmarks");
  }
}

// The rows of a matrix on core/parallel_for.hpp's workers, one scratch per worker.
inline unsigned resolve_threads(unsigned requested, std::size_t rows) {
  return resolve_thread_count(requested, rows);
}
template <class MakeScratch, class Task>
void parallel_rows(std::size_t rows, unsigned threads, MakeScratch make_scratch, Task task) {
  parallel_for_scratch(rows, threads, std::move(make_scratch), std::move(task));
}

// One query into `out` (length #V), through the workspace interface when the backend has one.
template <GeodesicBackend B>
struct RowQuery {
  const B& b;
  double radius;
  auto make() const {
    if constexpr (GeodesicBackendWithWorkspace<B>)
      return typename B::Workspace{};
    else
      return 0;
  }
  template <class Scratch>
  void operator()(Index src, Scratch& scratch, std::span<double> out) const {
    const std::array<Index, 1> s{src};
    if constexpr (GeodesicBackendWithWorkspace<B>) {
      b.distance_into(s, radius, scratch, out);
    } else {
      const VertexField d = b.distance(std::span<const Index>(s), radius);
      std::copy(d.data(), d.data() + d.size(), out.begin());
    }
  }
};

inline void symmetrize_in_place(DistanceMatrix& D) {
  const Eigen::Index n = D.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double m = 0.5 * (D(i, j) + D(j, i));  // inf stays inf (both are inf: one component)
      D(i, j) = D(j, i) = m;
    }
}

}  // namespace detail

/// Row i holds the distances (metres) from `sources[i]` to all #V vertices: an n x #V matrix.
/// \tparam B a model of GeodesicBackend (thread-safe const `distance`, as the concept requires).
/// \throws InvalidArgument for an empty list or a source outside [0, #V) (before any work);
///         ResourceError if n x #V doubles exceed `opts.max_bytes`; whatever the backend throws.
template <GeodesicBackend B>
DistanceMatrix distance_rows(const B& backend, std::span<const Index> sources,
                             const DistanceMatrixOptions& opts = {}) {
  const Index nv = backend_num_vertices(backend);
  check_sources(sources, nv, "distance_rows");
  if (std::isnan(opts.radius) || opts.radius < 0) throw InvalidArgument("distance_rows: radius must be >= 0");
  detail::check_matrix_memory(sources.size(), static_cast<std::size_t>(nv), opts, "distance_rows");
  DistanceMatrix D(static_cast<Eigen::Index>(sources.size()), nv);
  const detail::RowQuery<B> q{backend, opts.radius};
  detail::parallel_rows(
      sources.size(), detail::resolve_threads(opts.threads, sources.size()), [&] { return q.make(); },
      [&](std::size_t r, auto& scratch) {
        q(sources[r], scratch,
          std::span<double>(D.row(static_cast<Eigen::Index>(r)).data(), static_cast<std::size_t>(nv)));
      });
  return D;
}

/// All pairs: the #V x #V matrix D(i, j) = distance from i to j (metres); `opts.symmetrize`
/// averages it with its transpose.
/// \throws ResourceError if #V^2 doubles exceed `opts.max_bytes`; whatever the backend throws.
template <GeodesicBackend B>
DistanceMatrix distance_matrix(const B& backend, const DistanceMatrixOptions& opts = {}) {
  const Index nv = backend_num_vertices(backend);
  detail::check_matrix_memory(static_cast<std::size_t>(nv), static_cast<std::size_t>(nv), opts,
                              "distance_matrix");
  if (nv == 0) return DistanceMatrix(0, 0);
  std::vector<Index> all(static_cast<std::size_t>(nv));
  for (Index v = 0; v < nv; ++v) all[v] = v;
  DistanceMatrix D = distance_rows(backend, all, opts);
  if (opts.symmetrize) detail::symmetrize_in_place(D);
  return D;
}

/// Pairs within a subset (farthest-point samples, landmarks): the n x n matrix
/// D(i, j) = distance from subset[i] to subset[j]. Each thread keeps one #V row of scratch.
/// \throws InvalidArgument for an empty subset or an index outside [0, #V); ResourceError if
///         n^2 doubles exceed `opts.max_bytes`; whatever the backend throws.
template <GeodesicBackend B>
DistanceMatrix distance_matrix(const B& backend, std::span<const Index> subset,
                               const DistanceMatrixOptions& opts = {}) {
  const Index nv = backend_num_vertices(backend);
  check_sources(subset, nv, "distance_matrix");
  if (std::isnan(opts.radius) || opts.radius < 0)
    throw InvalidArgument("distance_matrix: radius must be >= 0");
  const std::size_t n = subset.size();
  detail::check_matrix_memory(n, n, opts, "distance_matrix");
  DistanceMatrix D(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  const detail::RowQuery<B> q{backend, opts.radius};
  struct Scratch {
    decltype(q.make()) query;
    std::vector<double> row;
  };
  detail::parallel_rows(
      n, detail::resolve_threads(opts.threads, n),
      [&] {
        return Scratch{q.make(), std::vector<double>(static_cast<std::size_t>(nv))};
      },
      [&](std::size_t r, Scratch& s) {
        q(subset[r], s.query, std::span<double>(s.row));
        for (std::size_t c = 0; c < n; ++c)
          D(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
              s.row[static_cast<std::size_t>(subset[c])];
      });
  if (opts.symmetrize) detail::symmetrize_in_place(D);
  return D;
}

}  // namespace descry
