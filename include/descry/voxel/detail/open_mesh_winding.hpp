// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Generalised winding number of an open mesh along grid columns, for voxelize's winding path
/// (implementation detail; see voxelize.hpp for the method).
///
/// With S the mesh and D the cone caps closing its boundary loops, J (signed crossings of S + D
/// below a point) and w_D (solid angle of D over 4 pi) give w_S = J - w_D exactly. Along a column,
/// psi = w_S - J_S (J_S: crossings of S alone) is continuous: the jumps of w_S at S are those of
/// J_S, and w_D's jumps at D are cancelled by J_D. Its derivative is that of w_S, whose gradient is
/// the Biot-Savart field of the boundary curve dS (the solid angle is the magnetic scalar potential
/// of a current loop): |grad w_S(p)| <= (1/4 pi) sum_e m_e int_e |dy| / |y - p|^2, a bound that
/// needs only the boundary edges and stays small near the caps (a flat hole of radius R: 1/(2R)).
/// ColumnWinding evaluates w_S exactly at a few voxel centres of a column ("anchors") and fills
/// every centre whose value, propagated from the anchors with that bound, cannot reach +-1/2.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "descry/core/types.hpp"

namespace descry::detail {

/// One cap triangle (apex, b, c) of the cone closing a boundary loop, in cell units, weight = the
/// multiplicity of its boundary edge.
struct WindingCap {
  Vector3 a, b, c;
  Index weight;
};

/// Signed solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983):
/// positive when the origin lies on the inner side of a counter-clockwise face.
inline double solid_angle(const Vector3& a, const Vector3& b, const Vector3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

/// Squared distance between the vertical segment {(x, y, z) : za <= z <= zb} and segment [u, v].
/// d^2(s) = |q_xy(s) - (x, y)|^2 + gap(q_z(s))^2 is convex in s, a quadratic on each of the (at
/// most three) pieces where q(s) lies below, beside or above the segment: the minimum is at the
/// clamped stationary point of one piece. The distance is recomputed at that point, so rounding
/// can only overestimate it by a relative ~1e-8 (callers shrink it).
inline double segment_column_distance2(const Vector3& u, const Vector3& v, double x, double y, double za,
                                       double zb) {
  const double wx = u.x() - x, wy = u.y() - y, dx = v.x() - u.x(), dy = v.y() - u.y(), dz = v.z() - u.z();
  auto at = [&](double s) {
    const double qx = wx + s * dx, qy = wy + s * dy, qz = u.z() + s * dz;
    const double g = std::max({0.0, za - qz, qz - zb});
    return qx * qx + qy * qy + g * g;
  };
  const double ah = dx * dx + dy * dy, bh = wx * dx + wy * dy;
  // Minimum of alpha s^2 + 2 beta s (+ const) on [lo, hi], evaluated exactly there.
  auto piece = [&](double lo, double hi, double alpha, double beta) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, 1.0);
    if (!(lo <= hi)) return std::numeric_limits<double>::infinity();
    const double s = alpha > 0.0 ? std::clamp(-beta / alpha, lo, hi) : (beta > 0.0 ? lo : hi);
    return at(s);
  };
  if (std::abs(dz) <= 1e-300) return piece(0.0, 1.0, ah, bh);
  const double c0 = za - u.z(), c1 = u.z() - zb;  // gap below: c0 - s dz; above: c1 + s dz
  const double s1 = c0 / dz, s2 = -c1 / dz;       // q_z = za, q_z = zb
  const double lo = std::min(s1, s2), hi = std::max(s1, s2);
  const double a2 = ah + dz * dz;
  const double below = bh - c0 * dz, above = bh + c1 * dz;
  const double left = dz > 0.0 ? below : above, right = dz > 0.0 ? above : below;
  return std::min({piece(-1.0, lo, a2, left), piece(lo, hi, ah, bh), piece(hi, 2.0, a2, right)});
}

/// Squared distance from p to segment [u, v].
inline double point_segment_distance2(const Vector3& p, const Vector3& u, const Vector3& v) {
  const Vector3 d = v - u, w = p - u;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp(w.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (w - t * d).squaredNorm();
}

/// Squared distance from p to triangle (a, b, c): the nearest point of the plane when it lies
/// inside (barycentric test), else the nearest point of the three edges.
inline double point_triangle_distance2(const Vector3& p, const Vector3& a, const Vector3& b,
                                       const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, n = ab.cross(ac);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const Vector3 ap = p - a;
    const double s = ap.cross(ac).dot(n) / nn, t = ab.cross(ap).dot(n) / nn;
    if (s >= 0.0 && t >= 0.0 && s + t <= 1.0) {
      const double h = ap.dot(n);
      return h * h / nn;
    }
  }
  return std::min(
      {point_segment_distance2(p, a, b), point_segment_distance2(p, b, c), point_segment_distance2(p, c, a)});
}

namespace winding_kernels {

// The solid-angle and Biot-Savart kernels of CapWinding are written once, over a "lane" type:
// Lanes2 (two doubles per SSE2 register) for the vector loops and Lane1 for their tails, so both
// compute the same expressions in the same order. Lane types need load/splat/store, + - * /,
// sqrt, min (with minpd's semantics: a < b ? a : b) and abs.
struct Lane1 {
  double v;
  static constexpr std::size_t width = 1;
  static Lane1 load(const double* p) { return {*p}; }
  static Lane1 splat(double x) { return {x}; }
  void store(double* p) const { *p = v; }
  friend Lane1 operator+(Lane1 a, Lane1 b) { return {a.v + b.v}; }
  friend Lane1 operator-(Lane1 a, Lane1 b) { return {a.v - b.v}; }
  friend Lane1 operator*(Lane1 a, Lane1 b) { return {a.v * b.v}; }
  friend Lane1 operator/(Lane1 a, Lane1 b) { return {a.v / b.v}; }
  // A sum of squares: no errno path (std::sqrt's keeps loops from vectorising).
#if defined(__GNUC__)
  friend Lane1 sqrt(Lane1 a) { return {__builtin_sqrt(a.v)}; }
#else
  friend Lane1 sqrt(Lane1 a) { return {std::sqrt(a.v)}; }
#endif
  friend Lane1 min(Lane1 a, Lane1 b) { return a.v < b.v ? a : b; }
  friend Lane1 abs(Lane1 a) { return {std::abs(a.v)}; }
};

#if defined(__SSE2__)
struct Lanes2 {
  __m128d v;
  static constexpr std::size_t width = 2;
  static Lanes2 load(const double* p) { return {_mm_loadu_pd(p)}; }
  static Lanes2 splat(double x) { return {_mm_set1_pd(x)}; }
  void store(double* p) const { _mm_storeu_pd(p, v); }
  double sum() const {
    double t[2];
    _mm_storeu_pd(t, v);
    return t[0] + t[1];
  }
  double lowest() const {
    double t[2];
    _mm_storeu_pd(t, v);
    return std::min(t[0], t[1]);
  }
  friend Lanes2 operator+(Lanes2 a, Lanes2 b) { return {_mm_add_pd(a.v, b.v)}; }
  friend Lanes2 operator-(Lanes2 a, Lanes2 b) { return {_mm_sub_pd(a.v, b.v)}; }
  friend Lanes2 operator*(Lanes2 a, Lanes2 b) { return {_mm_mul_pd(a.v, b.v)}; }
  friend Lanes2 operator/(Lanes2 a, Lanes2 b) { return {_mm_div_pd(a.v, b.v)}; }
  friend Lanes2 sqrt(Lanes2 a) { return {_mm_sqrt_pd(a.v)}; }
  friend Lanes2 min(Lanes2 a, Lanes2 b) { return {_mm_min_pd(a.v, b.v)}; }
  friend Lanes2 abs(Lanes2 a) {
    return {_mm_and_pd(a.v, _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL)))};
  }
};
#endif

template <class T>
struct Vec3 {
  T x, y, z;
  static Vec3 load(const double* xs, const double* ys, const double* zs, std::size_t i) {
    return {T::load(xs + i), T::load(ys + i), T::load(zs + i)};
  }
  static Vec3 splat(const Vector3& p) { return {T::splat(p.x()), T::splat(p.y()), T::splat(p.z())}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(const Vec3& a, T s) { return {a.x * s, a.y * s, a.z * s}; }
};
template <class T>
[[gnu::always_inline]] inline T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[gnu::always_inline]] inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// The solid angle of the cap triangle (apex, b, c) seen from p is 2 atan2(nm, dn) (Van Oosterom
/// & Strackee, as solid_angle()), with A = apex - p, B = b - p, C = c - p; k = B x C, lb, lc and
/// bc = B . C also serve the Biot-Savart term of the triangle's boundary edge c -> b.
template <class T>
struct CapAngle {
  T lb, lc, lbc, bc, nm, dn;
  Vec3<T> k;
};
template <class T>
[[gnu::always_inline]] inline CapAngle<T> cap_angle(const Vec3<T>& A, T la, const Vec3<T>& B,
                                                    const Vec3<T>& C) {
  CapAngle<T> t;
  t.lb = sqrt(dot(B, B));
  t.lc = sqrt(dot(C, C));
  t.lbc = t.lb * t.lc;
  t.k = cross(B, C);
  t.bc = dot(B, C);
  t.nm = dot(A, t.k);
  t.dn = (la * t.lbc + dot(A, B) * t.lc) + (dot(A, C) * t.lb + t.bc * la);
  return t;
}

/// Running sum of the Biot-Savart terms m (b x a) (|a| + |b|) / (|a| |b| (|a| |b| + a . b)) of
/// boundary edges a -> b seen from p (a, b relative to p), a measure of its rounding error (|t|_1
/// times the conditioning |a| |b| / den of the denominator) and the smallest margin to a
/// degenerate term (den within 1e-12 |a| |b| of 0, or p within 1e-6 cells of an end point).
template <class T>
struct EdgeFieldSum {
  Vec3<T> g{T::splat(0.0), T::splat(0.0), T::splat(0.0)};
  T mag = T::splat(0.0), worst = T::splat(std::numeric_limits<double>::infinity());

  /// k = b x a, lab = |a| |b|, ab = a . b, m_len = m (|a| + |b|), min_len = min(|a|, |b|).
  [[gnu::always_inline]] void add(const Vec3<T>& k, T lab, T ab, T m_len, T min_len) {
    const T den = lab + ab;
    const T r = T::splat(1.0) / (lab * den);  // one division for the term and its conditioning
    const Vec3<T> t = k * (m_len * r);
    g = {g.x + t.x, g.y + t.y, g.z + t.z};
    mag = mag + (abs(t.x) + abs(t.y) + abs(t.z)) * (T::splat(1.0) + lab * lab * r);
    worst = min(worst, min(den - T::splat(1e-12) * lab, min_len - T::splat(1e-6)));
  }
};

/// The lanes of s folded into one scalar sum, to go on with the tail.
inline EdgeFieldSum<Lane1> fold(const EdgeFieldSum<Lane1>& s) { return s; }
#if defined(__SSE2__)
inline EdgeFieldSum<Lane1> fold(const EdgeFieldSum<Lanes2>& s) {
  EdgeFieldSum<Lane1> r;
  r.g = {{s.g.x.sum()}, {s.g.y.sum()}, {s.g.z.sum()}};
  r.mag = {s.mag.sum()};
  r.worst = {s.worst.lowest()};
  return r;
}
#endif

}  // namespace winding_kernels

/// The caps of an open mesh and its boundary edges, with the evaluations the column solver needs.
class CapWinding {
 public:
  /// \param caps cap triangles grouped by boundary component (offset: CSR over components)
  /// \param apex, radius, area per component: cone apex, max distance of a cap point from it,
  ///        sum of |weight| * triangle area (all in cell units)
  /// \param edges boundary edges (from, to) of the mesh in cell units with |multiplicity|
  CapWinding(std::vector<WindingCap> caps, std::vector<std::size_t> offset, std::vector<Vector3> apex,
             std::vector<double> radius, std::vector<double> area,
             const std::vector<std::pair<Vector3, Vector3>>& edges, const std::vector<Index>& multiplicity)
      : caps_(std::move(caps)),
        offset_(std::move(offset)),
        apex_(std::move(apex)),
        radius_(std::move(radius)),
        area_(std::move(area)) {
    vector_area_.assign(apex_.size(), Vector3::Zero());
    for (std::size_t q = 0; q < apex_.size(); ++q)
      for (std::size_t t = offset_[q]; t < offset_[q + 1]; ++t) {
        const WindingCap& c = caps_[t];
        vector_area_[q] += 0.5 * double(c.weight) * (c.b - c.a).cross(c.c - c.a);
      }
    for (const Vector3& a : vector_area_) vector_norm_.push_back(a.norm());
    for (double a : area_) total_area_ += a;
    if (!(total_area_ > 0.0)) total_area_ = 1.0;
    // Coordinates of the triangles' other two corners as a structure of arrays for the
    // vectorised evaluation, which takes the apex from apex_ (checked here: every cap triangle of
    // component q starts at apex_[q], as voxelize builds them; else the plain sum is used).
    for (std::size_t q = 0; q < apex_.size(); ++q)
      for (std::size_t t = offset_[q]; t < offset_[q + 1]; ++t)
        apex_shared_ = apex_shared_ && caps_[t].a == apex_[q];
    for (const WindingCap& c : caps_) {
      soa_bx_.push_back(c.b.x());
      soa_by_.push_back(c.b.y());
      soa_bz_.push_back(c.b.z());
      soa_cx_.push_back(c.c.x());
      soa_cy_.push_back(c.c.y());
      soa_cz_.push_back(c.c.z());
      soa_weight_.push_back(c.weight);
      // Unit normal and offset of the triangle's plane (a lower bound of the distance to it).
      const Vector3 n = (c.b - c.a).cross(c.c - c.a);
      const double nn = n.norm();
      const Vector3 u = nn > 0.0 ? Vector3(n / nn) : Vector3::Zero();
      plane_.push_back({u.x(), u.y(), u.z(), nn > 0.0 ? u.dot(c.a) : 0.0});
    }
    // Triangle t closes boundary edge t (c -> b, same multiplicity): the fused evaluation relies on it.
    edges_match_ = edges.size() == caps_.size();
    for (std::size_t t = 0; edges_match_ && t < caps_.size(); ++t)
      edges_match_ =
          caps_[t].c == edges[t].first && caps_[t].b == edges[t].second && caps_[t].weight == multiplicity[t];
    build_edge_tree(edges, multiplicity);
  }

  /// w_D at p with an error bar: components whose bound exceeds `threshold` exactly, the others
  /// as 0 +- their bound.
  struct Estimate {
    double value, error;
  };

  std::size_t num_components() const { return apex_.size(); }

  /// w_D of component q at p (cap triangles summed in order).
  double component_winding(std::size_t q, const Vector3& p) const {
    double w = 0.0;
    for (std::size_t t = offset_[q]; t < offset_[q + 1]; ++t) {
      const WindingCap& c = caps_[t];
      w += c.weight * solid_angle(c.a - p, c.b - p, c.c - p);
    }
    return w / (4.0 * std::numbers::pi);
  }

  /// component_winding with few arctangents: sum_t atan2(n_t, d_t) is the argument of the product
  /// of the d_t + i n_t as long as the partial sums stay in (-pi, pi). A factor with d > 0 adds an
  /// angle in (-pi/2, pi/2), so factors are multiplied while the running product has a positive
  /// real part, and taken out by one arctangent when it has not; a triangle with d <= 0 (a large
  /// solid angle, close to p) takes its own. Equal to component_winding up to rounding (relative
  /// 1e-15 per factor). Numerators and denominators are computed first, two triangles per SSE2
  /// step; four independent products (triangle index mod 4) shorten the multiplication chain and
  /// are joined in pairs at the end.
  double component_winding_grouped(std::size_t q, const Vector3& p) const {
    if (!apex_shared_) return component_winding(q, p);
    return sum_angles(fill_angles(q, p, 0)) / (4.0 * std::numbers::pi);
  }

  /// Numerators and denominators of component q's triangles at p (and their weights) into the
  /// scratch at [off, off + n); returns n. Requires apex_shared_.
  std::size_t fill_angles(std::size_t q, const Vector3& p, std::size_t off) const {
    const std::size_t n = copy_cap_weights(q, off);
    all_cap_terms<false>(q, p, off, nullptr);
    return n;
  }

  /// Both component_winding_grouped(q, p) and the exact gradient of w_D of component q at p (as
  /// gradient's exact branch), in one pass over its triangles: triangle (apex, b, c) closes the
  /// boundary edge c -> b, so the distances from p to b and c serve both. Writes the angles'
  /// numerators and denominators into the scratch at `off` (as fill_angles), adds the gradient to
  /// g and its rounding bound to `rounding`; false (no gradient added) within 1e-6 cells of an
  /// edge or when the caps are not laid out so (then the caller takes the two separately).
  bool component_winding_and_gradient(std::size_t q, const Vector3& p, std::size_t off, Vector3& g,
                                      double& rounding) const {
    if (!apex_shared_ || !edges_match_) return false;
    copy_cap_weights(q, off);
    winding_kernels::EdgeFieldSum<winding_kernels::Lane1> field;
    all_cap_terms<true>(q, p, off, &field);
    return add_field(field, g, rounding);
  }

  /// estimate(p, vtol) and gradient(p, gtol) together (the same tolerances: vtol per component,
  /// gtol in total): a component is approximated (as there) when
  /// both approximations are within their tolerances, else summed exactly for both in one pass.
  /// Returns false when the gradient is undefined (p within 1e-6 cells of an edge).
  bool estimate_with_gradient(const Vector3& p, double vtol, double gtol, Estimate& e, Vector3& g,
                              double& gerror) const {
    e = {0.0, 0.0};
    g = Vector3::Zero();
    double gerr = 0.0, rounding = 0.0;
    std::size_t off = 0;
    for (std::size_t q = 0; q < num_components(); ++q) {
      const Vector3 d = apex_[q] - p;
      const double dist = d.norm(), gap = dist - radius_[q];
      // The gradient's test first, without a division: 6 A R / (4 pi g^4) (1 + 1e-9) <= gtol A / A_total.
      const double g2 = gap * gap;
      if (gap > 0.0 &&
          6.0 * radius_[q] * total_area_ * (1.0 + 1e-9) <= gtol * 4.0 * std::numbers::pi * g2 * g2) {
        const double b = area_[q] / (4.0 * std::numbers::pi * g2);
        const double dipole_error = area_[q] * radius_[q] / (2.0 * std::numbers::pi * g2 * gap);
        const double ge = 6.0 * area_[q] * radius_[q] / (4.0 * std::numbers::pi * g2 * g2) * (1.0 + 1e-9);
        if (std::min(b, dipole_error) <= vtol) {
          const double r2 = dist * dist, r3 = r2 * dist;
          if (dipole_error < b) {
            e.value += vector_area_[q].dot(d) / (4.0 * std::numbers::pi * r3);
            e.error += dipole_error * (1.0 + 1e-9);
          } else {
            e.error += b;
          }
          g += (-vector_area_[q] / r3 + (3.0 * vector_area_[q].dot(d) / (r3 * r2)) * d) /
               (4.0 * std::numbers::pi);
          gerr += ge;
          continue;
        }
      }
      // All exact components' angles are summed by one sum_angles at the end.
      if (!component_winding_and_gradient(q, p, off, g, rounding)) {
        if (apex_shared_)
          off += fill_angles(q, p, off);
        else
          e.value += component_winding(q, p);
        if (!edge_field(offset_[q], offset_[q + 1], p, g, rounding)) return false;
      } else {
        off += offset_[q + 1] - offset_[q];
      }
      e.error += 1e-12 * double(offset_[q + 1] - offset_[q]);
    }
    e.value += sum_angles(off) / (4.0 * std::numbers::pi);
    gerror = gerr + rounding + 1e-300;
    return true;
  }

  /// Bound |w_D of component q| <= A_q / (4 pi (|p - apex| - R)^2) (solid angle <= area / d^2).
  double component_bound(std::size_t q, const Vector3& p) const {
    const double gap = (p - apex_[q]).norm() - radius_[q];
    return gap > 0.0 ? area_[q] / (4.0 * std::numbers::pi * gap * gap)
                     : std::numeric_limits<double>::infinity();
  }

  /// The reference classification of voxel centre p with crossing count J: |J - w_D| > 1/2, the
  /// caps whose bound exceeds 0.02 summed exactly, the others only if their bounds leave the
  /// label open. This is the per-voxel evaluation of earlier versions (bit for bit); the column
  /// solver falls back to it wherever its own margin is too thin.
  bool reference_label(const Vector3& p, Index J) const {
    double wd = 0.0, rest = 0.0;
    const std::size_t n = num_components();
    for (std::size_t q = 0; q < n; ++q) {
      const double b = component_bound(q, p);
      if (b > 0.02)
        wd += component_winding(q, p);
      else
        rest += b;
    }
    const double margin = std::abs(double(J) - wd) - 0.5;
    if (std::abs(margin) <= rest)
      for (std::size_t q = 0; q < n; ++q)
        if (!(component_bound(q, p) > 0.02)) wd += component_winding(q, p);
    return std::abs(double(J) - wd) > 0.5;
  }

  /// A component is summed exactly unless its ball is well away from p, then taken as its dipole
  /// term a_q . (c_q - p) / (4 pi |c_q - p|^3) (a_q its vector area, c_q the apex) with the error
  /// A_q R_q / (2 pi g^3), g = |p - c_q| - R_q (first-order Taylor remainder of the kernel
  /// (y - p) / |y - p|^3, whose Jacobian has norm <= 2 / g^3 over the cap), or as 0 +- its bound
  /// A_q / (4 pi g^2) when that is smaller; approximations only while their error is < tolerance.
  Estimate estimate(const Vector3& p, double tolerance) const {
    Estimate e{0.0, 0.0};
    std::size_t off = 0;
    for (std::size_t q = 0; q < num_components(); ++q) {
      const Vector3 d = apex_[q] - p;
      const double dist = d.norm(), gap = dist - radius_[q];
      if (gap > 0.0) {
        const double b = area_[q] / (4.0 * std::numbers::pi * gap * gap);
        const double dipole_error = area_[q] * radius_[q] / (2.0 * std::numbers::pi * gap * gap * gap);
        if (std::min(b, dipole_error) <= tolerance) {
          if (dipole_error < b) {
            e.value += vector_area_[q].dot(d) / (4.0 * std::numbers::pi * dist * dist * dist);
            e.error += dipole_error * (1.0 + 1e-9);
          } else {
            e.error += b;
          }
          continue;
        }
      }
      // Exact components: their angles are summed together by one sum_angles at the end.
      if (apex_shared_)
        off += fill_angles(q, p, off);
      else
        e.value += component_winding(q, p);
      e.error += 1e-12 * double(offset_[q + 1] - offset_[q]);
    }
    e.value += sum_angles(off) / (4.0 * std::numbers::pi);
    return e;
  }

  /// Upper bound of |w_D| on the vertical segment (x, y, za..zb): per component the smaller of
  /// A / (4 pi g^2) and |a| / (4 pi d^2) + A R / (2 pi g^3) (d, g the distances of the segment from
  /// the apex and from the cap's ball); infinite when the segment meets a cap's ball.
  double value_bound(double x, double y, double za, double zb) const {
    return value_bound_at([&](const Vector3& c) {
      const double dz = std::max({0.0, za - c.z(), c.z() - zb});
      const double ex = c.x() - x, ey = c.y() - y;
      return std::sqrt(ex * ex + ey * ey + dz * dz);
    });
  }

  /// Upper bound of |w_D| on the ball (c, rho): value_bound with the distances of the ball.
  double value_bound_ball(const Vector3& c, double rho) const {
    return value_bound_at([&](const Vector3& apex) { return (apex - c).norm() - rho; });
  }

  /// True unless the ball (c, rho) is certainly disjoint from every cap triangle (w_D is smooth
  /// there): a component is skipped when its ball is out of reach, its triangles when their
  /// distance to c exceeds rho (with a relative safety margin of 1e-9).
  bool ball_meets_caps(const Vector3& c, double rho) const {
    const double reach = rho * (1.0 + 1e-9) + 1e-9;
    for (std::size_t q = 0; q < num_components(); ++q) {
      if ((apex_[q] - c).norm() > radius_[q] * (1.0 + 1e-9) + reach) continue;
      for (std::size_t t = offset_[q]; t < offset_[q + 1]; ++t) {
        // The plane's distance (rounding ~1e-15 relative, far inside the margin) rules out most.
        const auto& pl = plane_[t];
        if (std::abs(pl[0] * c.x() + pl[1] * c.y() + pl[2] * c.z() - pl[3]) > reach * (1.0 + 1e-6) + 1e-9 &&
            (pl[0] != 0.0 || pl[1] != 0.0 || pl[2] != 0.0))
          continue;
        const WindingCap& cp = caps_[t];
        if (point_triangle_distance2(c, cp.a, cp.b, cp.c) <= reach * reach) return true;
      }
    }
    return false;
  }

  /// Gradient of w_D at p (cell units) with an error bar: grad w_D is the Biot-Savart field of
  /// the boundary edges, per edge (from u to v, a = u - p, b = v - p) m (b x a) (|a| + |b|) /
  /// (|a| |b| (|a| |b| + a . b)) / (4 pi) (the closed form of int dl x r / |r|^3, written without
  /// the cancellation of the textbook form). A component whose ball is far from p is taken as its
  /// dipole field, grad (a . d / |d|^3) / (4 pi) with d = c - p (a its vector area, c the apex),
  /// when the first-order remainder 6 A R / (4 pi g^4) (the kernel's second derivative has norm
  /// <= 6 / r^4 over the cap; g the gap to its ball) is at most tolerance * A / (sum of A); the
  /// others are summed exactly (error bar: their rounding). Sets `error` to the sum of both;
  /// infinite within 1e-6 cells of an edge.
  Vector3 gradient(const Vector3& p, double tolerance, double& error) const {
    Vector3 g = Vector3::Zero();
    double err = 0.0, rounding = 0.0;
    for (std::size_t q = 0; q < num_components(); ++q) {
      const Vector3 d = apex_[q] - p;
      const double dist = d.norm(), gap = dist - radius_[q];
      if (gap > 0.0) {
        const double g2 = gap * gap;
        const double e = 6.0 * area_[q] * radius_[q] / (4.0 * std::numbers::pi * g2 * g2) * (1.0 + 1e-9);
        if (e <= tolerance * area_[q] / total_area_) {
          const double r2 = dist * dist, r3 = r2 * dist;
          g += (-vector_area_[q] / r3 + (3.0 * vector_area_[q].dot(d) / (r3 * r2)) * d) /
               (4.0 * std::numbers::pi);
          err += e;
          continue;
        }
      }
      if (!edge_field(offset_[q], offset_[q + 1], p, g, rounding)) {
        error = std::numeric_limits<double>::infinity();
        return Vector3::Zero();
      }
    }
    error = err + rounding + 1e-300;
    return g;
  }

  /// Upper bound of the norm of the Hessian of w_D (equivalently of w_S) on the ball (c, rho), by
  /// the tree of derivative_bounds (its second-derivative terms, which bound every directional
  /// second derivative). Infinite when the ball comes within 1e-5 cells of the boundary.
  double hessian_bound_ball(const Vector3& c, double rho) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (nodes_.empty()) return 0.0;
    double h = 0.0;
    std::size_t stack[64];
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const EdgeNode& n = nodes_[stack[--top]];
      const double dc = (n.centre - c).norm() - rho;
      const double gap = dc - n.radius;
      if (gap >= 1.5 * n.radius && gap > 0.0) {
        const double g3 = gap * gap * gap;
        if (n.closed) {
          const double gc = dc - n.cover;
          h += gc > 0.0 ? std::min(2.0 * n.length / g3, 6.0 * n.lr / (gc * gc * gc * gc))
                        : 2.0 * n.length / g3;
        } else {
          h += 2.0 * n.length / g3;
        }
        continue;
      }
      if (n.right == 0) {
        for (std::size_t e = n.begin; e < n.end; ++e) {
          const Edge& ed = edges_[e];
          const double d = std::sqrt(point_segment_distance2(c, ed.u, ed.v)) * (1.0 - 1e-9) - rho - 1e-9;
          if (!(d > 1e-5)) return inf;
          h += 2.0 * ed.weight * std::min(ed.length / (d * d * d), 2.0 / (d * d));
        }
        continue;
      }
      stack[top++] = n.right;
      stack[top++] = n.left;
    }
    return h / (4.0 * std::numbers::pi) * (1.0 + 1e-9);
  }

  /// Upper bound of |d w_S / dz| on the vertical segment (x, y, za..zb) (cell units): the
  /// Biot-Savart bound over the boundary edges, per edge min(len / d^2, pi / d) / (4 pi) with d its
  /// distance to the segment, per well-separated cluster of total length L at gap g from its ball
  /// (radius r) L / (4 pi g^2), and L min(1 / g^2, 2 r / g^3) / (4 pi) for a cluster of whole
  /// boundary loops (a closed cycle: the integral of dl times the kernel at the centre vanishes).
  /// Infinite when the segment passes within 1e-5 cells of the boundary.
  double gradient_bound(double x, double y, double za, double zb) const {
    return derivative_bounds(x, y, za, zb).first;
  }

  /// (G, H): the gradient bound above and an upper bound of |d^2 w_S / dz^2| on the segment, by the
  /// same tree: the kernel's derivative has norm <= 2 / r^3 (the second derivative of 1 / r), so
  /// per edge 2 min(len / d^3, 2 / d^2) / (4 pi), per cluster 2 L / (4 pi g^3), and for whole loops
  /// also 6 L r / (4 pi g^4) (the third derivative of 1 / r has norm <= 3! / r^4).
  std::pair<double, double> derivative_bounds(double x, double y, double za, double zb) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (nodes_.empty()) return {0.0, 0.0};
    double g = 0.0, h = 0.0;
    std::size_t stack[64];
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const EdgeNode& n = nodes_[stack[--top]];
      const double dzc = std::max({0.0, za - n.centre.z(), n.centre.z() - zb});
      const double ex = n.centre.x() - x, ey = n.centre.y() - y;
      const double dc = std::sqrt(ex * ex + ey * ey + dzc * dzc);
      const double gap = dc - n.radius;
      if (gap >= 1.5 * n.radius && gap > 0.0) {
        const double g2 = gap * gap, g3 = g2 * gap;
        if (n.closed) {
          // Each loop's own radius, not the cluster's: sum over loops of L_i 2 r_i / g_i^3 with
          // every loop's ball inside the ball of radius `cover` (g_i >= dc - cover).
          const double gc = dc - n.cover;
          const double gc3 = gc > 0.0 ? gc * gc * gc : 0.0;
          g += gc > 0.0 ? std::min(n.length / g2, 2.0 * n.lr / gc3) : n.length / g2;
          h += gc > 0.0 ? std::min(2.0 * n.length / g3, 6.0 * n.lr / (gc3 * gc)) : 2.0 * n.length / g3;
        } else {
          g += n.length / g2;
          h += 2.0 * n.length / g3;
        }
        continue;
      }
      if (n.right == 0) {
        for (std::size_t e = n.begin; e < n.end; ++e) {
          const Edge& ed = edges_[e];
          const double d =
              std::sqrt(segment_column_distance2(ed.u, ed.v, x, y, za, zb)) * (1.0 - 1e-6) - 1e-9;
          if (!(d > 1e-5)) return {inf, inf};
          g += ed.weight * std::min(ed.length / (d * d), std::numbers::pi / d);
          h += 2.0 * ed.weight * std::min(ed.length / (d * d * d), 2.0 / (d * d));
        }
        continue;
      }
      stack[top++] = n.right;
      stack[top++] = n.left;
    }
    return {g / (4.0 * std::numbers::pi), h / (4.0 * std::numbers::pi)};
  }

 private:
  struct Edge {
    Vector3 u, v;
    double length, weight;
  };
  struct EdgeNode {
    Vector3 centre = Vector3::Zero();
    double radius = 0.0, length = 0.0;  // bounding ball of the edges; sum of |m| * edge length
    std::size_t begin = 0, end = 0;     // edges_[begin, end) (leaves)
    std::size_t left = 0, right = 0;    // children (right == 0: leaf)
    bool closed = false;                // the edges form whole boundary loops
    // Closed nodes: sum over their loops of length * loop radius (about the loop's own centre),
    // and the radius of a ball about `centre` containing every loop's ball.
    double lr = 0.0, cover = 0.0;
  };

  // Edges of each component contiguous (as the caps); the tree is over components first (every
  // such node is a closed cycle), then over the edges of one component.
  void build_edge_tree(const std::vector<std::pair<Vector3, Vector3>>& edges,
                       const std::vector<Index>& mult) {
    edges_.clear();
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto& [u, v] = edges[e];
      edges_.push_back({u, v, (v - u).norm(), double(std::abs(mult[e]))});
      // Signed multiplicity for the field: an edge traversed m times carries m times the current.
      eu_x_.push_back(u.x());
      eu_y_.push_back(u.y());
      eu_z_.push_back(u.z());
      ev_x_.push_back(v.x());
      ev_y_.push_back(v.y());
      ev_z_.push_back(v.z());
      e_w_.push_back(double(mult[e]));
    }
    nodes_.clear();
    std::vector<std::size_t> comps(apex_.size());
    for (std::size_t q = 0; q < comps.size(); ++q) comps[q] = q;
    if (!edges_.empty()) build_components(comps, 0, comps.size(), 0);
  }

  EdgeNode make_node(const std::vector<std::pair<std::size_t, std::size_t>>& ranges, bool closed) const {
    Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double len = 0.0;
    for (const auto& [b, e] : ranges)
      for (std::size_t i = b; i < e; ++i) {
        lo = lo.cwiseMin(edges_[i].u).cwiseMin(edges_[i].v);
        hi = hi.cwiseMax(edges_[i].u).cwiseMax(edges_[i].v);
        len += edges_[i].weight * edges_[i].length;
      }
    const Vector3 c = 0.5 * (lo + hi);
    double r = 0.0;
    for (const auto& [b, e] : ranges)
      for (std::size_t i = b; i < e; ++i)
        r = std::max({r, (edges_[i].u - c).norm(), (edges_[i].v - c).norm()});
    EdgeNode n{};
    n.centre = c;
    n.radius = r * (1.0 + 1e-12) + 1e-12;
    n.length = len;
    n.closed = closed;
    return n;
  }

  std::size_t build_components(std::vector<std::size_t>& comps, std::size_t b, std::size_t e, int depth) {
    if (e - b == 1) return build_edges(offset_[comps[b]], offset_[comps[b] + 1], depth, true);
    const std::size_t id = nodes_.size();
    nodes_.push_back({});
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i = b; i < e; ++i) {
      ranges.emplace_back(offset_[comps[i]], offset_[comps[i] + 1]);
      lo = lo.cwiseMin(apex_[comps[i]]);
      hi = hi.cwiseMax(apex_[comps[i]]);
    }
    EdgeNode node = make_node(ranges, true);
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::size_t mid = b + (e - b) / 2;
    std::nth_element(comps.begin() + static_cast<std::ptrdiff_t>(b),
                     comps.begin() + static_cast<std::ptrdiff_t>(mid),
                     comps.begin() + static_cast<std::ptrdiff_t>(e),
                     [&](std::size_t x, std::size_t y) { return apex_[x][axis] < apex_[y][axis]; });
    node.left = build_components(comps, b, mid, depth + 1);
    node.right = build_components(comps, mid, e, depth + 1);
    const EdgeNode &l = nodes_[node.left], &r = nodes_[node.right];
    node.lr = l.lr + r.lr;
    node.cover = std::max({node.radius, (l.centre - node.centre).norm() + l.cover,
                           (r.centre - node.centre).norm() + r.cover}) *
                 (1.0 + 1e-12);
    nodes_[id] = node;
    return id;
  }

  // Median split on the longest axis of the edge midpoints; depth stays below 64 (the stack).
  std::size_t build_edges(std::size_t b, std::size_t e, int depth, bool closed) {
    const std::size_t id = nodes_.size();
    nodes_.push_back({});
    EdgeNode node = make_node({{b, e}}, closed);
    node.begin = b;
    node.end = e;
    node.lr = node.length * node.radius;
    node.cover = node.radius;
    if (e - b > 4 && depth < 60) {
      Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (std::size_t i = b; i < e; ++i) {
        lo = lo.cwiseMin(edges_[i].u + edges_[i].v);
        hi = hi.cwiseMax(edges_[i].u + edges_[i].v);
      }
      int axis = 0;
      (hi - lo).maxCoeff(&axis);
      const std::size_t mid = b + (e - b) / 2;
      std::nth_element(
          edges_.begin() + static_cast<std::ptrdiff_t>(b), edges_.begin() + static_cast<std::ptrdiff_t>(mid),
          edges_.begin() + static_cast<std::ptrdiff_t>(e),
          [axis](const Edge& x, const Edge& y) { return x.u[axis] + x.v[axis] < y.u[axis] + y.v[axis]; });
      node.left = build_edges(b, mid, depth + 1, false);
      node.right = build_edges(mid, e, depth + 1, false);
    }
    nodes_[id] = node;
    return id;
  }

  std::vector<WindingCap> caps_;
  std::vector<std::size_t> offset_;
  std::vector<Vector3> apex_;
  std::vector<double> radius_, area_;
  std::vector<Vector3> vector_area_;
  std::vector<double> vector_norm_;
  double total_area_ = 0.0;
  bool edges_match_ = false;  // triangle t of caps_ closes edge t (fused value and gradient)
  bool apex_shared_ = true;   // every cap triangle (a, b, c) of component q has a == apex_[q]
  std::vector<double> soa_bx_, soa_by_, soa_bz_, soa_cx_, soa_cy_, soa_cz_;  // cap triangles' b, c
  std::vector<Index> soa_weight_;
  std::vector<std::array<double, 4>> plane_;  // per cap triangle: unit normal, offset
  mutable std::vector<double> num_, den_;     // scratch of the grouped sums
  mutable std::vector<Index> wt_;             // (and the weights)
  void reserve_scratch(std::size_t n) const {
    if (num_.size() < n) {
      num_.resize(n);
      den_.resize(n);
      wt_.resize(n);
    }
  }

  // Sum of weight * 2 atan2(num, den) over the scratch num_ / den_ (n entries) with few
  // arctangents: sum_t atan2(n_t, d_t) is the argument of the product of the d_t + i n_t as long
  // as the partial sums stay in (-pi, pi) (see component_winding_grouped).
  double sum_angles(std::size_t n) const {
    const double* const nu = num_.data();
    const double* const de = den_.data();
    const Index* const wt = wt_.data();
    // Four independent products (triangle index mod 4) shorten the multiplication chain.
    double total = 0.0;
    double re[4] = {1.0, 1.0, 1.0, 1.0}, im[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < n; ++i) {
      const double num = nu[i], den = de[i];
      const Index weight = wt[i];
      if (weight != 1 || !(den > 0.0)) {
        total += double(weight) * 2.0 * std::atan2(num, den);
        continue;
      }
      // Invariant per product: its argument is its partial sum S, |S| < pi / 2 (re > 0); a factor
      // with den > 0 adds less than pi / 2, so the new argument is still the sum; once it
      // leaves (-pi / 2, pi / 2) it is taken out.
      const int s = static_cast<int>(i & 3);
      const double r2 = re[s] * den - im[s] * num, i2 = re[s] * num + im[s] * den;
      re[s] = r2;
      im[s] = i2;
      const double mag = std::abs(r2) + std::abs(i2);
      if (mag > 1e100 || mag < 1e-100) {
        re[s] /= mag;
        im[s] /= mag;
      }
      if (!(re[s] > 0.0)) {
        total += 2.0 * std::atan2(im[s], re[s]);
        re[s] = 1.0;
        im[s] = 0.0;
      }
    }
    // Each product ends with a positive real part (argument in (-pi/2, pi/2)), so the product of
    // two has the exact sum of their arguments in (-pi, pi): two arctangents for the four.
    for (int s = 0; s < 4; s += 2) {
      const double r = re[s] * re[s + 1] - im[s] * im[s + 1], i = re[s] * im[s + 1] + im[s] * re[s + 1];
      if (i != 0.0 || r < 0.0) total += 2.0 * std::atan2(i, r);
    }
    return total;
  }

  // value_bound's sum, with distance(apex) the distance of the segment or ball from a
  // component's apex (a lower bound of it is enough).
  template <class Distance>
  double value_bound_at(const Distance& distance) const {
    double s = 0.0;
    for (std::size_t q = 0; q < num_components(); ++q) {
      const double d = distance(apex_[q]), g = d - radius_[q];
      if (!(g > 0.0)) return std::numeric_limits<double>::infinity();
      const double plain = area_[q] / (g * g);
      const double dipole = vector_norm_[q] / (d * d) + 2.0 * area_[q] * radius_[q] / (g * g * g);
      s += std::min(plain, dipole);
      if (s > 2.0 * std::numbers::pi) break;  // >= 1/2 already
    }
    return s / (4.0 * std::numbers::pi) * (1.0 + 1e-9);
  }

  // The weights of component q's cap triangles into the scratch at off (room made for its
  // numerators and denominators); returns the number of triangles.
  std::size_t copy_cap_weights(std::size_t q, std::size_t off) const {
    const std::size_t t0 = offset_[q], t1 = offset_[q + 1];
    reserve_scratch(off + t1 - t0);
    std::copy(soa_weight_.begin() + static_cast<std::ptrdiff_t>(t0),
              soa_weight_.begin() + static_cast<std::ptrdiff_t>(t1),
              wt_.begin() + static_cast<std::ptrdiff_t>(off));
    return t1 - t0;
  }

  // Solid-angle numerators and denominators at p of component q's cap triangles from the i-th,
  // T::width at a time while they last, into the scratch at off; with WithField also the
  // Biot-Savart terms of their boundary edges (triangle t closes edge t) into *field. Returns
  // the first triangle left. A loop without branches over a structure of arrays: the cone's
  // apex is shared by all.
  template <bool WithField, class T>
  std::size_t cap_terms(std::size_t q, std::size_t i, const Vector3& p, std::size_t off,
                        winding_kernels::EdgeFieldSum<T>* field) const {
    using V = winding_kernels::Vec3<T>;
    const std::size_t t0 = offset_[q], n = offset_[q + 1] - t0;
    const Vector3 a = apex_[q] - p;
    const V P = V::splat(p), A = V::splat(a);
    const T la = T::splat(a.norm());
    for (; i + T::width <= n; i += T::width) {
      const std::size_t t = t0 + i;
      const V B = V::load(soa_bx_.data(), soa_by_.data(), soa_bz_.data(), t) - P;
      const V C = V::load(soa_cx_.data(), soa_cy_.data(), soa_cz_.data(), t) - P;
      const winding_kernels::CapAngle<T> c = winding_kernels::cap_angle(A, la, B, C);
      c.nm.store(num_.data() + off + i);
      c.dn.store(den_.data() + off + i);
      // Edge c -> b: a = C, b = B, so b x a = k.
      if constexpr (WithField)
        field->add(c.k, c.lbc, c.bc, T::load(e_w_.data() + t) * (c.lb + c.lc), min(c.lb, c.lc));
    }
    return i;
  }

  // cap_terms over all of component q's triangles: two per SSE2 step, then the tail. With
  // WithField the edge terms go to *field (a fresh sum).
  template <bool WithField>
  void all_cap_terms(std::size_t q, const Vector3& p, std::size_t off,
                     winding_kernels::EdgeFieldSum<winding_kernels::Lane1>* field) const {
    std::size_t i = 0;
#if defined(__SSE2__)
    winding_kernels::EdgeFieldSum<winding_kernels::Lanes2> wide;
    i = cap_terms<WithField>(q, i, p, off, &wide);
    if constexpr (WithField) *field = winding_kernels::fold(wide);
#endif
    cap_terms<WithField>(q, i, p, off, field);
  }

  // Biot-Savart terms of the boundary edges from the e-th to e1 at p into `field`, T::width at a
  // time while they last; returns the first edge left.
  template <class T>
  std::size_t edge_terms(std::size_t e, std::size_t e1, const Vector3& p,
                         winding_kernels::EdgeFieldSum<T>& field) const {
    using V = winding_kernels::Vec3<T>;
    const V P = V::splat(p);
    for (; e + T::width <= e1; e += T::width) {
      const V a = V::load(eu_x_.data(), eu_y_.data(), eu_z_.data(), e) - P;
      const V b = V::load(ev_x_.data(), ev_y_.data(), ev_z_.data(), e) - P;
      const T la = sqrt(dot(a, a)), lb = sqrt(dot(b, b));
      field.add(cross(b, a), la * lb, dot(a, b), T::load(e_w_.data() + e) * (la + lb), min(la, lb));
    }
    return e;
  }

  // Adds the field (1 / 4 pi) sum of m (b x a) (|a| + |b|) / (|a| |b| (|a| |b| + a . b)) of the
  // edges [e0, e1) at p to g and a bound of its rounding error to `rounding`; false within 1e-6
  // cells of an edge. Two edges per SSE2 step, no branch in the loop (degenerate terms are found
  // by the minimum margin afterwards).
  bool edge_field(std::size_t e0, std::size_t e1, const Vector3& p, Vector3& g, double& rounding) const {
    winding_kernels::EdgeFieldSum<winding_kernels::Lane1> field;
    std::size_t e = e0;
#if defined(__SSE2__)
    winding_kernels::EdgeFieldSum<winding_kernels::Lanes2> wide;
    e = edge_terms(e, e1, p, wide);
    field = winding_kernels::fold(wide);
#endif
    edge_terms(e, e1, p, field);
    return add_field(field, g, rounding);
  }

  // A finished edge-field sum added to g (over 4 pi), and its rounding bound to `rounding`: |t|_1
  // >= |t|, times the conditioning of the denominator, a generous 1e-13. False when a term was
  // degenerate (a NaN lane, 0 / 0, fails the finiteness test).
  static bool add_field(const winding_kernels::EdgeFieldSum<winding_kernels::Lane1>& f, Vector3& g,
                        double& rounding) {
    const Vector3 s(f.g.x.v, f.g.y.v, f.g.z.v);
    if (!(f.worst.v > 0.0) || !std::isfinite(s.x() + s.y() + s.z())) return false;
    g += s / (4.0 * std::numbers::pi);
    rounding += 1e-13 * f.mag.v / (4.0 * std::numbers::pi);
    return true;
  }

  std::vector<Edge> edges_;
  std::vector<EdgeNode> nodes_;
  std::vector<double> eu_x_, eu_y_, eu_z_, ev_x_, ev_y_, ev_z_, e_w_;  // boundary edges (gradient)
};

/// Classifies the voxel centres [k0, k1) of one column (i, j) by |w_S| > 1/2: those BoxWinding left
/// open (the `decided` mask of solve), or all of them when called without one.
/// Inputs per centre k (index into the column): J[k] all crossings (S and caps) at or below the
/// centre, js[k] crossings of S alone, special[k] set where a cap crossing lies within its
/// rasterisation tolerance of the centre (there J_D and w_D may disagree by rounding, so only the
/// reference evaluation reproduces the per-voxel result). Writes label[k] for k in [k0, k1).
///
/// Anchors (centres evaluated exactly, error bar from far caps) bound every other centre k of a
/// stretch between anchors a < b: w(k) in w(a) + js[k] - js[a] +- (e_a + |k - a| G) and likewise
/// from b, G = gradient_bound of the stretch; a centre whose interval misses +-1/2 (by 1e-9) is
/// decided, the others get a new anchor (nearest the predicted level crossing) and both halves
/// are solved again. An anchor whose own margin is thinner than its error bar takes the
/// reference label.
class ColumnWinding {
 public:
  explicit ColumnWinding(const CapWinding& caps) : caps_(caps) {}

  std::int64_t evaluations = 0;      ///< voxel centres whose w_S was evaluated (anchors, special)
  std::int64_t reference_calls = 0;  ///< of which by the reference per-voxel procedure
  std::int64_t gradient_bounds = 0;  ///< gradient_bound calls

  /// `decided` (optional): centres already labelled by the caller (nonzero entries), skipped.
  void solve(Index i, Index j, Index k0, Index k1, const Index* J, const Index* js,
             const std::uint8_t* special, std::uint8_t* label, const std::uint8_t* decided = nullptr) {
    const Index n = k1 - k0;
    if (n <= 0) return;
    value_.assign(static_cast<std::size_t>(n), 0.0);
    error_.assign(static_cast<std::size_t>(n), 0.0);
    done_.assign(static_cast<std::size_t>(n), 0);
    x_ = i + 0.5;
    y_ = j + 0.5;
    k0_ = k0;
    J_ = J;
    js_ = js;
    label_ = label;
    if (decided) {
      Index left = 0;
      for (Index k = k0; k < k1; ++k) {
        if (decided[k]) done_[static_cast<std::size_t>(k - k0)] = 2;
        left += decided[k] ? 0 : 1;
      }
      if (left == 0) return;
    }
    for (Index k = k0; k < k1; ++k)
      if (special[k] && !done_[static_cast<std::size_t>(k - k0)]) {
        ++evaluations;
        ++reference_calls;
        label[k] = caps_.reference_label(Vector3(x_, y_, k + 0.5), J[k]);
        done_[static_cast<std::size_t>(k - k0)] = 2;  // labelled, not an anchor
      }
    // Where |w_D| < 1/2 on a whole stretch the label is J != 0 (|J - w_D| > 1/2 iff J != 0):
    // bisect the run down to stretches of a few centres with a bound on |w_D|, and solve only
    // the others (merged into runs) with anchors.
    active_.clear();
    refine_.clear();
    // Only the part between the first and the last open centre.
    Index ka = k0, kb = k1;
    while (ka < kb && done_[static_cast<std::size_t>(ka - k0)]) ++ka;
    while (kb > ka && done_[static_cast<std::size_t>(kb - 1 - k0)]) --kb;
    if (ka < kb) refine_.push_back({ka, kb});
    while (!refine_.empty()) {
      const auto [a, b] = refine_.back();
      refine_.pop_back();
      ++value_bounds;
      const double B = caps_.value_bound(x_, y_, a + 0.5, b - 0.5);
      if (B < 0.5 - slack) {
        for (Index k = a; k < b; ++k)
          if (!done_[at(k)]) {
            label[k] = J[k] != 0;
            done_[at(k)] = 2;
          }
      } else if (b - a <= 4) {
        if (!active_.empty() && active_.back().b == a)
          active_.back().b = b;
        else
          active_.push_back({a, b});
      } else {
        const Index m = a + (b - a) / 2;
        refine_.push_back({m, b});  // popped after [a, m): runs come out in order
        refine_.push_back({a, m});
      }
    }
    for (const Range& r : active_) solve_run(r.a, r.b);
  }

  std::int64_t value_bounds = 0;  ///< value_bound calls

 private:
  void solve_run(Index r0, Index r1) {
    // First and last anchors: the outermost centres that are not labelled yet.
    Index a = r0, b = r1 - 1;
    while (a <= b && done_[at(a)]) ++a;
    while (b >= a && done_[at(b)]) --b;
    if (a > b) return;
    anchor(a);
    if (b == a) return;
    anchor(b);
    stack_.clear();
    stack_.push_back({a, b});
    while (!stack_.empty()) {
      const auto [p, q] = stack_.back();
      stack_.pop_back();
      stretch(p, q);
    }
  }

  static constexpr double slack = 1e-9;
  static constexpr double anchor_tolerance = 5e-3;  // per-cap approximation error allowed

  std::size_t at(Index k) const { return static_cast<std::size_t>(k - k0_); }

  void anchor(Index k) {
    ++evaluations;
    const Vector3 p(x_, y_, k + 0.5);
    auto est = caps_.estimate(p, anchor_tolerance);
    double v = double(J_[k]) - est.value, e = est.error;
    auto decide = [&]() -> int {
      const double lo = v - e - slack, hi = v + e + slack;
      if (hi < -0.5 || lo > 0.5) return 1;
      if (lo > -0.5 && hi < 0.5) return 0;
      return -1;
    };
    int lab = decide();
    if (lab < 0 && e > 1e-9) {  // a thin margin: every cap exactly (error bar ~1e-12 per triangle)
      est = caps_.estimate(p, 0.0);
      v = double(J_[k]) - est.value;
      e = est.error;
      lab = decide();
    }
    value_[at(k)] = v;
    error_[at(k)] = e;
    done_[at(k)] = 1;
    if (lab < 0) {
      ++reference_calls;
      lab = caps_.reference_label(p, J_[k]);
    }
    label_[k] = static_cast<std::uint8_t>(lab);
  }

  void stretch(Index a, Index b) {
    if (b - a <= 1) return;
    ++gradient_bounds;
    const auto [G, H] = caps_.derivative_bounds(x_, y_, a + 0.5, b + 0.5);
    const double va = value_[at(a)], vb = value_[at(b)], ea = error_[at(a)] + slack,
                 eb = error_[at(b)] + slack;
    const Index ja = js_[a], jb = js_[b];
    // Second order: psi = w - js lies within H (k - a)(b - k) / 2 of its chord between a and b.
    const double pa = va - double(ja), pb = vb - double(jb), slope = (pb - pa) / double(b - a);
    const double em = std::max(ea, eb);
    Index u0 = -1, u1 = -1;
    bool any = false;
    for (Index k = a + 1; k < b; ++k) {
      if (done_[at(k)]) continue;
      bool decided = false;
      if (G < std::numeric_limits<double>::infinity()) {
        const double ra = ea + double(k - a) * G, rb = eb + double(b - k) * G;
        const double ca = va + double(js_[k] - ja), cb = vb + double(js_[k] - jb);
        const double cm = double(js_[k]) + pa + slope * double(k - a);
        const double rm = em + 0.5 * H * double(k - a) * double(b - k);
        const double lo = std::max({ca - ra, cb - rb, cm - rm}), hi = std::min({ca + ra, cb + rb, cm + rm});
        if (lo <= hi) {
          if (hi < -0.5 || lo > 0.5) {
            label_[k] = 1;
            decided = true;
          } else if (lo > -0.5 && hi < 0.5) {
            label_[k] = 0;
            decided = true;
          }
        }
      }
      if (decided) {
        done_[at(k)] = 2;
        any = true;
      } else {
        if (u0 < 0) u0 = k;
        u1 = k;
      }
    }
    if (u0 < 0) return;
    // Next anchor: where the linear interpolation of the continuous part psi = w - js between the
    // two anchors puts |w| nearest 1/2, kept away from the ends of a long undecided range so that
    // it shrinks geometrically; the midpoint when the bound is useless.
    // Nothing decided: the bounds are spoilt by part of the stretch (near the boundary curve), so
    // bisect to isolate it.
    Index m = u0 + (u1 - u0) / 2;
    if (any && G < std::numeric_limits<double>::infinity() && u1 > u0) {
      double best = std::numeric_limits<double>::infinity();
      for (Index k = u0; k <= u1; ++k) {
        if (done_[at(k)]) continue;
        const double psi = pa + slope * double(k - a);
        const double d = std::abs(std::abs(double(js_[k]) + psi) - 0.5);
        if (d < best) {
          best = d;
          m = k;
        }
      }
      // No level crossing predicted near: the midpoint (the envelopes grow from both ends).
      if (best > 0.25) m = u0 + (u1 - u0) / 2;
      const Index guard = (u1 - u0) / 8;
      m = std::clamp(m, u0 + guard, u1 - guard);
    }
    // Nearest centre to m in [u0, u1] that is not yet labelled (u0 and u1 are not).
    for (Index d = 0;; ++d) {
      if (m - d >= u0 && !done_[at(m - d)]) {
        m = m - d;
        break;
      }
      if (m + d <= u1 && !done_[at(m + d)]) {
        m = m + d;
        break;
      }
    }
    anchor(m);
    stack_.push_back({m, b});
    stack_.push_back({a, m});
  }

  const CapWinding& caps_;
  std::vector<double> value_, error_;
  std::vector<std::uint8_t> done_;  // 0 open, 1 anchor, 2 labelled
  struct Range {
    Index a, b;
  };
  std::vector<Range> stack_, active_, refine_;
  double x_ = 0.0, y_ = 0.0;
  Index k0_ = 0;
  const Index* J_ = nullptr;
  const Index* js_ = nullptr;
  std::uint8_t* label_ = nullptr;
};

/// Decides voxel centres of a slab of rows by boxes (3D sharing; the column solver decides the
/// rest). In a ball that meets no cap triangle w_D is harmonic, so from its value and exact
/// gradient at the ball's centre c, w_D(p) lies within e + e_g |p - c| + H |p - c|^2 / 2 of
/// w_D(c) + grad w_D(c) . (p - c) (e, e_g the error bars of the value and the gradient, H a bound
/// of the Hessian's norm on the ball): a centre p with crossing count J is decided when that
/// interval misses J - 1/2 and J + 1/2 by more than 1e-9 (the label is |J - w_D| > 1/2), as is
/// every centre of a ball where |w_D| is below 1/2 (label J != 0). Boxes of `side` voxels
/// (aligned) are split into octants down to side 2 while centres stay open.
class BoxWinding {
 public:
  explicit BoxWinding(const CapWinding& caps) : caps_(caps) {}

  std::int64_t evaluations = 0;  ///< box centres at which w_D and its gradient were evaluated

  /// Voxel (i, j0 + jj, k) of the slab is entry (jj * nx + i) * nz + k of J (crossings of S and
  /// the caps at or below the centre), special (excluded: cap crossing within tolerance), state
  /// (1: to decide; set to 2 with label[] written when decided; other values untouched).
  void solve(Index nx, Index nz, Index j0, Index rows, Index side, const Index* J,
             const std::uint8_t* special, std::uint8_t* state, std::uint8_t* label) {
    nx_ = nx;
    nz_ = nz;
    j0_ = j0;
    J_ = J;
    special_ = special;
    state_ = state;
    label_ = label;
    stack_.clear();
    for (Index k = 0; k < nz; k += side)
      for (Index i = 0; i < nx; i += side) stack_.push_back({i, 0, k, side});
    while (!stack_.empty()) {
      const Box b = stack_.back();
      stack_.pop_back();
      const Index ib = std::min(b.i + b.s, nx), jb = std::min(b.j + b.s, rows), kb = std::min(b.k + b.s, nz);
      if (!box(b.i, ib, b.j, jb, b.k, kb) && b.s > 2) {
        const Index h = b.s / 2;
        for (Index dk = 0; dk < 2; ++dk)
          for (Index dj = 0; dj < 2; ++dj)
            for (Index di = 0; di < 2; ++di) {
              const Box c{b.i + di * h, b.j + dj * h, b.k + dk * h, h};
              if (c.i < nx && c.j < rows && c.k < nz) stack_.push_back(c);
            }
      }
    }
  }

 private:
  static constexpr double slack = 1e-9;
  static constexpr double value_tolerance = 5e-3;     // per-cap approximation error (as anchors)
  static constexpr double gradient_tolerance = 1e-3;  // total dipole error of the gradient

  struct Box {
    Index i, j, k, s;
  };

  std::size_t idx(Index i, Index jj, Index k) const {
    return (static_cast<std::size_t>(jj) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)) *
               static_cast<std::size_t>(nz_) +
           static_cast<std::size_t>(k);
  }
  bool open(std::size_t v) const { return state_[v] == 1 && !special_[v]; }

  // True when every open centre of the box is decided (or there is none).
  bool box(Index ia, Index ib, Index ja, Index jb, Index ka, Index kb) {
    // The open centres' bounding box.
    Index lo[3] = {ib, jb, kb}, hi[3] = {ia - 1, ja - 1, ka - 1};
    for (Index jj = ja; jj < jb; ++jj)
      for (Index i = ia; i < ib; ++i)
        for (Index k = ka; k < kb; ++k)
          if (open(idx(i, jj, k))) {
            lo[0] = std::min(lo[0], i);
            hi[0] = std::max(hi[0], i);
            lo[1] = std::min(lo[1], jj);
            hi[1] = std::max(hi[1], jj);
            lo[2] = std::min(lo[2], k);
            hi[2] = std::max(hi[2], k);
          }
    if (lo[0] > hi[0]) return true;
    const double cx = 0.5 * double(lo[0] + hi[0]) + 0.5, cy = 0.5 * double(lo[1] + hi[1]) + 0.5 + double(j0_),
                 cz = 0.5 * double(lo[2] + hi[2]) + 0.5;
    const double ex = 0.5 * double(hi[0] - lo[0]), ey = 0.5 * double(hi[1] - lo[1]),
                 ez = 0.5 * double(hi[2] - lo[2]);
    const double rho = std::sqrt(ex * ex + ey * ey + ez * ez);
    if (rho == 0.0) return false;  // one centre: the column solver's anchors do better
    const Vector3 c(cx, cy, cz);
    // Below 1/2, the value bound has also found the ball clear of every cap's ball.
    if (caps_.value_bound_ball(c, rho) < 0.5 - slack) {
      for_open(lo, hi, [&](std::size_t v, const Vector3&) {
        label_[v] = J_[v] != 0;
        state_[v] = 2;
      });
      return true;
    }
    if (caps_.ball_meets_caps(c, rho)) return false;
    const double H = caps_.hessian_bound_ball(c, rho);
    if (!(0.5 * H * rho * rho < 0.45)) return false;  // the remainder alone spans ~ a unit interval
    ++evaluations;
    CapWinding::Estimate est{0.0, 0.0};
    Vector3 grad;
    double eg = 0.0;
    if (!caps_.estimate_with_gradient(c, value_tolerance, gradient_tolerance, est, grad, eg) ||
        !std::isfinite(eg))
      return false;
    bool all = true;
    for_open(lo, hi, [&](std::size_t v, const Vector3& p) {
      const Vector3 d = p - c;
      const double r2 = d.squaredNorm(), r = std::sqrt(r2);
      const double w = est.value + grad.dot(d), err = est.error + eg * r + 0.5 * H * r2 + slack;
      const double jv = double(J_[v]);
      int lab = -1;
      if (w + err < jv - 0.5 || w - err > jv + 0.5)
        lab = 1;
      else if (w - err > jv - 0.5 && w + err < jv + 0.5)
        lab = 0;
      if (lab < 0) {
        all = false;
        return;
      }
      label_[v] = static_cast<std::uint8_t>(lab);
      state_[v] = 2;
    });
    return all;
  }

  template <class F>
  void for_open(const Index* lo, const Index* hi, F&& f) {
    for (Index jj = lo[1]; jj <= hi[1]; ++jj)
      for (Index i = lo[0]; i <= hi[0]; ++i)
        for (Index k = lo[2]; k <= hi[2]; ++k) {
          const std::size_t v = idx(i, jj, k);
          if (open(v)) f(v, Vector3(i + 0.5, double(j0_ + jj) + 0.5, k + 0.5));
        }
  }

  const CapWinding& caps_;
  Index nx_ = 0, nz_ = 0, j0_ = 0;
  const Index* J_ = nullptr;
  const std::uint8_t* special_ = nullptr;
  std::uint8_t* state_ = nullptr;
  std::uint8_t* label_ = nullptr;
  std::vector<Box> stack_;
};

}  // namespace descry::detail
