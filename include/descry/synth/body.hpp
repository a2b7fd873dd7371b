// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Parametric people: height, build (slim..heavy), gender-typical proportions and clothing that
/// changes the silhouette (skirt, long dress, baggy trousers, long hair as a solid), turned into
/// a skeleton plus a smooth implicit body of limb primitives around it.
///
/// `person(i)` gives the 14 people of the synthetic database (numbered from 0, deterministic);
/// `make_body(person)` the skeleton, the zero-pose solid and the rest pose (an A-pose with the
/// arms and legs apart, so the rest surface is a sphere topologically: no handles, one component).

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "descry/core/error.hpp"
#include "descry/synth/implicit.hpp"
#include "descry/synth/random.hpp"
#include "descry/synth/skeleton.hpp"

namespace descry::synth {

enum class Gender { female, male };
/// What covers the legs.
enum class LowerGarment { trousers, baggy_trousers, skirt, long_dress };

inline const char* to_string(Gender g) { return g == Gender::female ? "female" : "male"; }
inline const char* to_string(LowerGarment c) {
  switch (c) {
    case LowerGarment::trousers:
      return "trousers";
    case LowerGarment::baggy_trousers:
      return "baggy-trousers";
    case LowerGarment::skirt:
      return "skirt";
    case LowerGarment::long_dress:
      return "long-dress";
  }
  return "?";
}

/// Parameters of one synthetic person.
struct Person {
  std::string name;  ///< short identifier, e.g. "p03-f-dress"
  Gender gender = Gender::male;
  double height = 1.75;    ///< metres, 1.6 .. 1.9
  double build = 0.5;      ///< 0 slim .. 1 heavy (scales girths)
  double leg_scale = 1.0;  ///< relative leg length
  double arm_scale = 1.0;  ///< relative arm length
  LowerGarment lower = LowerGarment::trousers;
  bool long_hair = false;  ///< a solid mass of hair down the back
  std::uint64_t seed = 0;  ///< seed of the small random variations
};

/// Number of predefined people.
inline constexpr int person_count = 14;

/// The i-th person of the database, i in [0, 14).
/// \throws InvalidArgument for i outside [0, person_count).
inline Person person(int i) {
  if (i < 0 || i >= person_count)
    throw InvalidArgument("person: index " + std::to_string(i) + " outside [0, " +
                          std::to_string(person_count) + ")");
  struct Row {
    Gender g;
    double h, b;
    LowerGarment c;
    bool hair;
  };
  using G = Gender;
  using C = LowerGarment;
  static constexpr Row rows[person_count] = {
      {G::male, 1.80, 0.50, C::trousers, false},       {G::female, 1.65, 0.30, C::skirt, true},
      {G::male, 1.88, 0.15, C::baggy_trousers, false}, {G::female, 1.70, 0.60, C::long_dress, true},
      {G::male, 1.72, 0.95, C::trousers, false},       {G::female, 1.60, 0.10, C::trousers, true},
      {G::male, 1.76, 0.40, C::baggy_trousers, true},  {G::female, 1.75, 0.50, C::skirt, false},
      {G::male, 1.84, 0.70, C::trousers, false},       {G::female, 1.68, 0.85, C::baggy_trousers, false},
      {G::male, 1.66, 0.30, C::trousers, true},        {G::female, 1.78, 0.40, C::long_dress, false},
      {G::male, 1.90, 0.60, C::baggy_trousers, false}, {G::female, 1.62, 0.50, C::trousers, true}};
  const Row& r = rows[i];
  Person p;
  p.gender = r.g;
  p.height = r.h;
  p.build = r.b;
  p.lower = r.c;
  p.long_hair = r.hair;
  p.seed = derive_seed(0x5EED'0000'0000'0007ull, static_cast<std::uint64_t>(i));
  Rng rng(p.seed);
  p.leg_scale = rng.uniform(0.97, 1.03);
  p.arm_scale = rng.uniform(0.97, 1.03);
  char buf[64];
  std::snprintf(buf, sizeof buf, "p%02d-%c-%s%s", i, r.g == G::female ? 'f' : 'm', to_string(r.c),
                r.hair ? "-longhair" : "");
  p.name = buf;
  return p;
}

/// Body part labels of the primitives (used to colour pictures and by the skinning rules).
enum BodyPart : int {
  part_torso = 0,
  part_head,
  part_hair,
  part_arm,
  part_hand,
  part_leg,
  part_foot,
  part_skirt
};

/// A person ready to pose: skeleton, zero-pose solid and the rest pose the mesh is built in.
struct Body {
  Person person;
  Skeleton skeleton;
  ImplicitSurface solid;  ///< in the zero pose (arms down); pose it with `posed()`
  Pose rest_pose;         ///< A-pose: arms 40-45 degrees out, legs a little apart
};

/// The rest (A-) pose of a skeleton: arms abducted, legs slightly apart, feet on the ground.
inline Pose rest_pose(const Skeleton& s, double arm_abduction = 0.75, double leg_abduction = 0.07) {
  Pose p = zero_pose(s);
  p.angles[l_shoulder].x() = arm_abduction;
  p.angles[r_shoulder].x() = -arm_abduction;
  p.angles[l_elbow].y() = -0.12;
  p.angles[r_elbow].y() = -0.12;
  p.angles[l_hip].x() = leg_abduction;
  p.angles[r_hip].x() = -leg_abduction;
  p.angles[l_ankle].x() = -leg_abduction;  // soles stay flat
  p.angles[r_ankle].x() = leg_abduction;
  const auto J = joint_positions(s, p);
  p.root.z() += s.rest[l_ankle].z() - J[l_ankle].z();
  return p;
}

/// Builds skeleton and implicit body of a person.
/// \throws InvalidArgument for a height outside [1.0, 2.5] m or build outside [0, 1].
inline Body make_body(const Person& P) {
  if (!(P.height >= 1.0 && P.height <= 2.5))
    throw InvalidArgument("make_body: height must be in [1.0, 2.5] m");
  if (!(P.build >= 0.0 && P.build <= 1.0)) throw InvalidArgument("make_body: build must be in [0, 1]");
  const bool fem = P.gender == Gender::female;
  const double H = P.height, b = P.build;
  SkeletonDimensions dim;
  dim.height = H;
  dim.shoulder_half_width = (fem ? 0.110 : 0.124) + 0.008 * b;
  dim.hip_half_width = (fem ? 0.054 : 0.048) + 0.006 * b;
  dim.leg_scale = P.leg_scale;
  dim.arm_scale = P.arm_scale;
  Body body;
  body.person = P;
  body.skeleton = make_skeleton(dim);
  const auto& J = body.skeleton.rest;
  const double g = 0.82 + 0.5 * b;  // girth scale
  const double gl = std::sqrt(g);   // limbs grow less than the trunk
  auto R = Attachment::rigid;
  auto& prims = body.solid.primitives;
  const double kt = 0.022 * H, kl = 0.010 * H, ke = 0.006 * H;  // blend radii: trunk, limbs, extremities
  auto off = [&](int j, double x, double y, double z) { return Vector3(J[j] + H * Vector3(x, y, z)); };

  // Trunk.
  prims.push_back(ellipsoid(off(pelvis, -0.006, 0, -0.012),
                            H * Vector3(0.074 * g, (fem ? 0.100 : 0.090) * gl, 0.072), R(pelvis), kt,
                            part_leg));  // hips: covered by the lower garment
  prims.push_back(ellipsoid(off(spine, 0.004 + 0.018 * b, 0, 0.0), H * Vector3(0.064 * g, 0.082 * gl, 0.075),
                            R(spine), kt, part_torso));
  prims.push_back(ellipsoid(off(chest, 0.002, 0, 0.022),
                            H * Vector3(0.070 * g, (fem ? 0.098 : 0.110) * gl, 0.092), R(chest), kt,
                            part_torso));
  if (fem)
    for (double y : {1.0, -1.0})
      prims.push_back(ellipsoid(off(chest, 0.052 * g, 0.042 * y, 0.004),
                                H * Vector3(0.030, 0.032, 0.030) * (0.85 + 0.35 * b), R(chest), ke,
                                part_torso));
  for (int s : {l_shoulder, r_shoulder})
    prims.push_back(round_cone(off(neck, 0, 0, -0.035), J[s] + H * Vector3(0, 0, 0.004), 0.046 * H * gl,
                               0.036 * H * gl, R(chest), R(chest), kt, part_torso));
  // Neck and head.
  prims.push_back(round_cone(off(neck, 0, 0, -0.01), off(head, 0.004, 0, 0.02),
                             (fem ? 0.030 : 0.034) * H * gl, (fem ? 0.028 : 0.031) * H, R(neck), R(neck), kl,
                             part_head));
  prims.push_back(
      ellipsoid(off(head, 0.010, 0, 0.064), H * Vector3(0.058, 0.048, 0.068), R(head), kl, part_head));
  prims.push_back(
      ellipsoid(off(head, 0.038, 0, 0.030), H * Vector3(0.030, 0.034, 0.036), R(head), ke, part_head));
  if (P.long_hair)
    prims.push_back(round_cone(off(head, -0.030, 0, 0.085), off(neck, -0.040, 0, -0.075), 0.050 * H,
                               0.036 * H, R(head), Attachment::blend(neck, 0.5, chest, 0.5), kl, part_hair));
  // Arms and hands.
  for (int side = 0; side < 2; ++side) {
    const int o = side == 0 ? 0 : 4;
    const int sh = l_shoulder + o, el = l_elbow + o, wr = l_wrist + o, ha = l_hand + o;
    prims.push_back(
        round_cone(J[sh], J[el], (fem ? 0.026 : 0.030) * H * gl, 0.021 * H * gl, R(sh), R(sh), kl, part_arm));
    prims.push_back(round_cone(J[el], J[wr], 0.020 * H * gl, 0.0150 * H, R(el), R(el), kl, part_arm));
    const double ys = side == 0 ? 1.0 : -1.0;
    prims.push_back(ellipsoid(J[wr] + 0.45 * (J[ha] - J[wr]) + H * Vector3(0.002, -0.004 * ys, 0),
                              H * Vector3(0.026, 0.0135, 0.052), R(wr), ke, part_hand));
  }
  // Legs and feet (garments change the girth and the ankles).
  const bool baggy = P.lower == LowerGarment::baggy_trousers;
  for (int side = 0; side < 2; ++side) {
    const int o = side == 0 ? 0 : 4;
    const int hp = l_hip + o, kn = l_knee + o, an = l_ankle + o, ft = l_foot + o;
    const double thigh_top = (fem ? 0.060 : 0.056) * H * gl * (baggy ? 1.12 : 1.0);
    const double knee_r = 0.034 * H * gl * (baggy ? 1.30 : 1.0);
    prims.push_back(
        round_cone(J[hp] + H * Vector3(0, 0, 0.01), J[kn], thigh_top, knee_r, R(hp), R(hp), kl, part_leg));
    if (baggy) {
      prims.push_back(
          round_cone(J[kn], J[an] + H * Vector3(0, 0, 0.008), knee_r, 0.040 * H, R(kn), R(kn), kl, part_leg));
    } else {
      prims.push_back(round_cone(J[kn], J[an], 0.031 * H * gl, 0.019 * H, R(kn), R(kn), kl, part_leg));
      prims.push_back(ellipsoid(J[kn] + 0.30 * (J[an] - J[kn]) + H * Vector3(-0.012, 0, 0),
                                H * Vector3(0.030 * gl, 0.028 * gl, 0.075), R(kn), kl, part_leg));
    }
    prims.push_back(round_cone(off(an, -0.024, 0, -0.020),
                               Vector3(J[ft].x() - 0.016 * H, J[ft].y(), 0.012 * H), 0.020 * H, 0.012 * H,
                               R(an), R(an), ke, part_foot));
    prims.push_back(
        ellipsoid(off(an, 0.060, 0, -0.025), H * Vector3(0.048, 0.026, 0.017), R(an), ke, part_foot));
  }
  // Skirt and dress: a flat-ended cone from the waist; its hem follows the mean of the thighs.
  if (P.lower == LowerGarment::skirt || P.lower == LowerGarment::long_dress) {
    const bool dress = P.lower == LowerGarment::long_dress;
    const double hem_z = dress ? 0.17 * H : 0.34 * H;
    const Vector3 top = off(pelvis, -0.006, 0, 0.05);
    const Vector3 hem(top.x() + 0.005 * H, 0.0, hem_z);
    prims.push_back(capped_cone(top, hem, 0.085 * H * g, (dress ? 0.20 : 0.165) * H, 0.012 * H, R(pelvis),
                                Attachment::blend(l_hip, 0.5, r_hip, 0.5), kt, part_skirt));
  }
  body.rest_pose = rest_pose(body.skeleton);
  return body;
}

}  // namespace descry::synth
