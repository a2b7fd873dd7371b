// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/mesh/measures.hpp>
#include <descry/synth/decimate.hpp>
#include <descry/synth/topology.hpp>

#include "support/meshes.hpp"

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("decimate: exact vertex count, topology kept (sphere and torus), shape kept, deterministic") {
    const EigenMesh sphere = test::icosphere(3);  // 642 vertices
    const EigenMesh d = decimate(sphere, {.target_vertices = 200});
    CHECK(num_vertices(d) == 200);
    CHECK(num_faces(d) == 2 * 200 - 4);  // closed genus 0: F = 2V - 4
    const SurfaceTopology t = surface_topology(d);
    CHECK(t.is_sphere());
    // Vertices are a subset of the originals moved by QEM: still close to the unit sphere.
    for (Index v = 0; v < num_vertices(d); ++v) CHECK(std::abs(d.V.row(v).norm() - 1.0) < 0.05);
    CHECK(surface_area(d) == doctest::Approx(surface_area(sphere)).epsilon(0.05));
    CHECK(decimate(sphere, {.target_vertices = 200}).V == d.V);

    const EigenMesh torus = test::torus(32, 16);
    const EigenMesh dt = decimate(torus, {.target_vertices = 150});
    CHECK(num_vertices(dt) == 150);
    CHECK(surface_topology(dt).genus() == 1);
  }

  TEST_CASE("decimate: at or below the target the mesh is returned unchanged; a target below 4 throws") {
    const EigenMesh b = test::box();
    const EigenMesh same = decimate(b, {.target_vertices = 8});
    CHECK(same.V == b.V);
    CHECK(same.F == b.F);
    CHECK_THROWS_AS(decimate(b, {.target_vertices = 3}), InvalidArgument);
  }
}
