// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/synth/sequence.hpp>
#include <descry/synth/skinning.hpp>
#include <limits>
#include <vector>

#include "support/synth_models.hpp"

using namespace descry;
using namespace descry::synth;
using namespace descry::test;

TEST_SUITE("synth") {
  TEST_CASE("skinning weights: convex, and the rest pose reproduces the rest mesh") {
    const PersonModel& m = model(0);
    for (Index v = 0; v < num_vertices(m.rest_mesh); ++v) {
      CHECK(m.weights.weights.row(v).sum() == doctest::Approx(1.0));
      CHECK(m.weights.weights.row(v).minCoeff() >= 0.0);
    }
    const VertexMatrix V =
        skin(m.rest_mesh.V, m.weights, rest_to_pose(m.body.skeleton, m.body.rest_pose, m.body.rest_pose));
    CHECK((V - m.rest_mesh.V).cwiseAbs().maxCoeff() < 1e-12);
    // Hands follow the wrists: vertices mostly weighted to l_wrist move with it.
    const Sequence s = make_sequence(m, "shoot", {.frames = 10});
    const auto& J = s.joints[5];
    for (Index v = 0; v < num_vertices(m.rest_mesh); ++v)
      if (m.weights.joints(v, 0) == l_wrist && m.weights.weights(v, 0) > 0.95)
        CHECK((s.frames[5].V.row(v).transpose() - J[l_wrist]).norm() < 0.2 * m.body.person.height);
  }
}
