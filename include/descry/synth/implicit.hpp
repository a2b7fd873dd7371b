// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Smooth implicit solids built from limb primitives: round cones (the convex hull of two
/// spheres: capsules with different end radii) and ellipsoids, combined by a polynomial smooth
/// minimum. The value is a signed distance (exact for a single round cone, approximate for
/// ellipsoids and blends): negative inside, positive outside, metres.
///
/// Primitives are given in the skeleton's zero pose and carry an attachment to joints, so the
/// same solid can be posed (`posed(surface, bone_transforms)`), which is how the unstructured
/// "3D video" frames are made and how skinning weights are derived.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry::synth {

/// Up to three joints carrying a point, with weights summing to 1 (joint -1: unused).
struct Attachment {
  std::array<int, 3> joint{-1, -1, -1};
  std::array<double, 3> weight{0.0, 0.0, 0.0};
  static Attachment rigid(int j) {
    Attachment a;
    a.joint[0] = j;
    a.weight[0] = 1.0;
    return a;
  }
  static Attachment blend(int j0, double w0, int j1, double w1, int j2 = -1, double w2 = 0.0) {
    Attachment a;
    a.joint = {j0, j1, j2};
    a.weight = {w0, w1, w2};
    return a;
  }
};

/// round_cone: convex hull of two spheres; ellipsoid; capped_cone: truncated cone with flat
/// ends whose edges are rounded by `rounding` (a skirt).
enum class PrimitiveKind { round_cone, ellipsoid, capped_cone };

/// One limb primitive.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::round_cone;
  Vector3 a = Vector3::Zero();      ///< round cone: first end centre; ellipsoid: centre (metres)
  Vector3 b = Vector3::Zero();      ///< round cone: second end centre
  double ra = 0.0, rb = 0.0;        ///< round/capped cone: end radii (metres)
  double rounding = 0.0;            ///< capped cone: edge rounding radius (metres)
  Vector3 radii = Vector3::Ones();  ///< ellipsoid semi-axes (metres)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< ellipsoid axes as columns
  Attachment at_a, at_b;  ///< joints carrying end a (ellipsoids: rigid, at_a only) and end b
  double blend = 0.02;    ///< smooth-union radius when merged into the solid (metres)
  int part = 0;           ///< free label (body part, for colouring and skinning rules)
};

/// Round cone from a (radius ra) to b (radius rb).
inline Primitive round_cone(const Vector3& a, const Vector3& b, double ra, double rb, Attachment at_a,
                            Attachment at_b, double blend, int part = 0) {
  Primitive p;
  p.kind = PrimitiveKind::round_cone;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  p.at_a = at_a;
  p.at_b = at_b;
  p.blend = blend;
  p.part = part;
  return p;
}

/// Capped (flat-ended) cone from a (radius ra) to b (radius rb), edges rounded by `rounding`.
inline Primitive capped_cone(const Vector3& a, const Vector3& b, double ra, double rb, double rounding,
                             Attachment at_a, Attachment at_b, double blend, int part = 0) {
  Primitive p = round_cone(a, b, ra, rb, at_a, at_b, blend, part);
  p.kind = PrimitiveKind::capped_cone;
  p.rounding = rounding;
  return p;
}

/// Ellipsoid with semi-axes `radii` along the columns of `axes` (orthonormal), rigidly carried by `at`.
inline Primitive ellipsoid(const Vector3& c, const Vector3& radii, Attachment at, double blend, int part = 0,
                           const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  Primitive p;
  p.kind = PrimitiveKind::ellipsoid;
  p.a = p.b = c;
  p.radii = radii;
  p.axes = axes;
  p.at_a = p.at_b = at;
  p.blend = blend;
  p.part = part;
  return p;
}

/// Signed distance to a round cone: exact (the solid is the convex hull of two spheres).
inline double round_cone_distance(const Vector3& p, const Vector3& a, const Vector3& b, double ra,
                                  double rb) {
  const Vector3 ba = b - a;
  const double L = ba.norm();
  if (L <= std::abs(ra - rb)) {  // one sphere contains the other
    return ra >= rb ? (p - a).norm() - ra : (p - b).norm() - rb;
  }
  const Vector3 u = ba / L;
  const Vector3 pa = p - a;
  const double y = pa.dot(u);
  const double x = (pa - y * u).norm();
  const double s = (ra - rb) / L, c = std::sqrt(std::max(0.0, 1.0 - s * s));
  const double t = -x * s + y * c;  // coordinate along the tangent side line
  if (t < 0.0) return std::sqrt(x * x + y * y) - ra;
  if (t > L * c) return std::sqrt(x * x + (y - L) * (y - L)) - rb;
  return x * c + y * s - ra;
}

/// Signed distance to a capped cone (exact for rounding 0): the 2D distance to the trapezoid
/// (radial x, axial y) shrunk by the rounding radius, minus that radius.
inline double capped_cone_distance(const Vector3& p, const Vector3& a, const Vector3& b, double ra, double rb,
                                   double rounding) {
  const Vector3 ba = b - a;
  const double L0 = ba.norm();
  const Vector3 u = L0 > 0 ? Vector3(ba / L0) : Vector3::UnitZ();
  const double r = std::clamp(rounding, 0.0, 0.49 * std::min({ra, rb, L0}));
  const Vector3 pa = p - a;
  const double y = pa.dot(u) - r, x = (pa - pa.dot(u) * u).norm();
  const double L = L0 - 2 * r, r0 = ra - r, r1 = rb - r;
  auto seg = [&](double x0, double y0, double x1, double y1) {
    const double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((x - x0) * dx + (y - y0) * dy) / l2, 0.0, 1.0) : 0.0;
    const double ex = x - x0 - t * dx, ey = y - y0 - t * dy;
    return std::sqrt(ex * ex + ey * ey);
  };
  const double d = std::min({seg(0, 0, r0, 0), seg(r0, 0, r1, L), seg(r1, L, 0, L)});
  const bool in = y >= 0 && y <= L && x <= r0 + (r1 - r0) * (L > 0 ? y / L : 0.0);
  return (in ? -d : d) - r;
}

/// Approximate signed distance to an ellipsoid (the first-order k0*(k0-1)/k1 bound of
/// I. Quilez): exact on the surface, smooth, and never more than the true distance far away.
inline double ellipsoid_distance(const Vector3& p, const Vector3& c, const Vector3& radii,
                                 const Eigen::Matrix3d& axes) {
  const Vector3 q = axes.transpose() * (p - c);
  const Vector3 q1 = q.cwiseQuotient(radii);
  const Vector3 q2 = q1.cwiseQuotient(radii);
  const double k0 = q1.norm(), k1 = q2.norm();
  if (k1 < 1e-12) return -radii.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

inline double primitive_distance(const Primitive& pr, const Vector3& p) {
  switch (pr.kind) {
    case PrimitiveKind::round_cone:
      return round_cone_distance(p, pr.a, pr.b, pr.ra, pr.rb);
    case PrimitiveKind::capped_cone:
      return capped_cone_distance(p, pr.a, pr.b, pr.ra, pr.rb, pr.rounding);
    case PrimitiveKind::ellipsoid:
      break;
  }
  return ellipsoid_distance(p, pr.a, pr.radii, pr.axes);
}

/// Polynomial smooth minimum with blend radius k (equal to min when |a-b| >= k).
inline double smooth_min(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

/// Axis-aligned box.
struct Box3 {
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 hi = Vector3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vector3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Box3& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
  /// Distance from p to the box (0 inside).
  double distance(const Vector3& p) const { return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm(); }
};

inline Box3 primitive_bounds(const Primitive& pr) {
  Box3 b;
  if (pr.kind != PrimitiveKind::ellipsoid) {
    b.extend(pr.a - Vector3::Constant(pr.ra));
    b.extend(pr.a + Vector3::Constant(pr.ra));
    b.extend(pr.b - Vector3::Constant(pr.rb));
    b.extend(pr.b + Vector3::Constant(pr.rb));
  } else {
    Vector3 e;
    for (int k = 0; k < 3; ++k) e[k] = (pr.axes.row(k).transpose().cwiseProduct(pr.radii)).norm();
    b.extend(pr.a - e);
    b.extend(pr.a + e);
  }
  return b;
}

/// A solid: the smooth union of its primitives, folded in order.
struct ImplicitSurface {
  std::vector<Primitive> primitives;

  /// Signed distance-like value at p (negative inside), metres.
  double value(const Vector3& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Primitive& pr : primitives) {
      const double di = primitive_distance(pr, p);
      d = std::isinf(d) ? di : smooth_min(d, di, pr.blend);
    }
    return d;
  }
  /// Central-difference gradient (step h, metres).
  Vector3 gradient(const Vector3& p, double h = 1e-4) const {
    Vector3 g;
    for (int k = 0; k < 3; ++k) {
      Vector3 e = Vector3::Zero();
      e[k] = h;
      g[k] = (value(p + e) - value(p - e)) / (2 * h);
    }
    return g;
  }
  /// Bounding box of the solid.
  Box3 bounds() const {
    Box3 b;
    for (const Primitive& pr : primitives) b.extend(primitive_bounds(pr));
    return b;
  }
};

/// Position of an attached point under bone transforms M (one per joint, zero pose -> posed).
template <class Transforms>
Vector3 attached_point(const Vector3& x, const Attachment& at, const Transforms& M) {
  Vector3 out = Vector3::Zero();
  double wsum = 0;
  for (int k = 0; k < 3; ++k)
    if (at.joint[k] >= 0) {
      out += at.weight[k] * (M[at.joint[k]] * x);
      wsum += at.weight[k];
    }
  return wsum > 0 ? Vector3(out / wsum) : x;
}

/// The solid in a pose: every primitive moved by its attachments (round cone ends separately,
/// ellipsoids rigidly by their first joint). `M[j]` maps zero-pose points carried by joint j.
template <class Transforms>
ImplicitSurface posed(const ImplicitSurface& s, const Transforms& M) {
  ImplicitSurface out = s;
  for (Primitive& pr : out.primitives) {
    if (pr.kind != PrimitiveKind::ellipsoid) {
      pr.a = attached_point(pr.a, pr.at_a, M);
      pr.b = attached_point(pr.b, pr.at_b, M);
    } else if (pr.at_a.joint[0] >= 0) {
      const auto& T = M[pr.at_a.joint[0]];
      pr.a = T * pr.a;
      pr.b = pr.a;
      pr.axes = T.linear() * pr.axes;
    }
  }
  return out;
}

}  // namespace descry::synth
