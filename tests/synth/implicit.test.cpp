// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/synth/implicit.hpp>
#include <vector>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("primitive distances: exact for spheres, capsules, cones and a flat cylinder") {
    const Vector3 o = Vector3::Zero();
    // a == b: a sphere of radius 0.5.
    CHECK(round_cone_distance(Vector3(2, 0, 0), o, o, 0.5, 0.5) == doctest::Approx(1.5));
    // Capsule along x from -1 to 1, radius 0.5: side, cap and inside.
    const Vector3 a(-1, 0, 0), b(1, 0, 0);
    CHECK(round_cone_distance(Vector3(0.3, 2, 0), a, b, 0.5, 0.5) == doctest::Approx(1.5));
    CHECK(round_cone_distance(Vector3(3, 0, 0), a, b, 0.5, 0.5) == doctest::Approx(1.5));
    CHECK(round_cone_distance(Vector3(0, 0.1, 0), a, b, 0.5, 0.5) == doctest::Approx(-0.4));
    // One sphere inside the other: the larger one.
    CHECK(round_cone_distance(Vector3(0, 3, 0), o, Vector3(0.1, 0, 0), 1.0, 0.2) == doctest::Approx(2.0));
    // Capped cone with no rounding: a cylinder of radius 1 and height 2 along +Z.
    const Vector3 top(0, 0, 2);
    CHECK(capped_cone_distance(Vector3(3, 0, 1), o, top, 1, 1, 0) == doctest::Approx(2.0));
    CHECK(capped_cone_distance(Vector3(0, 0, 5), o, top, 1, 1, 0) == doctest::Approx(3.0));
    CHECK(capped_cone_distance(Vector3(0, 0, 1.8), o, top, 1, 1, 0) == doctest::Approx(-0.2));
    CHECK(capped_cone_distance(Vector3(4, 0, 6), o, top, 1, 1, 0) == doctest::Approx(5.0));  // from the rim
    // Ellipsoid: zero on the surface, negative inside, the radius at the centre.
    const Vector3 radii(2, 1, 0.5);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    for (const Vector3& p : {Vector3(2, 0, 0), Vector3(0, -1, 0), Vector3(0, 0, 0.5)})
      CHECK(std::abs(ellipsoid_distance(p, o, radii, I)) < 1e-15);
    CHECK(ellipsoid_distance(Vector3(0.5, 0, 0), o, radii, I) < 0);
    CHECK(ellipsoid_distance(o, o, radii, I) == -0.5);
    CHECK(ellipsoid_distance(Vector3(0, 0, 3), o, radii, I) > 0);
    // Rotated axes: the long axis along y.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(std::acos(-1.0) / 2, Vector3::UnitZ()).toRotationMatrix();
    CHECK(std::abs(ellipsoid_distance(Vector3(0, 2, 0), o, radii, R)) < 1e-12);
  }

  TEST_CASE("smooth_min, Box3 and the smooth union of an ImplicitSurface") {
    CHECK(smooth_min(1.0, 3.0, 0.5) == 1.0);                   // |a - b| >= k: the plain minimum
    CHECK(smooth_min(1.0, 1.0, 0.4) == doctest::Approx(0.9));  // min - k/4 at a tie
    CHECK(smooth_min(2.0, 1.0, 0.0) == 1.0);
    Box3 box;
    CHECK(box.empty());
    box.extend(Vector3(0, 0, 0));
    box.extend(Vector3(1, 2, 3));
    CHECK(!box.empty());
    CHECK(box.distance(Vector3(0.5, 1, 1)) == 0.0);
    CHECK(box.distance(Vector3(4, 6, 3)) == doctest::Approx(5.0));

    ImplicitSurface s;
    s.primitives.push_back(round_cone(Vector3::Zero(), Vector3::Zero(), 1, 1, {}, {}, 0.1));
    s.primitives.push_back(round_cone(Vector3(5, 0, 0), Vector3(5, 0, 0), 1, 1, {}, {}, 0.1));
    CHECK(s.value(Vector3(0, 0, 3)) == doctest::Approx(2.0));
    CHECK(s.value(Vector3(5, 0, -1.5)) == doctest::Approx(0.5));
    CHECK(s.value(Vector3(2.5, 0, 0)) == doctest::Approx(1.5 - 0.1 / 4));  // a tie: min - k/4
    CHECK((s.gradient(Vector3(0, 0, 3)) - Vector3::UnitZ()).norm() < 1e-6);
    const Box3 bb = s.bounds();
    CHECK((bb.lo - Vector3(-1, -1, -1)).norm() < 1e-15);
    CHECK((bb.hi - Vector3(6, 1, 1)).norm() < 1e-15);
    CHECK(std::isinf(ImplicitSurface{}.value(Vector3::Zero())));
  }

  TEST_CASE("posed: ends follow their joints, blended attachments average them") {
    std::vector<Eigen::Affine3d> M(2, Eigen::Affine3d::Identity());
    M[1].translate(Vector3(0, 0, 2));
    ImplicitSurface s;
    s.primitives.push_back(round_cone(Vector3(0, 0, 0), Vector3(1, 0, 0), 0.2, 0.1, Attachment::rigid(0),
                                      Attachment::blend(0, 0.5, 1, 0.5), 0.05));
    s.primitives.push_back(ellipsoid(Vector3(0, 1, 0), Vector3(0.3, 0.2, 0.1), Attachment::rigid(1), 0.05));
    const ImplicitSurface p = posed(s, M);
    CHECK(p.primitives[0].a == Vector3(0, 0, 0));
    CHECK((p.primitives[0].b - Vector3(1, 0, 1)).norm() < 1e-15);
    CHECK((p.primitives[1].a - Vector3(0, 1, 2)).norm() < 1e-15);
    CHECK(p.primitives[1].axes == Eigen::Matrix3d::Identity());
    CHECK(p.primitives[0].ra == 0.2);
  }
}
