// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Tung and Schmitt's augmented node attributes (SMI 2004, IJSM 2005; docs/algorithms.md,
/// "Augmented Reeb graph attributes"), as NodeAttribute models. Their exact formulas were not
/// published with code; the choices below follow the data model of their headers (bin counts,
/// "closed with the barycentre", global PCA frame) and are documented here:
///
/// - `RelativeVolume`: the volume enclosed by the node's region closed with its barycentre b
///   (the sum of the signed tetrahedra (b, piece triangle), absolute value), m^3; normalised per
///   resolution like every attribute. Compares as min(x, y).
/// - `CordLengthHistogram` (16 bins): cords are the vectors from the region barycentre b to the
///   corners of its pieces, each corner weighted by its piece's area / corner count; bins cover
///   |cord| / radius in [0, 1], radius = the largest vertex distance from the surface centroid
///   (longer cords fall in the last bin), so the histogram is scale invariant.
/// - `CordAngleHistogram{axis}` (16 bins): the angle between a cord and the first (axis 0) or
///   second (axis 1) principal axis of the whole surface (area-weighted PCA), folded into
///   [0, pi/2] because an axis has no sign.
/// - `CurvatureHistogram` (16 bins): Koenderink's shape index in [-1, 1] (amrg/shape_index.hpp,
///   10 diffusion passes by default), one sample per piece (the mean of its face's three vertex
///   indices) weighted by the piece area.
///
/// - `OrientationHistogram` (128 bins, amrg/orientation_attribute.hpp): the Hough histogram of
///   the triangle planes in the global principal-axes frame; in the set only when its weight is
///   positive (default 0).
///
/// Histograms hold area-weighted counts (mass = region area) and compare with
/// histogram_similarity(): min(mass) * (1 - EMD of the normalised histograms), the 1D earth
/// mover's distance on ordered bins, normalised to [0, 1].
///
/// Of Tung and Schmitt's node attributes descry thus implements Hilaga's area and mu-length
/// (hilaga_attributes.hpp), volume, cord length, the two cord angles, curvature and orientation;
/// it does not implement their texture (colour) histograms, which need per-vertex colour.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "descry/amrg/hilaga_attributes.hpp"
#include "descry/amrg/node_attribute.hpp"
#include "descry/amrg/orientation_attribute.hpp"

namespace descry {

namespace detail {
inline Vector3 amrg_region_barycentre(const MrgContext& ctx, const MrgNodeView& v) {
  Vector3 c = Vector3::Zero();
  double a = 0;
  v.for_each_piece(ctx, [&](const MrgPiece& p) {
    if (p.polygon.size == 0) return;
    Vector3 pc = Vector3::Zero();
    for (int k = 0; k < p.polygon.size; ++k) pc += p.polygon.points[k];
    c += p.area * pc / p.polygon.size;
    a += p.area;
  });
  return a > 0 ? Vector3(c / a) : c;
}
inline std::size_t amrg_bin(double t, std::size_t bins) {
  if (!(t > 0)) return 0;
  return std::min(bins - 1, static_cast<std::size_t>(t * static_cast<double>(bins)));
}
}  // namespace detail

/// Volume of the region closed with its barycentre.
struct RelativeVolume {
  std::string name() const { return "volume"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    const Vector3 b = detail::amrg_region_barycentre(ctx, v);
    double vol = 0;
    v.for_each_piece(ctx, [&](const MrgPiece& p) {
      for (int k = 1; k + 1 < p.polygon.size; ++k)
        vol +=
            (p.polygon.points[0] - b).dot((p.polygon.points[k] - b).cross(p.polygon.points[k + 1] - b)) / 6.0;
    });
    return {std::abs(vol)};
  }
  double mass(std::span<const double> x) const { return x.empty() ? 0.0 : std::max(0.0, x[0]); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return scalar_similarity(x, y);
  }
};

/// Histogram of cord lengths (see the file comment).
struct CordLengthHistogram {
  std::size_t bins = 16;
  std::string name() const { return "cord-length"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    std::vector<double> h(bins, 0.0);
    const Vector3 b = detail::amrg_region_barycentre(ctx, v);
    const double scale = ctx.radius() > 0 ? ctx.radius() : 1.0;
    v.for_each_piece(ctx, [&](const MrgPiece& p) {
      for (int k = 0; k < p.polygon.size; ++k)
        h[detail::amrg_bin((p.polygon.points[k] - b).norm() / scale, bins)] += p.area / p.polygon.size;
    });
    return h;
  }
  double mass(std::span<const double> x) const { return histogram_mass(x); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return histogram_similarity(x, y);
  }
};

/// Histogram of cord angles to a principal axis of the surface (see the file comment).
struct CordAngleHistogram {
  /// 0: first principal axis (largest variance), 1: second, 2: third.
  int axis = 0;
  std::size_t bins = 16;
  std::string name() const { return "cord-angle-" + std::to_string(axis + 1); }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    if (axis < 0 || axis > 2) throw InvalidArgument("CordAngleHistogram: axis must be 0, 1 or 2");
    std::vector<double> h(bins, 0.0);
    const Vector3 b = detail::amrg_region_barycentre(ctx, v);
    const Vector3 e = ctx.principal_axes().col(axis);
    v.for_each_piece(ctx, [&](const MrgPiece& p) {
      for (int k = 0; k < p.polygon.size; ++k) {
        const Vector3 c = p.polygon.points[k] - b;
        const double n = c.norm();
        if (!(n > 0)) continue;
        const double ang = std::acos(std::clamp(std::abs(c.dot(e)) / n, 0.0, 1.0));
        h[detail::amrg_bin(ang / (0.5 * std::numbers::pi), bins)] += p.area / p.polygon.size;
      }
    });
    return h;
  }
  double mass(std::span<const double> x) const { return histogram_mass(x); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return histogram_similarity(x, y);
  }
};

/// Histogram of Koenderink's shape index (see the file comment).
struct CurvatureHistogram {
  std::size_t bins = 16;
  std::string name() const { return "curvature"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    std::vector<double> h(bins, 0.0);
    const VertexField& s = ctx.curvatures().shape_index;
    v.for_each_piece(ctx, [&](const MrgPiece& p) {
      const auto t = face(ctx.mesh(), p.face);
      const double si = (s[t[0]] + s[t[1]] + s[t[2]]) / 3.0;
      h[detail::amrg_bin(0.5 * (si + 1.0), bins)] += p.area;
    });
    return h;
  }
  double mass(std::span<const double> x) const { return histogram_mass(x); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return histogram_similarity(x, y);
  }
};

static_assert(NodeAttribute<RelativeVolume>);
static_assert(NodeAttribute<CordLengthHistogram>);
static_assert(NodeAttribute<CordAngleHistogram>);
static_assert(NodeAttribute<CurvatureHistogram>);

/// Weights of the default aMRG attribute set (dimensionless, normalised to sum 1 when matching).
/// No published values were available; these are descry's (docs/algorithms.md,
/// "Augmented Reeb graph attributes").
struct AmrgWeights {
  /// Hilaga's block (a and l together) and its split w: a gets w * hilaga, l (1 - w) * hilaga.
  double hilaga = 0.4;
  double w = 0.5;
  double volume = 0.1;
  double cord_length = 0.15;
  double cord_angle_1 = 0.1;
  double cord_angle_2 = 0.1;
  double curvature = 0.15;
  /// Tung and Schmitt's orientation histogram; 0 (the default) leaves it out of the set, so it is
  /// neither computed nor stored and the seven attributes above keep their indices.
  double orientation = 0;
};

/// Tung and Schmitt's attribute set: a, l, volume, cord length, cord angles to the first two
/// principal axes, shape-index histogram, 16 bins each, then the 128-bin orientation histogram
/// when its weight is positive. \throws InvalidArgument for a weight < 0 or not finite, w outside
/// [0, 1], or all weights 0 (every node similarity would be 0).
inline AttributeSet tung_attributes(const AmrgWeights& wt = {}) {
  if (!(wt.w >= 0 && wt.w <= 1)) throw InvalidArgument("tung_attributes: w must lie in [0, 1]");
  AttributeSet s;
  s.add(RelativeArea{}, wt.w * wt.hilaga);
  s.add(MuLength{}, (1 - wt.w) * wt.hilaga);
  s.add(RelativeVolume{}, wt.volume);
  s.add(CordLengthHistogram{}, wt.cord_length);
  s.add(CordAngleHistogram{.axis = 0}, wt.cord_angle_1);
  s.add(CordAngleHistogram{.axis = 1}, wt.cord_angle_2);
  s.add(CurvatureHistogram{}, wt.curvature);
  if (wt.orientation != 0) s.add(OrientationHistogram{}, wt.orientation);  // a negative one is refused
  double total = 0;  // add() refused negative and non-finite weights
  for (const auto& e : s.entries()) total += e.weight;
  if (!(total > 0)) throw InvalidArgument("tung_attributes: at least one attribute weight must be positive");
  return s;
}

}  // namespace descry
