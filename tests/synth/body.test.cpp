// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <set>
#include <string>
#include <vector>
#include <descry/synth/body.hpp>
#include <descry/synth/remesh.hpp>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("fourteen distinct, deterministic people of 1.6-1.9 m") {
    std::set<std::string> names;
    int women = 0, skirts = 0, baggy = 0, hair = 0;
    for (int i = 0; i < person_count; ++i) {
      const Person p = person(i), q = person(i);
      CHECK(p.name == q.name);
      CHECK(p.leg_scale == q.leg_scale);
      CHECK(p.height >= 1.6);
      CHECK(p.height <= 1.9);
      names.insert(p.name);
      women += p.gender == Gender::female;
      skirts += p.lower == LowerGarment::skirt || p.lower == LowerGarment::long_dress;
      baggy += p.lower == LowerGarment::baggy_trousers;
      hair += p.long_hair;
    }
    CHECK(names.size() == person_count);
    CHECK(women == 7);
    CHECK(skirts >= 2);
    CHECK(baggy >= 2);
    CHECK(hair >= 3);
    CHECK_THROWS_AS(person(person_count), InvalidArgument);
    CHECK_THROWS_AS(person(-1), InvalidArgument);
  }

  TEST_CASE("skeleton: zero pose on the ground, FK of the zero pose is the rest") {
    const Body b = make_body(person(0));
    const auto J = joint_positions(b.skeleton, zero_pose(b.skeleton));
    for (int j = 0; j < joint_count; ++j) CHECK((J[j] - b.skeleton.rest[j]).norm() < 1e-12);
    CHECK(b.skeleton.rest[head].z() < b.person.height);
    CHECK(b.skeleton.rest[l_shoulder].y() > 0);  // left is +Y
    CHECK(b.skeleton.rest[l_foot].x() > b.skeleton.rest[l_ankle].x());  // facing +X
    // The solid reaches the ground and the head top at the person's height.
    const Box3 box = b.solid.bounds();
    CHECK(b.solid.value(Vector3(b.skeleton.rest[l_ankle].x() + 0.05, b.skeleton.rest[l_ankle].y(), 0.0)) ==
          doctest::Approx(0.0).epsilon(0.01).scale(1.0));
    CHECK(box.hi.z() == doctest::Approx(b.person.height).epsilon(0.03));
  }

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
