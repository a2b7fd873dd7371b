// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/amrg/orientation_attribute.hpp>
#include <descry/amrg/tung_attributes.hpp>
#include <descry/synth/body.hpp>
#include <descry/synth/sequence.hpp>
#include <numeric>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

namespace orientation_test {
AttributeSet orientation_only() {
  AttributeSet s;
  s.add(OrientationHistogram{}, 1.0);
  return s;
}
double total(const std::vector<double>& h) { return std::accumulate(h.begin(), h.end(), 0.0); }
// The generated person of the tests: a walk of 12 frames at 500 vertices.
const synth::Sequence& walk() {
  static const synth::Sequence seq = synth::make_sequence(
      synth::make_person_model(synth::person(0), {.vertices = 500}), "walk", {.frames = 12});
  return seq;
}
}  // namespace orientation_test

TEST_SUITE("amrg") {
  TEST_CASE("orientation histogram: 128 bins whose mass is the region's area") {
    const auto m = test::icosphere(3, 1.5);
    const auto a = height_amrg_via_context(m, 2, orientation_test::orientation_only());
    REQUIRE(a.attribute_names == std::vector<std::string>{"orientation"});
    for (const auto& r : a.resolutions) {
      double sum = 0;
      for (const auto& n : r.nodes) {
        REQUIRE(n.attributes[0].size() == 128);
        sum += orientation_test::total(n.attributes[0]);
      }
      CHECK(sum == doctest::Approx(1.0));  // normalised per resolution
    }
    // The surface area is the raw total at every resolution.
    CHECK(a.resolutions[0].attribute_totals[0] == doctest::Approx(a.resolutions[2].attribute_totals[0]));
    // A sphere about its centre: every plane is at about the RMS radius, the last distance bin.
    const auto& h = a.resolutions[0].nodes[0].attributes[0];
    CHECK(std::accumulate(h.begin() + 96, h.end(), 0.0) == doctest::Approx(1.0));
  }

  TEST_CASE("orientation frame: right-handed principal axes, each sign fixed by the skew") {
    const EigenMesh& m = orientation_test::walk().frames[0];
    const VertexField f = normalize_to_unit_range(HeightFunction{Vector3(0, 0, 1)}.values(m));
    const ReebGraph g = build_reeb_graph(m, f, {.resolution = 1});
    const MrgContext ctx(m, f, g);
    const Eigen::Matrix3d E = orientation_frame(ctx);
    CHECK((E.transpose() * E - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(E.determinant() == doctest::Approx(1.0));
    CHECK(ctx.principal_third_moments()[0] * E.col(0).dot(ctx.principal_axes().col(0)) >= 0);
    // A person stands along z: the first axis is vertical.
    CHECK(std::abs(E(2, 0)) > 0.95);
    CHECK(ctx.principal_variances()[0] >= ctx.principal_variances()[1]);
    CHECK(ctx.principal_variances()[1] >= ctx.principal_variances()[2]);
  }

  TEST_CASE("orientation: articulation moves it, a rigid motion of the whole mesh does not") {
    const auto& seq = orientation_test::walk();
    const AmrgDescriptor d(test_options(), orientation_test::orientation_only());
    const EigenMesh& m0 = seq.frames[0];
    const auto a = d.extract(m0);
    const auto translated = d.extract(rigidly_moved(m0, 1.0, Eigen::Matrix3d::Identity(), Vector3(3, -1, 2)));
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    const auto rotated = d.extract(rigidly_moved(m0, 1.0, R, Vector3(0.5, 0.2, -1)));
    const auto scaled = d.extract(rigidly_moved(m0, 2.5, Eigen::Matrix3d::Identity(), Vector3::Zero()));
    const double d_translated = d.dissimilarity(a, translated), d_rotated = d.dissimilarity(a, rotated);
    CHECK(std::abs(d_translated) < 1e-9);
    CHECK(std::abs(d_rotated) < 1e-9);  // the person's skews are far from 0: no sign flips
    CHECK(std::abs(d.dissimilarity(a, scaled)) < 1e-9);
    double smallest = 1;
    for (std::size_t f = 3; f < seq.frames.size(); f += 3) {
      const double dp = d.dissimilarity(a, d.extract(seq.frames[f]));
      INFO("frame " << f << ": " << dp);
      smallest = std::min(smallest, dp);
    }
    CHECK(smallest > 1e-3);
    CHECK(smallest > 1e4 * std::max(std::abs(d_translated), std::abs(d_rotated)));
  }

  TEST_CASE("orientation: a degenerate triangle votes nothing") {
    EigenMesh m = test::icosphere(2);
    // Collapse one edge geometrically: the two faces on it get zero area (and no normal).
    m.V.row(m.F(0, 1)) = m.V.row(m.F(0, 0));
    const auto a = height_amrg_via_context(m, 1, orientation_test::orientation_only());
    double area = 0;
    for (Index f = 0; f < num_faces(m); ++f) {
      const Vector3 p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), s = m.V.row(m.F(f, 2));
      area += 0.5 * (q - p).cross(s - p).norm();
    }
    CHECK(a.resolutions[0].attribute_totals[0] == doctest::Approx(area));
    for (const auto& r : a.resolutions)
      for (const auto& n : r.nodes)
        for (double x : n.attributes[0]) CHECK(std::isfinite(x));
  }

  TEST_CASE("tung_attributes: orientation joins the set only with a positive weight") {
    CHECK(tung_attributes().find("orientation") < 0);
    CHECK(tung_attributes().size() == 7);
    const AttributeSet s = tung_attributes({.orientation = 0.2});
    REQUIRE(s.size() == 8);
    CHECK(s.entries().back().name == "orientation");
    CHECK(s.entries().back().weight == 0.2);
    CHECK_THROWS_AS(tung_attributes({.orientation = -0.1}), InvalidArgument);
    CHECK_THROWS_WITH_AS(tung_attributes({.hilaga = 0,
                                          .volume = 0,
                                          .cord_length = 0,
                                          .cord_angle_1 = 0,
                                          .cord_angle_2 = 0,
                                          .curvature = 0}),
                         doctest::Contains("at least one attribute weight"), InvalidArgument);
    CHECK(tung_attributes({.hilaga = 0,
                           .volume = 0,
                           .cord_length = 0,
                           .cord_angle_1 = 0,
                           .cord_angle_2 = 0,
                           .curvature = 0,
                           .orientation = 1})
              .size() == 8);
  }
}
