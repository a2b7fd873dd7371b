// SPDX-License-Identifier: MPL-2.0
#pragma once
// Point sets, distance matrices and bent meshes for the MDS tests: random points, brute-force
// Hausdorff, a Euclidean GeodesicBackend (landmark MDS is exact on it), isometric bends of
// strips and tubes, and the aligned distance of two canonical forms.

#include <algorithm>
#include <cmath>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/geodesic/geodesic_backend.hpp>
#include <descry/mds/alignment.hpp>
#include <descry/mds/canonical_form.hpp>
#include <descry/mds/classical_mds.hpp>
#include <descry/mesh/eigen_mesh.hpp>
#include <numbers>
#include <random>
#include <span>

namespace descry::test {

inline PointMatrix random_points(int n, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> N(0, scale);
  PointMatrix P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << N(rng), 0.5 * N(rng), 0.25 * N(rng);
  return P;
}

inline double brute_directed(const PointMatrix& X, const PointMatrix& Y, bool mean) {
  double acc = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    double m = INFINITY;
    for (Eigen::Index j = 0; j < Y.rows(); ++j) m = std::min(m, (X.row(i) - Y.row(j)).norm());
    acc = mean ? acc + m : std::max(acc, m);
  }
  return mean ? acc / X.rows() : acc;
}
inline DistanceMatrix euclidean(const PointMatrix& P) {
  DistanceMatrix D(P.rows(), P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = 0; j < P.rows(); ++j) D(i, j) = (P.row(i) - P.row(j)).norm();
  return D;
}

inline PointMatrix random_points_mds(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  PointMatrix P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << 3 * N(rng), 2 * N(rng), N(rng);
  return P;
}

// Euclidean distances between fixed points, as a GeodesicBackend: landmark MDS must then be exact.
struct EuclideanBackend {
  struct Options {};
  PointMatrix P;
  Index num_vertices() const { return static_cast<Index>(P.rows()); }
  VertexField distance(std::span<const Index> s) const { return distance(s, infinity); }
  VertexField distance(std::span<const Index> s, double r) const {
    check_sources(s, num_vertices(), "EuclideanBackend");
    VertexField d = VertexField::Constant(P.rows(), infinity);
    for (Index src : s)
      for (Eigen::Index v = 0; v < P.rows(); ++v) d[v] = std::min(d[v], (P.row(v) - P.row(src)).norm());
    for (Eigen::Index v = 0; v < P.rows(); ++v)
      if (d[v] > r) d[v] = infinity;
    return d;
  }
};
static_assert(GeodesicBackend<EuclideanBackend>);
// A 3 x 1 strip rolled onto a half cylinder: an exact isometry of the flat strip.
inline EigenMesh rolled(const EigenMesh& flat, double length) {
  EigenMesh m = flat;
  const double R = length / std::numbers::pi;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = flat.V(v, 0), y = flat.V(v, 1);
    m.V.row(v) << R * std::sin(x / R), y, R * (1 - std::cos(x / R));
  }
  return m;
}

// A tube along +z bent onto an arc of radius Rb in the x-z plane (near-isometric for r << Rb).
inline EigenMesh bent(const EigenMesh& tube, double Rb) {
  EigenMesh m = tube;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = tube.V(v, 0), y = tube.V(v, 1), z = tube.V(v, 2);
    const double phi = z / Rb, rho = Rb + x;
    m.V.row(v) << rho * std::cos(phi) - Rb, y, rho * std::sin(phi);
  }
  return m;
}

// A tube along +z, straight up to z0, bent by `angle` about the y axis over [z0, z0 + len]
// (an arc), straight again after: a limb in two poses with the same vertices.
inline EigenMesh joint(const EigenMesh& tube, double z0, double len, double angle) {
  EigenMesh m = tube;
  const double Rb = len / angle;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = tube.V(v, 0), y = tube.V(v, 1), z = tube.V(v, 2);
    if (z <= z0) continue;
    const double s = std::min(z - z0, len), phi = s / Rb, rho = Rb + x;
    Vector3 p(rho * std::cos(phi) - Rb, y, z0 + rho * std::sin(phi));
    if (z > z0 + len) p += (z - z0 - len) * Vector3(-std::sin(phi), 0, std::cos(phi));
    m.V.row(v) = p.transpose();
  }
  return m;
}

inline double hd(const CanonicalForm& a, const CanonicalForm& b) {
  return aligned_distance(a.points, b.points).distance;
}

// With ICP: needed when two principal variances coincide (a tube's round cross-section), where
// the principal axes in that plane are arbitrary.
inline double hd_icp(const CanonicalForm& a, const CanonicalForm& b) {
  AlignmentOptions o;
  o.method = AlignmentMethod::principal_axes_icp;
  return aligned_distance(a.points, b.points, o).distance;
}

}  // namespace descry::test
