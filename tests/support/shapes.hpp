// SPDX-License-Identifier: MPL-2.0
#pragma once
// Clean synthetic shapes with a known number of protrusions for the Spectral Reeb Graph tests:
// smooth unions of round cones (synth/implicit.hpp) polygonised by marching tetrahedra.

#include <cmath>
#include <descry/synth/implicit.hpp>
#include <descry/synth/polygonize.hpp>
#include <descry/synth/topology.hpp>
#include <numbers>

namespace descry::test {

inline EigenMesh polygonize_solid(const synth::ImplicitSurface& s, double cell) {
  synth::PolygonizeOptions o;
  o.cell = cell;
  return synth::largest_component(synth::polygonize(s, o));
}

inline synth::Primitive limb(const Vector3& a, const Vector3& b, double ra, double rb, double blend = 0.04) {
  const auto at = synth::Attachment::rigid(0);
  return synth::round_cone(a, b, ra, rb, at, at, blend);
}

/// A standing cartoon human in A-pose, +Z up, 1.8 m tall: head, two arms hanging at ~30 degrees,
/// two legs. Five protrusions: head, hands, feet.
inline EigenMesh humanoid(double cell = 0.03) {
  synth::ImplicitSurface s;
  s.primitives.push_back(limb({0, 0, 0.95}, {0, 0, 1.42}, 0.16, 0.14, 0.05));  // torso
  s.primitives.push_back(limb({0, 0, 1.50}, {0, 0, 1.66}, 0.10, 0.11, 0.05));  // neck + head
  for (double side : {-1.0, 1.0}) {
    s.primitives.push_back(limb({side * 0.10, 0, 0.95}, {side * 0.17, 0, 0.06}, 0.08, 0.055));  // leg
    s.primitives.push_back(limb({side * 0.20, 0, 1.38}, {side * 0.52, 0, 0.82}, 0.06, 0.045));  // arm
  }
  return polygonize_solid(s, cell);
}

/// A spider: a body along X (abdomen behind, cephalothorax and a protruding head in front, 1.9 m
/// long) and eight straight legs radiating out and down, four per side, of slightly different
/// lengths. Ten protrusions: eight feet and the two body ends.
inline EigenMesh spider(double cell = 0.03) {
  synth::ImplicitSurface s;
  s.primitives.push_back(limb({-0.95, 0, 0.50}, {0.0, 0, 0.45}, 0.10, 0.16, 0.05));  // abdomen
  s.primitives.push_back(limb({0.0, 0, 0.45}, {0.45, 0, 0.45}, 0.13, 0.08, 0.05));   // cephalothorax
  s.primitives.push_back(limb({0.45, 0, 0.45}, {0.90, 0, 0.50}, 0.08, 0.06, 0.03));  // head
  const double angles[4] = {-60, -20, 20, 60};
  for (double side : {-1.0, 1.0})
    for (int k = 0; k < 4; ++k) {
      const double a = angles[k] * std::numbers::pi / 180, len = 0.9 + 0.06 * k;
      const Vector3 base(0.12 * k - 0.15, side * 0.08, 0.45);
      const Vector3 tip = base + Vector3(len * std::sin(a), side * len * std::cos(a), -0.42);
      s.primitives.push_back(limb(base, tip, 0.045, 0.035, 0.03));
    }
  return polygonize_solid(s, cell);
}

/// A flat star ("octopus"): a central ball and `arms` arms in the XY plane at uneven angles and
/// lengths (so no symmetry makes eigenvalues degenerate).
inline EigenMesh star(int arms, double cell = 0.03) {
  synth::ImplicitSurface s;
  s.primitives.push_back(limb({0, 0, 0}, {0, 0, 0.05}, 0.22, 0.22, 0.05));
  for (int k = 0; k < arms; ++k) {
    const double a = 2 * std::numbers::pi * (k + 0.15 * std::sin(3.0 * k)) / arms,
                 len = 0.8 + 0.12 * ((k * 5) % 7) / 6.0;
    s.primitives.push_back(limb({0, 0, 0}, {len * std::cos(a), len * std::sin(a), 0.0}, 0.08, 0.05));
  }
  return polygonize_solid(s, cell);
}

}  // namespace descry::test
