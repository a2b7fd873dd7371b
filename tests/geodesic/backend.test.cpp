// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <array>
#include <descry/geodesic/backend.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <string>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("geodesic") {
  TEST_CASE("backend names parse and print") {
    for (const char* n : geodesic_method_names)
      CHECK(std::string(geodesic_method_name(parse_geodesic_method(n))) == n);
    CHECK(parse_geodesic_method("dijkstra") == GeodesicMethod::dijkstra);
    CHECK(parse_geodesic_method("heat") == GeodesicMethod::heat);
    CHECK(parse_geodesic_method("fmm") == GeodesicMethod::fmm);
    CHECK_THROWS_AS(parse_geodesic_method("Dijkstra"), InvalidArgument);
    try {
      parse_geodesic_method("mmp");
      FAIL("no throw");
    } catch (const InvalidArgument& e) {
      const std::string w = e.what();
      CHECK(w.find("mmp") != std::string::npos);
      CHECK(w.find("dijkstra, heat, fmm") != std::string::npos);
    }
  }

  TEST_CASE("visit_backend and AnyGeodesicBackend give the concrete backends' values") {
    const auto m = test::icosphere(2);
    const std::array<Index, 2> src{0, 9};
    const VertexField dj = DijkstraGeodesics(m).distance(src);
    const VertexField fm = FastMarchingGeodesics(m).distance(src);
    const VertexField ht = HeatMethod(m).distance(src);
    for (GeodesicMethod method : {GeodesicMethod::dijkstra, GeodesicMethod::heat, GeodesicMethod::fmm}) {
      CAPTURE(geodesic_method_name(method));
      const VertexField& expect =
          method == GeodesicMethod::dijkstra ? dj : (method == GeodesicMethod::heat ? ht : fm);
      const VertexField v = visit_backend(method, m, [&](const auto& b) { return b.distance(src); });
      CHECK(v == expect);
      GeodesicBackendOptions o;
      o.method = method;
      const AnyGeodesicBackend any(m, o);
      CHECK(any.method() == method);
      CHECK(any.num_vertices() == 162);
      CHECK(any.distance(src) == expect);
      CHECK(any.distance(src, 0.5) ==
            visit_backend(method, m, [&](const auto& b) { return b.distance(src, 0.5); }));
      const AnyGeodesicBackend copy = any;
      CHECK(copy.distance(src) == expect);
      // the type-erased backend works with the generic matrix builder
      const DistanceMatrix D = distance_rows(any, src);
      CHECK(D.row(0).transpose() == any.distance(std::array<Index, 1>{0}));
    }
    const AnyGeodesicBackend any(m);
    CHECK(std::string(any.name()) == "dijkstra");
    CHECK_THROWS_AS(any.distance(std::array<Index, 1>{162}), InvalidArgument);
  }
}
