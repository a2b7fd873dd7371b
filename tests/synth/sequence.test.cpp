// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>
#include <descry/synth/topology.hpp>
#include <limits>
#include <vector>

#include "support/synth_models.hpp"

using namespace descry;
using namespace descry::synth;
using namespace descry::test;

TEST_SUITE("synth") {
  TEST_CASE("corresponded frames: same vertices and faces, closed genus-0, on the ground") {
    for (int who : sanitized ? std::vector<int>{1} : std::vector<int>{1, 3}) {
      const PersonModel& m = model(who);
      const SurfaceTopology t0 = surface_topology(m.rest_mesh);
      REQUIRE(t0.is_sphere());
      for (auto motion : {"walk", "run", "faint", "vogue"}) {
        CAPTURE(who);
        CAPTURE(motion);
        const Sequence s = make_sequence(m, motion, {.frames = 6});
        REQUIRE(s.frames.size() == 6);
        CHECK(s.joints.size() == 6);
        for (const EigenMesh& f : s.frames) {
          CHECK(num_vertices(f) == num_vertices(m.rest_mesh));
          CHECK(f.F == m.rest_mesh.F);
          CHECK(f.V.allFinite());
          CHECK(f.V.col(2).minCoeff() > -1e-9);
          CHECK(f.V.col(2).minCoeff() < 0.1);
        }
        CHECK(surface_topology(s.frames[3]).is_sphere());
      }
    }
  }

  TEST_CASE("unstructured frames: own connectivity and vertex count, still closed; ground truth kept") {
    const PersonModel& m = model(4);
    SequenceOptions o;
    // Every unstructured frame is polygonised anew (~15 s each under ASan at the finer cell).
    o.frames = sanitized ? 2 : 3;
    o.unstructured = true;
    o.noise = 0.002;
    o.mesh.max_cell = sanitized ? 0.05 : 0.03;
    o.mesh.oversampling = 1;
    o.mesh.relax_iterations = 1;
    const Sequence s = make_sequence(m, "walk", o);
    REQUIRE(s.frames.size() == std::size_t(o.frames));
    CHECK(s.corresponded.size() == std::size_t(o.frames));
    bool any_differs = false;
    for (const EigenMesh& f : s.frames) {
      const SurfaceTopology t = surface_topology(f);
      CHECK(t.closed_manifold());
      any_differs = any_differs || num_vertices(f) != num_vertices(m.rest_mesh) || f.F != m.rest_mesh.F;
    }
    CHECK(any_differs);
    CHECK((num_vertices(s.frames[0]) != num_vertices(s.frames[1]) || s.frames[0].F != s.frames[1].F));
    // Same seed, same frames.
    const Sequence s2 = make_sequence(m, "walk", o);
    CHECK(s2.frames[1].V == s.frames[1].V);
  }
}
