// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `IntegralGeodesic<Backend>`: Hilaga et al.'s integral geodesic mu (SIGGRAPH 2001; eq. 9 of
/// Huang et al.), mu(v) = integral over S of g(v, p) dp, approximated by
/// sum_i g(v, b_i) * area(b_i) over base vertices b_i, then normalised.
///
/// Base vertices (greedy cover, docs/algorithms.md, "Multiresolution Reeb graph"): the lowest-index
/// uncovered vertex becomes a base; every uncovered vertex within geodesic radius r = sqrt(c * area)
/// joins its cell. area(b_i) is the lumped area (one third of the incident triangle areas) of the
/// vertices of the cell, so the cells partition the surface area exactly. (Bespalov's Java MRG code
/// assigns each triangle to its highest-index vertex; the lumped area is the symmetric choice.)
/// The cover uses radius-limited searches, then one full solve per base runs on
/// `threads` workers (core/parallel_for.hpp), each accumulating its own partial sum (no locks).
///
/// Vertices not reachable from a base (another surface component) receive nothing from it, as in
/// Bespalov's Java MRG code (g treated as 0): each component's mu integrates over that component only.
///
/// Invariance: the bases depend only on the connectivity and r/scale, so mu_N is invariant to
/// rigid motions and uniform scale (mu scales by s^3, which every normalisation but `none`
/// removes: range and hilaga by dividing by the frame's own mu, fixed by dividing by A^{3/2}).
///
/// Cost: #bases full solves (Dijkstra: O(N log N) each) plus the cover; memory O(N * threads).
/// c = 0.005 gives on the order of 100-200 bases.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/parallel_for.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mesh/check.hpp"
#include "descry/morse/morse_function.hpp"

namespace descry {

/// How mu is normalised.
enum class MuNormalization {
  range,   ///< mu_N = (mu - min) / (max - min), in [0, 1] (Huang et al. eq. 9; default)
  hilaga,  ///< mu_N = (mu - min) / max, in [0, 1 - min/max] (Hilaga et al. 2001; Bespalov's Java MRG code)
  none,    ///< raw mu, m^3 (distance times area)
  /// mu_N = clamp((mu_s - lo) / (hi - lo), 0, 1) with the scale-free mu_s = mu / A^{3/2} (A the
  /// total surface area) and [lo, hi] = `IntegralGeodesicOptions::reference`, one range shared by
  /// every frame compared (a sequence's or a database's), so the cuts do not move with each
  /// frame's own min and max. Scale-free so that one reference serves people of different size.
  fixed,
};

/// The reference range of MuNormalization::fixed, in units of the scale-free mu / A^{3/2}
/// (dimensionless; a sphere has mu / A^{3/2} = sqrt(pi) / 4 = 0.443 everywhere).
struct MuReference {
  Scalar lo = 0, hi = 0;
};

/// Options of `IntegralGeodesic`.
struct IntegralGeodesicOptions {
  /// Cover radius coefficient: r = sqrt(c * surface area). Must be > 0.
  Scalar c = 0.005;
  MuNormalization normalization = MuNormalization::range;
  /// MuNormalization::fixed only: finite, lo < hi.
  MuReference reference = {};
  /// Worker threads for the per-base solves; 0 = hardware concurrency.
  unsigned threads = 0;
};

/// ";mu_ref=LO,HI" (17 significant digits) for MuNormalization::fixed, else "": what a
/// descriptor's parameters() appends so that caches keep frames of different references apart.
inline std::string fixed_reference_tag(const IntegralGeodesicOptions& o) {
  if (o.normalization != MuNormalization::fixed) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ";mu_ref=%.17g,%.17g", o.reference.lo, o.reference.hi);
  return buf;
}

/// Details of one evaluation (for benchmarks, diagnostics and tests).
struct IntegralGeodesicResult {
  VertexField mu;                  ///< normalised as requested
  VertexField mu_raw;              ///< un-normalised mu, m^3
  std::vector<Index> bases;        ///< base vertices, in the order chosen
  std::vector<Scalar> base_areas;  ///< area of each base's cell, m^2 (sums to the surface area)
  Scalar radius = 0;               ///< cover radius r, m
  Scalar area = 0;                 ///< total surface area A, m^2 (mu_raw / A^{3/2} is scale-free)
};

/// Per-vertex lumped area: one third of the area of each incident triangle, m^2.
template <TriangleMesh M>
VertexField lumped_vertex_areas(const M& mesh) {
  VertexField a = VertexField::Zero(num_vertices(mesh));
  for (Index f = 0; f < num_faces(mesh); ++f) {
    const auto t = face(mesh, f);
    const Vector3 p0 = position(mesh, t[0]), p1 = position(mesh, t[1]), p2 = position(mesh, t[2]);
    const Scalar A = 0.5 * (p1 - p0).cross(p2 - p0).norm() / 3.0;
    for (int k = 0; k < 3; ++k) a[t[k]] += A;
  }
  return a;
}

/// Hilaga's integral geodesic on any geodesic backend.
template <GeodesicBackend Backend>
struct IntegralGeodesic {
  IntegralGeodesicOptions options{};
  typename Backend::Options backend_options{};

  /// mu_N per vertex (see MuNormalization).
  /// \throws InvalidArgument if c <= 0 or not finite, or (fixed) a reference that is not finite
  ///         with lo < hi; InvalidMeshError for an empty mesh, NaN coordinates, bad indices or
  ///         zero total area; whatever the backend throws.
  template <TriangleMesh M>
  VertexField values(const M& mesh) const {
    return compute(mesh).mu;
  }

  /// The full result, building the backend on `mesh`.
  template <TriangleMesh M>
  IntegralGeodesicResult compute(const M& mesh) const {
    check_mesh(mesh, "IntegralGeodesic");
    check_nonempty(mesh, "IntegralGeodesic");
    const Backend backend(mesh, backend_options);
    return compute(mesh, backend);
  }

  /// The full result on a backend the caller prepared for `mesh`.
  template <TriangleMesh M>
  IntegralGeodesicResult compute(const M& mesh, const Backend& backend) const {
    if (!(options.c > 0.0) || !std::isfinite(options.c))
      throw InvalidArgument("IntegralGeodesic: c must be a finite positive number");
    if (options.normalization == MuNormalization::fixed) check_reference(options.reference);
    check_mesh(mesh, "IntegralGeodesic");
    check_nonempty(mesh, "IntegralGeodesic");
    const Index nv = num_vertices(mesh);
    if (backend_num_vertices(backend) != nv)
      throw InvalidArgument("IntegralGeodesic: backend was prepared for another mesh");
    const VertexField va = lumped_vertex_areas(mesh);
    const Scalar total = va.sum();
    if (!(total > 0.0)) throw InvalidMeshError("IntegralGeodesic: mesh has zero surface area");

    IntegralGeodesicResult out;
    out.area = total;
    out.radius = std::sqrt(options.c * total);
    // Greedy cover, sequential by nature (each base depends on what is covered).
    std::vector<char> covered(static_cast<std::size_t>(nv), 0);
    for (Index v = 0; v < nv; ++v) {
      if (covered[v]) continue;
      const Index src[1] = {v};
      const VertexField d = backend.distance(std::span<const Index>(src, 1), out.radius);
      Scalar cell = 0;
      for (Index u = 0; u < nv; ++u)
        if (!covered[u] && d[u] <= out.radius) {
          covered[u] = 1;
          cell += va[u];
        }
      covered[v] = 1;  // even if the backend reports a tiny non-zero distance at the source
      out.bases.push_back(v);
      out.base_areas.push_back(cell);
    }

    // Full solves, one per base, on worker threads with private accumulators.
    const auto nb = out.bases.size();
    // A static partition (base i on worker i mod nt), so the sum below is the same every run.
    const unsigned nt = resolve_thread_count(options.threads, nb);
    std::vector<VertexField> partial(nt, VertexField::Zero(nv));
    detail::run_workers(nt, [&](unsigned t) {
      for (std::size_t i = t; i < nb; i += nt) {
        const Index src[1] = {out.bases[i]};
        const VertexField g = backend.distance(std::span<const Index>(src, 1));
        for (Index u = 0; u < nv; ++u)
          if (std::isfinite(g[u])) partial[t][u] += g[u] * out.base_areas[i];
      }
    });
    out.mu_raw = VertexField::Zero(nv);
    for (const auto& p : partial) out.mu_raw += p;  // fixed order: deterministic sum
    out.mu = normalize(out.mu_raw, options, total);
    return out;
  }

  /// The scale-free integral geodesic mu / A^{3/2} (A: total surface area, m^2), invariant to
  /// uniform scale; MuNormalization::fixed's reference is in its units.
  static VertexField scale_free(const VertexField& mu_raw, Scalar area) {
    return mu_raw / (area * std::sqrt(area));
  }

  /// \throws InvalidArgument unless lo and hi are finite and lo < hi.
  static void check_reference(const MuReference& ref) {
    if (!std::isfinite(ref.lo) || !std::isfinite(ref.hi) || !(ref.hi > ref.lo))
      throw InvalidArgument("IntegralGeodesic: the fixed reference needs finite lo < hi (lo " +
                            std::to_string(ref.lo) + ", hi " + std::to_string(ref.hi) + ")");
  }

  /// Applies `o.normalization` (with `o.reference` for fixed) to raw mu of a surface of total
  /// area `area` (m^2; used by fixed only). \throws InvalidArgument for a bad fixed reference.
  static VertexField normalize(const VertexField& mu_raw, const IntegralGeodesicOptions& o, Scalar area) {
    if (o.normalization != MuNormalization::fixed) return normalize(mu_raw, o.normalization);
    check_reference(o.reference);
    const Scalar lo = o.reference.lo, hi = o.reference.hi;
    return ((scale_free(mu_raw, area).array() - lo) / (hi - lo)).cwiseMax(0.0).cwiseMin(1.0).matrix();
  }

  /// Applies a normalisation to raw mu. A constant mu becomes all zeros.
  /// \throws InvalidArgument for MuNormalization::fixed (it needs the reference and the area).
  static VertexField normalize(const VertexField& mu, MuNormalization how) {
    if (how == MuNormalization::fixed)
      throw InvalidArgument("IntegralGeodesic::normalize: fixed needs the reference and the area");
    if (how == MuNormalization::none || mu.size() == 0) return mu;
    const Scalar lo = mu.minCoeff(), hi = mu.maxCoeff();
    if (how == MuNormalization::range) {
      if (!(hi > lo)) return VertexField::Zero(mu.size());
      return (mu.array() - lo) / (hi - lo);
    }
    if (!(hi > 0.0)) return VertexField::Zero(mu.size());
    return (mu.array() - lo) / hi;
  }
};

}  // namespace descry
