// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/synth/shapes.hpp>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("every benchmark class gives closed genus-0 single-component instances") {
    // Coarser grids than the benchmark default keep this fast; under ASan only the cheap classes.
#if defined(__SANITIZE_ADDRESS__)
    const std::vector<ShapeClass> classes = {ShapeClass::hand, ShapeClass::pliers, ShapeClass::spectacles,
                                             ShapeClass::snake, ShapeClass::teddy};
#else
    std::vector<ShapeClass> classes;
    for (int c = 0; c < shape_class_count; ++c) classes.push_back(static_cast<ShapeClass>(c));
#endif
    for (ShapeClass c : classes) {
      CAPTURE(to_string(c));
      const ShapeInstance s = make_shape(c, 0, {.vertices = 300, .cell_scale = 2.0});
      const SurfaceTopology t = surface_topology(s.mesh);
      CHECK(t.closed_manifold());
      CHECK(t.components == 1);
      CHECK(t.euler == 2);
      CHECK(t.genus() == 0);
      CHECK(num_vertices(s.mesh) == 300);
      CHECK(s.name == std::string(to_string(c)) + "_00");
      const Box3 b = bounds_of(s.mesh);
      const double ext = (b.hi - b.lo).maxCoeff();
      CHECK(ext > 0.3);
      CHECK(ext < 2.5);
    }
  }

  TEST_CASE("instances vary in pose and proportions and are reproducible") {
    const ShapeOptions o{.vertices = 200, .cell_scale = 2.0};
    const ShapeInstance a = make_shape(ShapeClass::pliers, 0, o), b = make_shape(ShapeClass::pliers, 1, o),
                        a2 = make_shape(ShapeClass::pliers, 0, o);
    CHECK(a.mesh.V == a2.mesh.V);
    CHECK(a.mesh.F == a2.mesh.F);
    const Box3 ba = bounds_of(a.mesh), bb = bounds_of(b.mesh);
    CHECK((ba.hi - ba.lo - (bb.hi - bb.lo)).norm() > 1e-3);
    // Another seed, another benchmark.
    const ShapeInstance c =
        make_shape(ShapeClass::pliers, 0, {.vertices = 200, .seed = 7, .cell_scale = 2.0});
    CHECK((bounds_of(c.mesh).hi - ba.hi).norm() > 1e-4);
    CHECK_THROWS_AS(make_shape(ShapeClass::snake, -1), InvalidArgument);
    CHECK_THROWS_AS(make_shape(ShapeClass::snake, 0, {.vertices = 10}), InvalidArgument);
  }
}
