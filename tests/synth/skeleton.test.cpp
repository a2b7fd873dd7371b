// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/synth/body.hpp>
#include <descry/synth/skeleton.hpp>
#include <limits>
#include <vector>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("skeleton: zero pose on the ground, FK of the zero pose is the rest") {
    const Body b = make_body(person(0));
    const auto J = joint_positions(b.skeleton, zero_pose(b.skeleton));
    for (int j = 0; j < joint_count; ++j) CHECK((J[j] - b.skeleton.rest[j]).norm() < 1e-12);
    CHECK(b.skeleton.rest[head].z() < b.person.height);
    CHECK(b.skeleton.rest[l_shoulder].y() > 0);                         // left is +Y
    CHECK(b.skeleton.rest[l_foot].x() > b.skeleton.rest[l_ankle].x());  // facing +X
    // The solid reaches the ground and the head top at the person's height.
    const Box3 box = b.solid.bounds();
    CHECK(b.solid.value(Vector3(b.skeleton.rest[l_ankle].x() + 0.05, b.skeleton.rest[l_ankle].y(), 0.0)) ==
          doctest::Approx(0.0).epsilon(0.01).scale(1.0));
    CHECK(box.hi.z() == doctest::Approx(b.person.height).epsilon(0.03));
  }
}
