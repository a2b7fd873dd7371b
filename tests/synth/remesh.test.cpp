// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/synth/body.hpp>
#include <descry/synth/remesh.hpp>
#include <descry/synth/topology.hpp>
#include <limits>
#include <vector>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("rest bodies are closed genus-0 single-component surfaces with the target vertex count") {
#if defined(__SANITIZE_ADDRESS__)
    const std::vector<int> who = {1, 6};  // skirt + long hair, baggy + long hair
#else
    const std::vector<int> who = {0, 1, 3, 6, 9};
#endif
    for (int i : who) {
      CAPTURE(i);
      const Body b = make_body(person(i));
      const ImplicitSurface s = posed(b.solid, bone_transforms(b.skeleton, b.rest_pose));
      SurfaceMeshOptions so;
      so.target_vertices = 300;
      so.max_cell = 0.025;
      so.oversampling = 1;
      so.relax_iterations = 1;
      const EigenMesh m = surface_mesh(s, so);
      const SurfaceTopology t = surface_topology(m);
      CHECK(t.closed_manifold());
      CHECK(t.boundary_edges == 0);
      CHECK(t.nonmanifold_edges == 0);
      CHECK(t.misoriented_edges == 0);
      CHECK(t.components == 1);
      CHECK(t.vertices - t.edges + t.faces == 2);
      CHECK(t.genus() == 0);
      CHECK(num_vertices(m) == 300);
      CHECK(num_faces(m) == 2 * 300 - 4);
      // Vertices lie on the implicit surface.
      double worst = 0;
      for (Index v = 0; v < num_vertices(m); ++v) worst = std::max(worst, std::abs(s.value(position(m, v))));
      CHECK(worst < 0.002);
    }
  }
}
