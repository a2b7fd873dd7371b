// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A McGill-like articulated-shape benchmark: 10 classes (human, hand, octopus, spider, ant,
/// crab, pliers, spectacles, snake, teddy bear), any number of instances per class that vary in
/// proportions and articulated pose (bent limbs, curled tentacles, open/closed pliers, folded
/// temples), each a closed 2-manifold genus-0 single component made by the same implicit +
/// polygonise machinery as the people.
///
/// Instance k of class c is a pure function of (seed, c, k): the parameters are drawn from a
/// derived xoshiro stream; if a drawn pose makes parts touch (a handle, detected by the Euler
/// characteristic) the instance draws again from the next sub-stream, up to `max_attempts`.
/// Shapes are about 1 m across (humans at their height), centred on the origin.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/synth/body.hpp"
#include "descry/synth/implicit.hpp"
#include "descry/synth/random.hpp"
#include "descry/synth/remesh.hpp"
#include "descry/synth/topology.hpp"

namespace descry::synth {

enum class ShapeClass : int { human = 0, hand, octopus, spider, ant, crab, pliers, spectacles, snake, teddy };
inline constexpr int shape_class_count = 10;

inline const char* to_string(ShapeClass c) {
  static const char* names[shape_class_count] = {"human", "hand",   "octopus",    "spider", "ant",
                                                 "crab",  "pliers", "spectacles", "snake",  "teddy"};
  return names[static_cast<int>(c)];
}

struct ShapeOptions {
  Index vertices = 1500;      ///< vertices per instance (>= 100)
  std::uint64_t seed = 2024;  ///< benchmark seed
  int max_attempts = 24;      ///< redraws when a pose creates a handle
  /// Grid cell relative to the class default (0.6 x its thinnest part); > 1 is faster and
  /// coarser (tests), too coarse breaks thin parts and exhausts the redraws.
  double cell_scale = 1.0;
};

struct ShapeInstance {
  ShapeClass cls = ShapeClass::human;
  int instance = 0;
  std::string name;  ///< e.g. "octopus_07"
  EigenMesh mesh;
  int attempts = 1;  ///< draws needed to get a genus-0 surface
};

/// Axis-aligned bounds of a mesh.
inline Box3 bounds_of(const EigenMesh& m) {
  Box3 b;
  for (Index v = 0; v < num_vertices(m); ++v) b.extend(Vector3(m.V.row(v).transpose()));
  return b;
}

namespace detail {

inline Attachment none() { return Attachment::rigid(0); }

/// A tapered tube through points (round cones between consecutive points).
inline void add_tube(ImplicitSurface& s, const std::vector<Vector3>& pts, const std::vector<double>& r,
                     double blend, int part = 0) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    s.primitives.push_back(round_cone(pts[i], pts[i + 1], r[i], r[i + 1], none(), none(), blend, part));
}
inline void add_ball(ImplicitSurface& s, const Vector3& c, const Vector3& radii, double blend,
                     const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  s.primitives.push_back(ellipsoid(c, radii, none(), blend, 0, axes));
}
inline Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vector3::UnitZ()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vector3::UnitY()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Vector3::UnitX()).toRotationMatrix(); }

// The rotation taking +x to d: Eigen's Quaternion::setFromTwoVectors formula, bit for bit, without
// its JacobiSVD branch for opposite vectors. Instantiating that SVD cost every file including this
// header seconds of compile time, for a case the generators never reach.
inline Eigen::Matrix3d rotation_from_x(const Vector3& d) {
  const Vector3 v0 = Vector3::UnitX(), v1 = d.normalized();
  const double c = v1.dot(v0);
  if (c < -1 + 1e-12) return rot_z(M_PI);  // opposite to +x: a half turn about the vertical
  const Vector3 axis = v0.cross(v1);
  const double s = std::sqrt((1 + c) * 2);
  const Vector3 v = axis * (1 / s);
  return Eigen::Quaterniond(s * 0.5, v.x(), v.y(), v.z()).toRotationMatrix();
}

/// A jointed limb: starts at p0 heading `dir`, each segment turns by `bends[i]` about `axis`.
inline std::vector<Vector3> limb(const Vector3& p0, Vector3 dir, const Vector3& axis,
                                 const std::vector<double>& lengths, const std::vector<double>& bends) {
  std::vector<Vector3> pts{p0};
  dir.normalize();
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    dir = Eigen::AngleAxisd(bends[i], axis.normalized()) * dir;
    pts.push_back(pts.back() + lengths[i] * dir);
  }
  return pts;
}

inline ImplicitSurface human_solid(Rng& rng) {
  Person p;
  p.gender = rng.uniform() < 0.5 ? Gender::female : Gender::male;
  p.height = rng.uniform(1.6, 1.9);
  p.build = rng.uniform(0.1, 0.9);
  p.leg_scale = rng.uniform(0.95, 1.05);
  p.arm_scale = rng.uniform(0.95, 1.05);
  const Body b = make_body(p);
  Pose q = b.rest_pose;
  for (int s = 0; s < 2; ++s) {
    const double sg = s == 0 ? 1 : -1;
    const int o = s == 0 ? 0 : 4;
    q.angles[l_shoulder + o] = Vector3(sg * rng.uniform(0.35, 1.6), -rng.uniform(-0.6, 1.8), 0);
    q.angles[l_elbow + o] = Vector3(0, -rng.uniform(0.0, 1.6), 0);
    q.angles[l_hip + o] = Vector3(sg * rng.uniform(0.05, 0.5), -rng.uniform(-0.4, 1.0), 0);
    q.angles[l_knee + o] = Vector3(0, rng.uniform(0.0, 1.4), 0);
  }
  q.angles[spine] = Vector3(rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.4), rng.uniform(-0.4, 0.4));
  q.angles[head] = Vector3(0, rng.uniform(-0.3, 0.4), rng.uniform(-0.6, 0.6));
  return posed(b.solid, bone_transforms(b.skeleton, q));
}

inline ImplicitSurface hand_solid(Rng& rng) {
  ImplicitSurface s;
  const double w = rng.uniform(0.34, 0.44), len = rng.uniform(0.38, 0.46), th = rng.uniform(0.10, 0.13);
  add_ball(s, Vector3(0, 0, 0), Vector3(len / 2, w / 2, th / 2), 0.04);  // palm
  s.primitives.push_back(round_cone(Vector3(-len / 2, 0, 0), Vector3(-len * 0.85, 0, 0), w * 0.33, w * 0.28,
                                    none(), none(), 0.04));  // wrist
  const double curl = rng.uniform(0.0, 1.0);                 // closes all fingers together
  for (int f = 0; f < 4; ++f) {
    const double y = (f - 1.5) * w * 0.26;
    const double fl = len * (f == 0 || f == 3 ? 0.62 : 0.72) * rng.uniform(0.9, 1.1);
    const double spread = (f - 1.5) * rng.uniform(0.05, 0.16);
    const double c = std::clamp(curl + rng.uniform(-0.25, 0.25), 0.0, 1.0);
    const std::vector<double> bends = {0.5 * c, 0.55 * c, 0.45 * c};
    const Vector3 dir = rot_z(spread) * Vector3::UnitX();
    const auto pts =
        limb(Vector3(len * 0.42, y, 0), dir, Vector3(0, 1, 0), {fl * 0.45, fl * 0.32, fl * 0.23}, bends);
    add_tube(s, pts, {0.034, 0.031, 0.028, 0.024}, 0.015);
  }
  // Thumb from the side, bending across the palm.
  const double tc = rng.uniform(0.0, 0.8);
  const auto tp = limb(Vector3(-len * 0.15, w * 0.45, 0), Vector3(0.7, 0.7, 0), Vector3(0, 0, -1),
                       {0.14, 0.11, 0.09}, {rng.uniform(-0.1, 0.3), 0.4 * tc, 0.4 * tc});
  add_tube(s, tp, {0.045, 0.038, 0.033, 0.028}, 0.02);
  return s;
}

inline ImplicitSurface octopus_solid(Rng& rng) {
  ImplicitSurface s;
  const double mr = rng.uniform(0.16, 0.22);
  add_ball(s, Vector3(0, 0, 0.42), Vector3(mr, mr, mr * rng.uniform(1.1, 1.5)), 0.05);  // mantle
  add_ball(s, Vector3(0, 0, 0.24), Vector3(mr * 0.8, mr * 0.8, mr * 0.55), 0.05);       // head ring
  for (int t = 0; t < 8; ++t) {
    const double a = 2 * M_PI * (t + rng.uniform(-0.15, 0.15)) / 8;
    const Vector3 out(std::cos(a), std::sin(a), 0);
    const double curl = rng.uniform(-0.45, 0.12);  // per-segment bend (negative curls up and out)
    const double L = rng.uniform(0.55, 0.7);
    std::vector<Vector3> pts;
    std::vector<double> r;
    Vector3 p = Vector3(0, 0, 0.22) + 0.1 * out, dir = (out + Vector3(0, 0, -0.6)).normalized();
    const Vector3 axis = out.cross(Vector3::UnitZ());
    const int n = 10;
    for (int i = 0; i <= n; ++i) {
      pts.push_back(p);
      r.push_back(0.05 * (1.0 - 0.62 * i / n));
      dir = Eigen::AngleAxisd(-curl * (0.3 + 0.12 * i), axis) * dir;
      p += (L / n) * dir;
    }
    add_tube(s, pts, r, 0.02);
  }
  return s;
}

/// Legs for arthropods: n per side along the body, each femur up-out then tibia down.
inline void add_arthropod_legs(ImplicitSurface& s, Rng& rng, int per_side, double leg_len, double r0,
                               double z0, double spread_deg, double ax, double ay, double cx = 0.0,
                               double yaw_center_deg = 0.0) {
  // One posture for the whole animal (legs of one body move alike), varied a little per leg so
  // that neighbouring legs never cross.
  const double lift0 = rng.uniform(0.55, 0.95), knee0 = rng.uniform(1.1, 1.7);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < per_side; ++i) {
      const double sg = side == 0 ? 1 : -1;
      const double yaw =
          (spread_deg * M_PI / 180) * ((per_side > 1 ? double(i) / (per_side - 1) : 0.5) - 0.5) +
          yaw_center_deg * M_PI / 180 + rng.uniform(-0.08, 0.08);
      const Vector3 out = rot_z(sg * (M_PI / 2 - yaw)) * Vector3::UnitX();
      // Legs leave the body at its rim (ellipse ax, ay): a leg starting deep inside could come
      // out of the top and re-enter the side, enclosing a tunnel.
      const double rim = 0.8 / std::sqrt(std::pow(out.x() / ax, 2) + std::pow(out.y() / ay, 2));
      const Vector3 base = Vector3(cx, 0, z0) + rim * out;
      const Vector3 axis = Vector3::UnitZ().cross(out);  // bends in the vertical plane of the leg
      const double lift = lift0 + rng.uniform(-0.12, 0.12), knee = knee0 + rng.uniform(-0.15, 0.15),
                   foot = rng.uniform(-0.2, 0.3);
      const auto pts =
          limb(base, out, axis, {leg_len * 0.38, leg_len * 0.4, leg_len * 0.3}, {-lift, knee, foot});
      add_tube(s, pts, {r0, r0 * 0.88, r0 * 0.78, r0 * 0.62}, 0.01);
    }
}

inline ImplicitSurface spider_solid(Rng& rng) {
  ImplicitSurface s;
  const double c = rng.uniform(0.11, 0.14), a = rng.uniform(0.15, 0.22);
  add_ball(s, Vector3(0.05, 0, 0.12), Vector3(c * 1.1, c, c * 0.6), 0.03);                  // cephalothorax
  add_ball(s, Vector3(-0.02 - c - a * 0.8, 0, 0.16), Vector3(a * 1.2, a, a * 0.85), 0.03);  // abdomen
  s.primitives.push_back(round_cone(Vector3(0.05 - 0.8 * c, 0, 0.12), Vector3(-0.02 - c - 0.2 * a, 0, 0.15),
                                    0.03, 0.03, none(), none(), 0.02));  // pedicel
  add_arthropod_legs(s, rng, 4, rng.uniform(0.55, 0.75), 0.026, 0.12, 110, c * 1.1, c, 0.05, 20);
  return s;
}

inline ImplicitSurface ant_solid(Rng& rng) {
  ImplicitSurface s;
  const double hr = rng.uniform(0.08, 0.1), tr = rng.uniform(0.07, 0.09), ar = rng.uniform(0.13, 0.17);
  add_ball(s, Vector3(0.33, 0, 0.15), Vector3(hr * 1.1, hr, hr * 0.9), 0.02);  // head
  add_ball(s, Vector3(0.08, 0, 0.14), Vector3(tr * 2.0, tr, tr * 0.9), 0.02);  // thorax
  s.primitives.push_back(
      round_cone(Vector3(-0.08, 0, 0.14), Vector3(-0.16, 0, 0.15), 0.03, 0.03, none(), none(), 0.015));
  const double tilt = rng.uniform(-0.3, 0.3);
  add_ball(s, Vector3(-0.16 - ar * 1.2, 0, 0.17), Vector3(ar * 1.4, ar, ar * 0.9), 0.02,
           rot_y(tilt));  // gaster
  add_arthropod_legs(s, rng, 3, rng.uniform(0.4, 0.5), 0.024, 0.12, 90, tr * 2.0, tr, 0.08, 10);
  for (int side = 0; side < 2; ++side) {  // antennae
    const double sg = side == 0 ? 1 : -1;
    const Vector3 a0(0.38, sg * 0.04, 0.2), a1 = a0 + 0.14 * Vector3(0.5, sg * 0.5, 0.7).normalized();
    const Vector3 a2 =
        a1 + 0.14 * Vector3(0.9, sg * rng.uniform(0.2, 0.6), rng.uniform(-0.3, 0.3)).normalized();
    add_tube(s, {a0, a1, a2}, {0.018, 0.017, 0.016}, 0.008);
  }
  return s;
}

inline ImplicitSurface crab_solid(Rng& rng) {
  ImplicitSurface s;
  const double cw = rng.uniform(0.22, 0.28);
  add_ball(s, Vector3(0, 0, 0.15), Vector3(cw * 0.75, cw, 0.07), 0.03);  // carapace
  add_arthropod_legs(s, rng, 4, rng.uniform(0.45, 0.55), 0.026, 0.13, 60, cw * 0.75, cw, -0.04, -12);
  for (int side = 0; side < 2; ++side) {  // claws
    const double sg = side == 0 ? 1 : -1;
    const Vector3 base(0.16, sg * cw * 0.5, 0.17);
    const auto arm = limb(base, Vector3(0.85, sg * 0.5, 0.15), Vector3(0, 0, -sg), {0.14, 0.12},
                          {0.0, rng.uniform(0.3, 0.7)});
    add_tube(s, arm, {0.03, 0.035, 0.045}, 0.015);
    const Vector3 tip = arm.back(), dir = (arm[2] - arm[1]).normalized();
    add_ball(s, tip + 0.04 * dir, Vector3(0.07, 0.05, 0.045), 0.015,
             rotation_from_x(dir));              // hand
    const double open = rng.uniform(0.25, 0.7);  // never closed: the fingers would enclose a hole
    const Vector3 n = Vector3::UnitZ();
    for (int fi = 0; fi < 2; ++fi) {
      const Vector3 fd = Eigen::AngleAxisd((fi == 0 ? 0.5 : -0.5) * open, n) * dir;
      const Vector3 fb = tip + 0.08 * dir + (fi == 0 ? 1 : -1) * 0.015 * n.cross(dir);
      s.primitives.push_back(round_cone(fb, fb + 0.11 * fd, 0.025, 0.016, none(), none(), 0.01));
    }
  }
  return s;
}

inline ImplicitSurface pliers_solid(Rng& rng) {
  ImplicitSurface s;
  const double open = rng.uniform(0.0, 0.55), hl = rng.uniform(0.5, 0.62), jl = rng.uniform(0.18, 0.26);
  const double bow = rng.uniform(0.05, 0.2);
  add_ball(s, Vector3(0, 0, 0), Vector3(0.05, 0.05, 0.035), 0.015);  // pivot
  for (int k = 0; k < 2; ++k) {
    const double sg = k == 0 ? 1 : -1;
    const double z = sg * 0.012;
    // Each half: a jaw forward on one side and a handle backwards on the other (they cross).
    const Vector3 jd = rot_z(sg * open / 2) * Vector3::UnitX();
    s.primitives.push_back(
        round_cone(Vector3(0, 0, z), Vector3(0, 0, z) + jl * jd, 0.035, 0.018, none(), none(), 0.01));
    const Vector3 hd = rot_z(sg * open / 2) * -Vector3::UnitX();
    const auto pts = limb(Vector3(0, 0, z), hd, Vector3(0, 0, sg), {hl * 0.35, hl * 0.35, hl * 0.3},
                          {0.0, -sg * bow, sg * bow * 0.5});
    add_tube(s, pts, {0.03, 0.026, 0.028, 0.03}, 0.01);
  }
  return s;
}

inline ImplicitSurface spectacles_solid(Rng& rng) {
  ImplicitSurface s;
  const double lr = rng.uniform(0.14, 0.18), lh = lr * rng.uniform(0.7, 1.0), gap = rng.uniform(0.06, 0.1);
  const double cy = lr + gap / 2;
  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1 : -1;
    add_ball(s, Vector3(0, sg * cy, 0), Vector3(0.022, lr, lh), 0.01);  // lens with its rim
    // Temple: hinge at the outer edge, arm back (+ folding towards the other lens), tip bent down.
    const double fold = rng.uniform(0.0, 1.2);
    const Vector3 hinge(-0.01, sg * (2 * cy - 0.01), lh * 0.3);
    const Vector3 back = rot_z(-sg * fold) * -Vector3::UnitX();
    const double L = rng.uniform(0.5, 0.6);
    const Vector3 bend_pt = hinge + L * 0.75 * back;
    const Vector3 tip = bend_pt + L * 0.25 * (back + Vector3(0, 0, -1.2)).normalized();
    s.primitives.push_back(
        round_cone(Vector3(0, sg * (2 * cy - 0.03), lh * 0.3), hinge, 0.02, 0.018, none(), none(), 0.008));
    s.primitives.push_back(round_cone(hinge, bend_pt, 0.018, 0.017, none(), none(), 0.008));
    s.primitives.push_back(round_cone(bend_pt, tip, 0.017, 0.016, none(), none(), 0.008));
  }
  // Bridge, arched.
  const double arch = rng.uniform(0.02, 0.06);
  add_tube(s,
           {Vector3(0, cy - lr * 0.8, lh * 0.3), Vector3(0.01, 0, lh * 0.3 + arch),
            Vector3(0, -(cy - lr * 0.8), lh * 0.3)},
           {0.02, 0.018, 0.02}, 0.008);
  return s;
}

inline ImplicitSurface snake_solid(Rng& rng) {
  ImplicitSurface s;
  const int n = 36;
  const double L = rng.uniform(1.6, 2.2), amp = rng.uniform(0.08, 0.22), waves = rng.uniform(1.0, 2.2);
  const double coil = rng.uniform(0.0, 1.0), r0 = rng.uniform(0.035, 0.045), lift = rng.uniform(0.0, 0.25);
  std::vector<Vector3> pts;
  std::vector<double> r;
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n;
    // A sine wave along a path that curls (coil) into a spiral towards the tail.
    const double ang = coil * 3.0 * u * u;
    const double rad = L * (1 - 0.5 * coil * u) / (1 + coil * 2.5);
    const Vector3 base =
        coil > 0.05 ? Vector3(rad * std::sin(ang) / std::max(ang, 1e-9) * ang, rad * (1 - std::cos(ang)), 0)
                    : Vector3(L * u, 0, 0);
    const Vector3 p = (coil > 0.05 ? Vector3(L * u * (1 - 0.3 * coil), 0, 0) +
                                         (base - Vector3(L * u * (1 - 0.3 * coil), 0, 0))
                                   : base) +
                      Vector3(0, amp * std::sin(2 * M_PI * waves * u), lift * std::exp(-20 * u));
    pts.push_back(p);
    r.push_back(r0 * (u < 0.1 ? 0.8 + 2 * u : 1.0) * (1 - 0.6 * std::pow(u, 1.6)));
  }
  add_tube(s, pts, r, 0.01);
  const Vector3 hd = (pts[0] - pts[1]).normalized();
  add_ball(s, pts[0] + 0.03 * hd, Vector3(0.07, 0.045, 0.03), 0.02, rotation_from_x(hd));
  return s;
}

inline ImplicitSurface teddy_solid(Rng& rng) {
  ImplicitSurface s;
  const double b = rng.uniform(0.2, 0.26), h = rng.uniform(0.15, 0.19);
  add_ball(s, Vector3(0, 0, 0.35), Vector3(b * 0.85, b, b * 1.2), 0.05);  // belly
  const double nod = rng.uniform(-0.3, 0.3), turn = rng.uniform(-0.5, 0.5);
  const Vector3 hc(0.02, 0, 0.35 + b * 1.2 + h * 0.8);
  add_ball(s, hc, Vector3::Constant(h), 0.05);
  const Eigen::Matrix3d hr = rot_z(turn) * rot_y(nod);
  add_ball(s, hc + hr * Vector3(h * 0.9, 0, -h * 0.25), Vector3(h * 0.45, h * 0.4, h * 0.33), 0.03);  // snout
  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1 : -1;
    add_ball(s, hc + hr * Vector3(0, sg * h * 0.7, h * 0.75), Vector3(h * 0.2, h * 0.32, h * 0.32),
             0.03);  // ears
    const double up = rng.uniform(0.15, 1.3), fwd = rng.uniform(-0.2, 0.6);
    const Vector3 sh(0, sg * b * 0.85, 0.35 + b * 0.8);
    const Vector3 ad = (rot_x(-sg * (0.6 + up)) * rot_y(-fwd) * -Vector3::UnitZ()).normalized();
    s.primitives.push_back(round_cone(sh, sh + 0.2 * ad, 0.07, 0.06, none(), none(), 0.03));  // arm
    const double lf = rng.uniform(0.3, 1.5), la = rng.uniform(0.1, 0.5);
    const Vector3 hp(0.02, sg * b * 0.55, 0.35 - b * 0.8);
    const Vector3 ld = (rot_x(-sg * la) * rot_y(-lf) * -Vector3::UnitZ()).normalized();
    s.primitives.push_back(round_cone(hp, hp + 0.2 * ld, 0.085, 0.075, none(), none(), 0.03));  // leg
    add_ball(s, hp + 0.24 * ld + Vector3(0.03, 0, 0), Vector3(0.08, 0.07, 0.06), 0.02);         // foot
  }
  return s;
}

inline ImplicitSurface shape_solid(ShapeClass c, Rng& rng) {
  switch (c) {
    case ShapeClass::human:
      return human_solid(rng);
    case ShapeClass::hand:
      return hand_solid(rng);
    case ShapeClass::octopus:
      return octopus_solid(rng);
    case ShapeClass::spider:
      return spider_solid(rng);
    case ShapeClass::ant:
      return ant_solid(rng);
    case ShapeClass::crab:
      return crab_solid(rng);
    case ShapeClass::pliers:
      return pliers_solid(rng);
    case ShapeClass::spectacles:
      return spectacles_solid(rng);
    case ShapeClass::snake:
      return snake_solid(rng);
    case ShapeClass::teddy:
      break;
  }
  return teddy_solid(rng);
}

/// Thinnest feature of each class (grid cells are a fraction of it).
inline double thinnest(ShapeClass c) {
  switch (c) {
    case ShapeClass::human:
      return 0.022;
    case ShapeClass::hand:
      return 0.024;
    case ShapeClass::teddy:
      return 0.05;
    default:
      break;
  }
  return 0.016;
}

}  // namespace detail

/// Instance `k` of class `c`.
/// \throws InvalidArgument for k < 0 or vertices < 100; NumericalError if no genus-0 draw was
///         found within max_attempts (does not happen with the shipped classes and defaults).
inline ShapeInstance make_shape(ShapeClass c, int k, const ShapeOptions& opt = {}) {
  if (k < 0) throw InvalidArgument("make_shape: instance must be non-negative");
  if (opt.vertices < 100) throw InvalidArgument("make_shape: vertices must be at least 100");
  if (!(opt.cell_scale > 0)) throw InvalidArgument("make_shape: cell_scale must be positive");
  ShapeInstance out;
  out.cls = c;
  out.instance = k;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%02d", to_string(c), k);
  out.name = buf;
  const std::uint64_t base = derive_seed(
      opt.seed, static_cast<std::uint64_t>(static_cast<int>(c)) * 100003u + static_cast<std::uint64_t>(k));
  for (int attempt = 0; attempt < std::max(1, opt.max_attempts); ++attempt) {
    Rng rng(derive_seed(base, static_cast<std::uint64_t>(attempt)));
    const ImplicitSurface solid = detail::shape_solid(c, rng);
    // Reject touching parts on the raw marching output (cheap), before decimating.
    PolygonizeOptions po;
    po.cell = 0.6 * detail::thinnest(c) * opt.cell_scale;
    EigenMesh raw = polygonize(solid, po);
    const SurfaceTopology t = surface_topology(raw);
    if (!t.is_sphere()) continue;
    DecimateOptions d;
    d.target_vertices = opt.vertices;
    EigenMesh m = decimate(raw, d);
    relax_on_surface(m, solid, 4, 0.5);
    for (Index v = 0; v < num_vertices(m); ++v)
      m.V.row(v) = project_to_surface(solid, m.V.row(v).transpose()).transpose();
    if (!surface_topology(m).is_sphere()) continue;  // decimation keeps topology; belt and braces
    // Centre horizontally, rest on z = 0 for humans; others centred at the origin.
    const Box3 b = bounds_of(m);
    Vector3 shift = -0.5 * (b.lo + b.hi);
    if (c == ShapeClass::human) shift.z() = -b.lo.z();
    m.V.rowwise() += shift.transpose();
    out.mesh = std::move(m);
    out.attempts = attempt + 1;
    return out;
  }
  throw NumericalError(std::string("make_shape: no genus-0 instance of ") + to_string(c) + " found");
}

}  // namespace descry::synth
