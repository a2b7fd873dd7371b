// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The cotangent stiffness matrix C of a triangle mesh (eq. 3 of Mohamed & Ben Hamza, the
/// FEM/FVM discretisation of Pinkall-Polthier and Meyer et al.):
///
///     c_ij = (cot a_ij + cot b_ij) / 2,   C_ij = -c_ij (i ~ j),   C_ii = sum_j c_ij,
///
/// where a_ij, b_ij are the angles opposite edge ij in its (one or two) faces.
///
/// **Sign convention.** C is *positive semidefinite* (the "stiffness" or "minus Laplacian"
/// convention): f^T C f = integral of |grad f|^2 >= 0, C 1 = 0, and the discrete Laplace-Beltrami
/// operator is Delta f = -R^{-1} C f with R the mass matrix (mass_matrix.hpp). Boundary edges
/// get the one cotangent they have, which is the natural (Neumann) boundary condition.
///
/// **Robustness.** Every corner cotangent is dot(u, v) / |u x v| with u, v the two edges leaving
/// the corner. The cross-product norm |u x v| (twice the face area, the same for the three
/// corners of a face) is raised to at least `area_floor * (l0^2 + l1^2 + l2^2)`. So zero-area
/// and needle faces give large but finite weights (|cot| <= 1 / (2 area_floor) roughly), and
/// since the three cotangents of a face are scaled by one common factor, each face's
/// contribution stays positive semidefinite and C stays PSD. A face whose three vertices
/// coincide (all edge lengths 0) contributes nothing. Nothing else is clamped: negative
/// cotangents of obtuse angles are kept (they are correct FEM weights).
///
/// **Intrinsic Delaunay (optional).** With `intrinsic_delaunay = true` the edges of the
/// triangulation are flipped on their *intrinsic* lengths (Bobenko-Springborn; the geometry is
/// unchanged, only which geodesic triangles are used) until every interior edge satisfies
/// a_ij + b_ij <= pi, i.e. c_ij >= 0. This gives a Laplacian with non-negative weights (a
/// maximum principle) on meshes with obtuse triangles. Flips are bounded by
/// `max_flips_per_edge * #E` (CGAL #5010: degenerate input can otherwise cycle); hitting the
/// bound is reported in the result, and the matrix is still a valid PSD Laplacian.

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

/// Options of cotan_laplacian().
struct CotanLaplacianOptions {
  /// Floor on |u x v| of each face, relative to the sum of its squared edge lengths (an
  /// equilateral face has 0.29). Dimensionless, must be in [0, 0.1].
  double area_floor = 1e-10;
  /// Flip to the intrinsic Delaunay triangulation before assembling (see the file comment).
  bool intrinsic_delaunay = false;
  /// Bound on the number of flips, as a multiple of the edge count. Must be >= 1.
  int max_flips_per_edge = 100;
};

/// Result of cotan_laplacian_detailed().
struct CotanLaplacianResult {
  /// #V by #V symmetric PSD stiffness matrix (units: dimensionless, cotangents).
  Eigen::SparseMatrix<double> C;
  /// Faces whose |u x v| was raised to the floor (zero-area, needle and cap faces).
  Index clamped_faces = 0;
  /// Faces with all three vertices at one point; they contribute nothing.
  Index skipped_faces = 0;
  /// Intrinsic Delaunay only: the number of edge flips performed.
  Index flips = 0;
  /// Intrinsic Delaunay only: false when the flip bound was hit before every edge was Delaunay.
  bool delaunay_converged = true;
};

/// The cotangents of the three corners of triangle (p0, p1, p2), entry k for the corner at p_k,
/// with the cross-product floor described in the file comment.
/// \param area_floor relative floor on |u x v| (see CotanLaplacianOptions::area_floor).
/// \param clamped set to true when the floor was applied or the face is a point.
/// \returns all zeros if the three points coincide.
inline std::array<double, 3> face_cotangents(const Vector3& p0, const Vector3& p1, const Vector3& p2,
                                             double area_floor, bool* clamped = nullptr) {
  const Vector3 e0 = p2 - p1, e1 = p0 - p2, e2 = p1 - p0;  // e_k is opposite corner k
  const double s = e0.squaredNorm() + e1.squaredNorm() + e2.squaredNorm();
  double cross = e2.cross(-e1).norm();
  const double floor = area_floor * s;
  if (clamped) *clamped = false;
  if (!(s > 0.0)) {
    if (clamped) *clamped = true;
    return {0.0, 0.0, 0.0};
  }
  if (cross < floor) {
    cross = floor;
    if (clamped) *clamped = true;
  }
  // Corner k: edges leaving p_k are -e_{k+2} ... written out to keep signs obvious.
  return {e2.dot(-e1) / cross, e0.dot(-e2) / cross, e1.dot(-e0) / cross};
}

namespace detail {

inline void check_laplacian_options(const CotanLaplacianOptions& o, const char* who) {
  if (!(o.area_floor >= 0.0 && o.area_floor <= 0.1))
    throw InvalidArgument(std::string(who) + ": area_floor must be in [0, 0.1], got " +
                          std::to_string(o.area_floor));
  if (o.max_flips_per_edge < 1) throw InvalidArgument(std::string(who) + ": max_flips_per_edge must be >= 1");
}

/// Area of a triangle from its edge lengths, Kahan's stable form of Heron's formula; 0 for
/// lengths that violate the triangle inequality (rounding of a degenerate face).
inline double area_from_lengths(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return q > 0.0 ? 0.25 * std::sqrt(q) : 0.0;
}

/// A triangulation given by combinatorics and edge lengths only (a Delta-complex after flips):
/// side k of face f runs from faces[f][k] to faces[f][(k+1)%3] and is edge face_edges[f][k].
struct IntrinsicTriangulation {
  std::vector<std::array<Index, 3>> faces;
  std::vector<std::array<Index, 3>> face_edges;
  std::vector<double> length;
  /// The two sides (3 f + k) of a flippable edge; only meaningful where flippable[e].
  std::vector<std::array<Index, 2>> sides;
  std::vector<char> flippable;
};

template <TriangleMesh M>
IntrinsicTriangulation make_intrinsic_triangulation(const M& mesh) {
  IntrinsicTriangulation T;
  const Index nf = num_faces(mesh);
  T.faces.resize(static_cast<std::size_t>(nf));
  T.face_edges.resize(static_cast<std::size_t>(nf));
  struct HalfEdge {
    std::uint64_t key;
    Index slot;
  };
  std::vector<HalfEdge> he(static_cast<std::size_t>(nf) * 3);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    T.faces[f] = {t[0], t[1], t[2]};
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
      he[3 * static_cast<std::size_t>(f) + k] = {(std::uint64_t(a) << 32) | b, 3 * f + k};
    }
  }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key < y.key || (x.key == y.key && x.slot < y.slot);
  });
  std::size_t i = 0;
  while (i < he.size()) {
    std::size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const Index e = static_cast<Index>(T.length.size());
    const Index s0 = he[i].slot;
    const auto t = T.faces[s0 / 3];
    T.length.push_back(
        (Vector3(position(mesh, t[s0 % 3])) - Vector3(position(mesh, t[(s0 % 3 + 1) % 3]))).norm());
    bool flip_ok = false;
    std::array<Index, 2> sd{-1, -1};
    if (j - i == 2) {
      const Index s1 = he[i + 1].slot;
      const auto u = T.faces[s1 / 3];
      // Opposite orientation in the two faces, and two distinct faces.
      flip_ok = t[s0 % 3] == u[(s1 % 3 + 1) % 3] && s0 / 3 != s1 / 3;
      sd = {s0, s1};
    }
    for (std::size_t q = i; q < j; ++q) T.face_edges[he[q].slot / 3][he[q].slot % 3] = e;
    T.sides.push_back(sd);
    T.flippable.push_back(flip_ok ? 1 : 0);
    i = j;
  }
  return T;
}

/// An edge is flipped only if cot a + cot b is below -kDelaunayFlipTolerance (relative to the
/// edge's squared length): rounding noise on a co-circular pair must not flip it back and forth.
inline constexpr double kDelaunayFlipTolerance = 1e-12;

/// Flips T to the intrinsic Delaunay triangulation; returns {flips, converged}.
inline std::pair<Index, bool> flip_to_delaunay(IntrinsicTriangulation& T, int max_flips_per_edge) {
  const Index ne = static_cast<Index>(T.length.size());
  const std::int64_t max_flips = static_cast<std::int64_t>(max_flips_per_edge) * std::max<Index>(ne, 1);
  auto len = [&](Index f, int k) { return T.length[T.face_edges[f][k]]; };
  // Sign of cot of the angle opposite side k of face f, times 4*area (so no division).
  auto cot4a = [&](Index f, int k) {
    const double l = len(f, k), p = len(f, (k + 1) % 3), q = len(f, (k + 2) % 3);
    return p * p + q * q - l * l;
  };
  auto area = [&](Index f) { return area_from_lengths(len(f, 0), len(f, 1), len(f, 2)); };
  // Angle at the corner between sides k and k+2 (i.e. at vertex faces[f][k]).
  auto corner_angle = [&](Index f, int k) {
    const double opp = len(f, (k + 1) % 3), a = len(f, k), b = len(f, (k + 2) % 3);
    if (!(a > 0.0 && b > 0.0)) return 0.0;
    return std::acos(std::clamp((a * a + b * b - opp * opp) / (2 * a * b), -1.0, 1.0));
  };
  auto non_delaunay = [&](Index e) {
    if (!T.flippable[e]) return false;
    const Index f0 = T.sides[e][0] / 3, f1 = T.sides[e][1] / 3;
    if (f0 == f1) return false;  // both sides in one face (possible in a Delta-complex)
    const int k0 = T.sides[e][0] % 3, k1 = T.sides[e][1] % 3;
    const double a0 = area(f0), a1 = area(f1);
    // cot a + cot b < 0  <=>  c0 * a1 + c1 * a0 < 0 with c = 4 A cot.
    const double c0 = cot4a(f0, k0), c1 = cot4a(f1, k1);
    const double l2 = len(f0, k0) * len(f0, k0);
    return c0 * a1 + c1 * a0 < -kDelaunayFlipTolerance * l2 * (a0 + a1);
  };
  std::vector<Index> stack;
  std::vector<char> queued(static_cast<std::size_t>(ne), 1);
  stack.reserve(static_cast<std::size_t>(ne));
  for (Index e = ne - 1; e >= 0; --e) stack.push_back(e);
  std::int64_t flips = 0;
  while (!stack.empty()) {
    const Index e = stack.back();
    stack.pop_back();
    queued[e] = 0;
    if (!non_delaunay(e)) continue;
    if (flips >= max_flips) return {static_cast<Index>(flips), false};
    const Index f0 = T.sides[e][0] / 3, f1 = T.sides[e][1] / 3;
    const int k0 = T.sides[e][0] % 3, k1 = T.sides[e][1] % 3;
    // f0 = (a, b, c) with side k0 = a->b; f1 = (b, a, d) with side k1 = b->a.
    const Index a = T.faces[f0][k0], b = T.faces[f0][(k0 + 1) % 3], c = T.faces[f0][(k0 + 2) % 3];
    const Index d = T.faces[f1][(k1 + 2) % 3];
    const Index e_bc = T.face_edges[f0][(k0 + 1) % 3], e_ca = T.face_edges[f0][(k0 + 2) % 3];
    const Index e_ad = T.face_edges[f1][(k1 + 1) % 3], e_db = T.face_edges[f1][(k1 + 2) % 3];
    // Quad a, d, b, c: must be strictly convex at a and b for the flip to exist.
    const double ang_a = corner_angle(f0, k0) + corner_angle(f1, (k1 + 1) % 3);
    const double ang_b = corner_angle(f0, (k0 + 1) % 3) + corner_angle(f1, k1);
    if (!(ang_a < std::numbers::pi && ang_b < std::numbers::pi)) continue;
    const double lac = T.length[e_ca], lad = T.length[e_ad];
    const double lcd2 = lac * lac + lad * lad - 2 * lac * lad * std::cos(ang_a);
    if (!(lcd2 > 0.0) || !std::isfinite(lcd2)) continue;
    const double lcd = std::sqrt(lcd2);
    // Both new faces must be proper triangles in floating point.
    if (!(area_from_lengths(lac, lad, lcd) > 0.0 &&
          area_from_lengths(T.length[e_db], T.length[e_bc], lcd) > 0.0))
      continue;
    T.faces[f0] = {c, a, d};
    T.face_edges[f0] = {e_ca, e_ad, e};
    T.faces[f1] = {d, b, c};
    T.face_edges[f1] = {e_db, e_bc, e};
    T.length[e] = lcd;
    T.sides[e] = {3 * f0 + 2, 3 * f1 + 2};
    // Remap the sides of the four outer edges at once (an edge may occupy two of them).
    auto remap = [&](Index s) {
      if (s == 3 * f0 + (k0 + 2) % 3) return 3 * f0 + 0;
      if (s == 3 * f1 + (k1 + 1) % 3) return 3 * f0 + 1;
      if (s == 3 * f1 + (k1 + 2) % 3) return 3 * f1 + 0;
      if (s == 3 * f0 + (k0 + 1) % 3) return 3 * f1 + 1;
      return s;
    };
    const std::array<Index, 4> outer{e_ca, e_ad, e_db, e_bc};
    for (int q = 0; q < 4; ++q) {
      const Index x = outer[q];
      if (!T.flippable[x] || std::find(outer.begin(), outer.begin() + q, x) != outer.begin() + q) continue;
      for (Index& s : T.sides[x]) s = remap(s);
    }
    ++flips;
    for (Index n : {e_bc, e_ca, e_ad, e_db})
      if (!queued[n]) {
        queued[n] = 1;
        stack.push_back(n);
      }
  }
  return {static_cast<Index>(flips), true};
}

/// One face's weight w on edge {a, b}: adds -w to C_ab and C_ba and w to C_aa and C_bb.
struct EdgeWeight {
  Index a, b;
  double w;
};

/// C from edge weights (duplicates summed), built directly in compressed column form: each
/// vertex's records are bucketed, sorted by neighbour (a dozen entries) and merged, with the
/// diagonal (their sum) in place, instead of a general setFromTriplets (4 triplets per record,
/// a transposed copy and a global duplicate pass; docs/benchmarks.md compares them).
/// Vertices in no record get an empty column, as with triplets.
inline Eigen::SparseMatrix<double> assemble_edge_weights(Index nv, const std::vector<EdgeWeight>& rec) {
  struct Entry {
    Index nb;
    double w;
  };
  std::vector<Index> start(static_cast<std::size_t>(nv) + 1, 0);
  for (const EdgeWeight& r : rec) {
    ++start[static_cast<std::size_t>(r.a) + 1];
    ++start[static_cast<std::size_t>(r.b) + 1];
  }
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Entry> ent(static_cast<std::size_t>(start[nv]));
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (const EdgeWeight& r : rec) {
      ent[static_cast<std::size_t>(fill[r.a]++)] = {r.b, r.w};
      ent[static_cast<std::size_t>(fill[r.b]++)] = {r.a, r.w};
    }
  }
  // Merge in place; count distinct neighbours per vertex (+1 for the diagonal). Duplicates
  // (an interior edge comes once from each of its faces) are summed first, in record order,
  // through a per-neighbour slot stamped with the current vertex; only the distinct
  // neighbours (about the valence) are then insertion-sorted. Sorting all records (twice the
  // valence) was the assembly's main cost.
  std::vector<Index> count(static_cast<std::size_t>(nv), 0);
  std::vector<Index> stamp(static_cast<std::size_t>(nv), -1), slot(static_cast<std::size_t>(nv), 0);
  for (Index v = 0; v < nv; ++v) {
    Entry* first = ent.data() + start[v];
    Entry* last = ent.data() + start[v + 1];
    if (first == last) continue;
    Entry* out = first;
    for (Entry* p = first; p < last; ++p) {
      const Index nb = p->nb;
      if (stamp[nb] == v) {
        first[slot[nb]].w += p->w;
      } else {
        stamp[nb] = v;
        slot[nb] = static_cast<Index>(out - first);
        *out++ = *p;
      }
    }
    for (Entry* p = first + 1; p < out; ++p) {
      const Entry e = *p;
      Entry* q = p;
      while (q > first && (q - 1)->nb > e.nb) {
        *q = *(q - 1);
        --q;
      }
      *q = e;
    }
    count[v] = static_cast<Index>(out - first) + 1;
  }
  Eigen::SparseMatrix<double> C(nv, nv);
  std::int64_t nnz = 0;
  for (Index v = 0; v < nv; ++v) nnz += count[v];
  C.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = C.outerIndexPtr();
  int* inner = C.innerIndexPtr();
  double* val = C.valuePtr();
  int k = 0;
  for (Index v = 0; v < nv; ++v) {
    outer[v] = k;
    if (count[v] == 0) continue;
    const Entry* e = ent.data() + start[v];
    const Entry* end = e + (count[v] - 1);
    double diag = 0.0;
    for (const Entry* p = e; p < end; ++p) diag += p->w;
    bool placed = false;
    for (const Entry* p = e; p < end; ++p) {
      if (!placed && p->nb > v) {
        inner[k] = v;
        val[k++] = diag;
        placed = true;
      }
      inner[k] = p->nb;
      val[k++] = -p->w;
    }
    if (!placed) {
      inner[k] = v;
      val[k++] = diag;
    }
  }
  outer[nv] = k;
  return C;
}

}  // namespace detail

/// Assembles the cotangent stiffness matrix C in O(F) (duplicates summed, compressed, rows sorted).
/// \tparam M a model of TriangleMesh; faces need not be consistently oriented.
/// \param mesh #V vertices (metres), #F faces. Vertices in no face get an empty row.
/// \param opts see CotanLaplacianOptions.
/// \returns C (#V by #V, symmetric, PSD, rows summing to 0) and clamping/flip statistics.
/// \throws InvalidMeshError for an empty mesh, non-finite coordinates, bad or repeated indices.
/// \throws InvalidArgument for options outside their domain.
template <TriangleMesh M>
CotanLaplacianResult cotan_laplacian_detailed(const M& mesh, const CotanLaplacianOptions& opts = {}) {
  detail::check_laplacian_options(opts, "cotan_laplacian");
  check_nonempty(mesh, "cotan_laplacian");
  check_mesh(mesh, "cotan_laplacian");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  CotanLaplacianResult out;
  std::vector<detail::EdgeWeight> rec;
  rec.reserve(static_cast<std::size_t>(nf) * 3);
  if (!opts.intrinsic_delaunay) {
    for (Index f = 0; f < nf; ++f) {
      const auto t = face(mesh, f);
      bool clamped = false;
      const Vector3 p0 = position(mesh, t[0]), p1 = position(mesh, t[1]), p2 = position(mesh, t[2]);
      const auto cot = face_cotangents(p0, p1, p2, opts.area_floor, &clamped);
      if (clamped) {
        if (cot[0] == 0.0 && cot[1] == 0.0 && cot[2] == 0.0 && p0 == p1 && p1 == p2) {
          ++out.skipped_faces;
          continue;
        }
        ++out.clamped_faces;
      }
      for (int k = 0; k < 3; ++k) rec.push_back({t[(k + 1) % 3], t[(k + 2) % 3], 0.5 * cot[k]});
    }
  } else {
    auto T = detail::make_intrinsic_triangulation(mesh);
    const auto [flips, ok] = detail::flip_to_delaunay(T, opts.max_flips_per_edge);
    out.flips = flips;
    out.delaunay_converged = ok;
    for (Index f = 0; f < nf; ++f) {
      std::array<double, 3> l{}, l2{};
      for (int k = 0; k < 3; ++k) {
        l[k] = T.length[T.face_edges[f][k]];
        l2[k] = l[k] * l[k];
      }
      const double s = l2[0] + l2[1] + l2[2];
      if (!(s > 0.0)) {
        ++out.skipped_faces;
        continue;
      }
      double cross = 2.0 * detail::area_from_lengths(l[0], l[1], l[2]);
      if (cross < opts.area_floor * s) {
        cross = opts.area_floor * s;
        ++out.clamped_faces;
      }
      const auto& v = T.faces[f];
      // Side k (v[k] -> v[k+1]) is opposite corner v[k+2]: cot = (p^2 + q^2 - l^2) / (2 |cross|).
      for (int k = 0; k < 3; ++k) {
        const double cot = (l2[(k + 1) % 3] + l2[(k + 2) % 3] - l2[k]) / (2.0 * cross);
        if (v[k] != v[(k + 1) % 3]) rec.push_back({v[k], v[(k + 1) % 3], 0.5 * cot});
      }
    }
  }
  out.C = detail::assemble_edge_weights(nv, rec);
  return out;
}

/// The cotangent stiffness matrix C only; see cotan_laplacian_detailed().
/// \code
/// descry::EigenMesh m = ...;
/// Eigen::SparseMatrix<double> C = descry::cotan_laplacian(m);            // PSD, C * 1 = 0
/// auto Cd = descry::cotan_laplacian(m, {.intrinsic_delaunay = true});    // non-negative weights
/// \endcode
/// \throws as cotan_laplacian_detailed().
template <TriangleMesh M>
Eigen::SparseMatrix<double> cotan_laplacian(const M& mesh, const CotanLaplacianOptions& opts = {}) {
  return cotan_laplacian_detailed(mesh, opts).C;
}

}  // namespace descry
