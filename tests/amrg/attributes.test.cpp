// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <descry/amrg/attributed_mrg.hpp>
#include <descry/amrg/hilaga_attributes.hpp>
#include <descry/amrg/shape_index.hpp>
#include <descry/amrg/tung_attributes.hpp>
#include <descry/morse/height.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {
AttributedMrg height_amrg_via_context(const EigenMesh& m, Index R, const AttributeSet& set) {
  const VertexField f = normalize_to_unit_range(HeightFunction{Vector3(0.02, 0.01, 1.0)}.values(m));
  const ReebGraph g = build_reeb_graph(m, f, {.resolution = R});
  const MrgContext ctx(m, f, g);
  return attribute_mrg(ctx, set);
}
}  // namespace

TEST_SUITE("amrg") {
  TEST_CASE("curvature and shape index on a sphere, its inside-out copy and a cylinder") {
    const double r = 2.0;
    auto s = test::icosphere(4, r);
    const auto c = vertex_curvatures(s);
    CHECK(c.mean.mean() == doctest::Approx(1.0 / r).epsilon(0.01));
    CHECK(c.gaussian.mean() == doctest::Approx(1.0 / (r * r)).epsilon(0.01));
    CHECK(c.shape_index.minCoeff() > 0.9);
    s.F.col(1).swap(s.F.col(2));  // inward orientation: a concave cup
    CHECK(vertex_curvatures(s).shape_index.maxCoeff() < -0.9);
    const auto cyl = test::cylinder(48, 40, 1.0, 4.0);
    const auto cc = vertex_curvatures(cyl, {.diffusion_passes = 2});
    // Interior vertices, away from both rims: H = 1/2r, K = 0, s = 1/2 (a ridge).
    for (Index v = 48 * 10; v < 48 * 30; ++v) {
      CHECK(cc.mean[v] == doctest::Approx(0.5).epsilon(0.02));
      CHECK(std::abs(cc.gaussian[v]) < 1e-6);
      CHECK(cc.shape_index[v] == doctest::Approx(0.5).epsilon(0.02));
    }
    CHECK(shape_index(0, 0) == 0.0);
    CHECK(shape_index(0, -1) == doctest::Approx(0.0));  // minimal saddle
    CHECK(shape_index(1, 1) == doctest::Approx(1.0));   // umbilic cap
    CHECK_THROWS_AS(vertex_curvatures(s, {.diffusion_passes = -1}), InvalidArgument);
  }
  TEST_CASE("histogram EMD and similarity") {
    const std::vector<double> a{1, 0, 0, 0}, b{0, 0, 0, 2}, c{0.5, 0, 0, 0};
    CHECK(histogram_emd(a, b) == doctest::Approx(1.0));
    CHECK(histogram_emd(a, c) == doctest::Approx(0.0));
    CHECK(histogram_emd(a, std::vector<double>{0, 1, 0, 0}) == doctest::Approx(1.0 / 3));
    CHECK(histogram_similarity(a, c) == doctest::Approx(0.5));
    CHECK(histogram_similarity(a, b) == doctest::Approx(0.0));
    CHECK(histogram_similarity(b, b) == doctest::Approx(histogram_mass(b)));
  }
  TEST_CASE("raw attribute oracles on a sphere") {
    const double r = 1.5;
    const auto m = test::icosphere(3, r);
    const auto a = height_amrg_via_context(m, 2, tung_attributes());
    const auto& r0 = a.resolutions[0];
    REQUIRE(r0.nodes.size() == 1);
    double area = 0;
    for (Index f = 0; f < num_faces(m); ++f) {
      const Vector3 p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), s = m.V.row(m.F(f, 2));
      area += 0.5 * (q - p).cross(s - p).norm();
    }
    CHECK(r0.attribute_totals[0] == doctest::Approx(area));                                 // area
    CHECK(r0.attribute_totals[1] == doctest::Approx(1.0).epsilon(1e-9));                    // mu extent of [0,1]
    CHECK(r0.attribute_totals[2] == doctest::Approx(4.0 / 3 * std::numbers::pi * r * r * r).epsilon(0.02));
    // Cords from the centre of a sphere all have length r = radius: everything in the last bin.
    const auto& cord = r0.nodes[0].attributes[3];
    CHECK(cord.size() == 16);
    CHECK(cord.back() == doctest::Approx(1.0));
    // Convex everywhere: the curvature histogram is in the top bins.
    const auto& curv = r0.nodes[0].attributes[6];
    CHECK(curv[15] + curv[14] == doctest::Approx(1.0));
  }
  TEST_CASE("attributes are normalised per resolution and coarse = union of fine") {
    const auto m = test::torus(48, 24, 1.0, 0.35);
    const auto a = height_amrg_via_context(m, 3, tung_attributes());
    CHECK(a.num_resolutions() == 4);
    for (const auto& res : a.resolutions)
      for (std::size_t k = 0; k < a.attribute_names.size(); ++k) {
        double s = 0;
        for (const auto& n : res.nodes)
          for (double x : n.attributes[k]) s += x;
        CHECK(s == doctest::Approx(1.0));
      }
    // Raw totals of the extensive histogram attributes agree at every resolution (same surface).
    for (std::size_t k : {0u, 3u, 4u, 5u, 6u})
      for (const auto& res : a.resolutions)
        CHECK(res.attribute_totals[k] == doctest::Approx(a.resolutions.back().attribute_totals[k]).epsilon(1e-9));
    // Torus with a tilted height: finest graph has a loop; end-node counts are consistent.
    const auto& fin = a.resolutions.back();
    Index ends_up = 0;
    for (const auto& n : fin.nodes) ends_up += n.up.empty();
    CHECK(ends_up == 1);  // one maximum region
    for (const auto& n : fin.nodes)
      if (!n.up.empty()) CHECK(n.up_end_nodes == 1);
  }
  TEST_CASE("attribute set rejects bad weights and duplicates") {
    AttributeSet s;
    CHECK_THROWS_AS(s.add(RelativeArea{}, -1.0), InvalidArgument);
    s.add(RelativeArea{}, 1.0);
    CHECK_THROWS_AS(s.add(RelativeArea{}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(hilaga_attributes(1.5), InvalidArgument);
    CHECK(tung_attributes().size() == 7);
    CHECK(tung_attributes().find("cord-angle-2") == 5);
  }
}
