// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Tung and Schmitt's orientation attribute (Tung & Schmitt 2004, 2005): a Hough-style histogram
/// of the planes of a node's triangles in one global principal-axes frame of the whole shape, as
/// a NodeAttribute model (docs/algorithms.md, "Augmented Reeb graph attributes"). The bin counts
/// (4 distances x 8 x 4 angles = 128) are those of Tung's public headers; no formulas were
/// published with code, so the following choices are descry's:
///
/// - **Frame** (`orientation_frame`): the surface centroid c and the principal axes e1, e2, e3
///   (decreasing variance) of MrgContext. An eigenvector has no sign, so descry fixes it with
///   the third moment m3_k (the area-weighted mean of ((x - c) . e_k)^3): e1 points to its
///   positive skew; of e2 and e3 the one whose standardised skewness |m3_k| / var_k^(3/2) is
///   larger is oriented the same way, and the other completes a right-handed frame (so a mirror
///   image is not confused with a rotation). A rigid motion of the mesh moves the frame with it
///   unless a skew decides a sign at rounding level (a shape symmetric about that plane) or two
///   variances are equal (the axes are then not unique): there the histogram is not invariant.
/// - **Distance**: d = |n . (q - c)| / rho, with n the unit normal of the piece's original face
///   (its orientation as the mesh gives it), q the mean of the piece's corners (any point of the
///   plane gives the same d) and rho = sqrt(var_1 + var_2 + var_3), the surface's RMS distance
///   from c, so d is scale invariant. Bins: [0, 0.25), [0.25, 0.5), [0.5, 0.75), [0.75, inf).
/// - **Angles** of n in the frame: the polar angle phi = acos(n . e1) in [0, pi], 4 bins of 45
///   degrees; the azimuth theta = atan2(n . e3, n . e2) in [0, 2 pi), 8 bins of 45 degrees.
/// - **Votes**: each clipped piece adds its area to bin (s * 4 + phi_bin) * 8 + theta_bin, so the
///   histogram's mass is the region's area (extensive, as NodeAttribute asks). A piece of a
///   degenerate face (zero or non-finite normal, hence zero area) votes nothing.
/// - **Comparison**: histogram_similarity, the same as the other histograms: min(mass) times
///   (1 - the 1D EMD of the normalised histograms over the flattened bin order). That order makes
///   the ground distance lexicographic: one azimuth step (the least stable angle, as e2 and e3
///   swap when their variances are close) costs least, a polar step 8 times more, a distance
///   step 32 times more.
///
/// Cost: O(pieces) per node.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "descry/amrg/node_attribute.hpp"
#include "descry/core/error.hpp"

namespace descry {

/// The orientation attribute's global frame of the context's mesh: columns e1, e2, e3, the
/// principal axes with the sign convention of the file comment (right-handed, orthonormal).
/// Cost O(1) (the moments are the context's).
inline Eigen::Matrix3d orientation_frame(const MrgContext& ctx) {
  Eigen::Matrix3d E = ctx.principal_axes();
  const Vector3& m3 = ctx.principal_third_moments();
  const Vector3& var = ctx.principal_variances();
  const auto skew = [&](int k) { return var[k] > 0 ? std::abs(m3[k]) / std::pow(var[k], 1.5) : 0.0; };
  if (m3[0] < 0) E.col(0) = -E.col(0);
  if (skew(2) > skew(1)) {
    if (m3[2] < 0) E.col(2) = -E.col(2);
    E.col(1) = E.col(2).cross(E.col(0));
  } else {
    if (m3[1] < 0) E.col(1) = -E.col(1);
    E.col(2) = E.col(0).cross(E.col(1));
  }
  return E;
}

/// Hough histogram of the node's triangle planes (see the file comment): distance_bins x
/// polar_bins x azimuth_bins area-weighted counts, default 4 x 4 x 8 = 128.
struct OrientationHistogram {
  std::size_t distance_bins = 4;
  std::size_t polar_bins = 4;
  std::size_t azimuth_bins = 8;

  std::string name() const { return "orientation"; }
  /// \throws InvalidArgument if a bin count is 0 or the product exceeds 2^16.
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    const std::size_t nd = distance_bins, np = polar_bins, na = azimuth_bins;
    if (nd == 0 || np == 0 || na == 0 || nd * np * na > (std::size_t{1} << 16))
      throw InvalidArgument("OrientationHistogram: bin counts must be >= 1 with at most 65536 bins in all");
    std::vector<double> h(nd * np * na, 0.0);
    const Eigen::Matrix3d E = orientation_frame(ctx);
    const Vector3& var = ctx.principal_variances();
    const double rho_sq = var.sum();
    const double rho = rho_sq > 0 ? std::sqrt(rho_sq) : (ctx.radius() > 0 ? ctx.radius() : 1.0);
    const auto bin = [](double t, std::size_t n) {  // t in [0, 1] -> [0, n); t >= 1 -> n - 1
      if (!(t > 0)) return std::size_t{0};
      return std::min(n - 1, static_cast<std::size_t>(t * static_cast<double>(n)));
    };
    const auto& P = ctx.positions();
    v.for_each_piece(ctx, [&](const MrgPiece& p) {
      if (!(p.area > 0) || p.polygon.size == 0) return;
      const auto t = face(ctx.mesh(), p.face);
      Vector3 n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
      const double len = n.norm();
      if (!(len > 0) || !std::isfinite(len)) return;
      n /= len;
      Vector3 q = Vector3::Zero();
      for (int k = 0; k < p.polygon.size; ++k) q += p.polygon.points[k];
      q /= p.polygon.size;
      const double d = std::abs(n.dot(q - ctx.centroid())) / rho;
      const Vector3 l = E.transpose() * n;
      const double phi = std::acos(std::clamp(l[0], -1.0, 1.0));
      double theta = std::atan2(l[2], l[1]);
      if (theta < 0) theta += 2 * std::numbers::pi;
      const std::size_t s = bin(d, nd), a = bin(phi / std::numbers::pi, np),
                        b = bin(theta / (2 * std::numbers::pi), na);
      h[(s * np + a) * na + b] += p.area;
    });
    return h;
  }
  double mass(std::span<const double> x) const { return histogram_mass(x); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return histogram_similarity(x, y);
  }
};

static_assert(NodeAttribute<OrientationHistogram>);

}  // namespace descry
