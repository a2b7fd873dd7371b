// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/mds/canonical_form.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("isometric bends give much smaller distances than different shapes") {
    const EigenMesh strip = test::grid(18, 6, 3.0, 1.0);
    const EigenMesh roll = rolled(strip, 3.0);
    const EigenMesh square = test::grid(10, 10, std::sqrt(3.0), std::sqrt(3.0));  // same area
    const CanonicalForm a = canonical_form(strip), b = canonical_form(roll), c = canonical_form(square);
    CHECK(a.method_used == MdsMethod::full);
    const double same = hd(a, b), diff = hd(a, c);
    MESSAGE("strip vs rolled strip ", same, ", strip vs square ", diff);
    CHECK(same < 0.2 * diff);
    // Euclidean extent changes a lot, the canonical form hardly
    CHECK(same < 0.05 * 3.0);

    // A thin tube (a "limb") bent by 90 degrees at a joint: straight parts are isometric, the
    // joint strains the inner and outer sides by +-r/Rb = 13%, so distances across it change by
    // up to 0.08 m (2.7%); classical MDS turns that into a slight bow of the form, which the
    // Chamfer distance measures more fairly than the worst-point Hausdorff distance.
    const EigenMesh tube = test::cylinder(10, 24, 0.05, 3.0);
    const EigenMesh limb = joint(tube, 1.2, 0.6, std::numbers::pi / 2);
    const EigenMesh ball = test::icosphere(2, 0.6);  // a different shape of comparable size
    const CanonicalForm t = canonical_form(tube), u = canonical_form(limb), w = canonical_form(ball);
    AlignmentOptions icp;
    icp.method = AlignmentMethod::principal_axes_icp;  // the tube's round cross-section needs it
    const double bend = aligned_distance(t.points, u.points, icp, ChamferDistance{}).distance;
    const double other = aligned_distance(t.points, w.points, icp, ChamferDistance{}).distance;
    const double hb = hd_icp(t, u), ho = hd_icp(t, w), he = aligned_distance(tube.V, limb.V, icp).distance;
    MESSAGE("Chamfer: tube vs bent tube ", bend, ", tube vs sphere ", other, "; Hausdorff ", hb, " vs ", ho,
            ", Euclidean shapes ", he);
    CHECK(bend < 0.25 * other);
    CHECK(hb < 0.5 * ho);
    CHECK(hb < 0.6 * he);  // the canonical forms are closer than the shapes themselves
  }

  TEST_CASE("canonical form is invariant under rigid motion (after alignment)") {
    // A bent tube: distinct principal variances of its canonical form (a torus or a straight
    // tube has two equal ones, where only ICP can align).
    const EigenMesh m = bent(test::cylinder(8, 16, 0.3, 3.0), 2.0);
    EigenMesh moved = m;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(1.2, Vector3(0.3, -1, 2).normalized())).toRotationMatrix();
    moved.V = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(10, 20, -5);
    for (GeodesicMethod g : {GeodesicMethod::fmm, GeodesicMethod::dijkstra}) {
      CanonicalFormOptions o;
      o.backend = g;
      const CanonicalForm a = canonical_form(m, o), b = canonical_form(moved, o);
      CHECK(aligned_distance(a.points, b.points).distance < 1e-8);
      CHECK(a.mds.eigenvalues[0] == doctest::Approx(b.mds.eigenvalues[0]).epsilon(1e-10));
      // centred on the principal axes
      CHECK(a.points.colwise().mean().norm() < 1e-10);
    }
  }

  TEST_CASE("canonical form: memory limit, keep_points, bad input") {
    const EigenMesh m = test::icosphere(2);
    CanonicalFormOptions o;
    o.method = MdsMethod::full;
    o.max_bytes = 1000;
    CHECK_THROWS_AS(canonical_form(m, o), ResourceError);
    o.method = MdsMethod::automatic;  // falls back to landmark MDS
    const CanonicalForm a = canonical_form(m, o);
    CHECK(a.method_used == MdsMethod::landmark);
    CHECK(a.points.rows() == 162);
    o.keep_points = 30;
    const CanonicalForm k = canonical_form(m, o);
    CHECK(k.points.rows() == 30);
    REQUIRE(k.vertices.size() == 30);
    CHECK(k.vertices[0] == 0);
    o.keep_points = 200;
    CHECK_THROWS_AS(canonical_form(m, o), InvalidArgument);
    o.keep_points = 0;
    o.method = MdsMethod::landmark;
    o.landmarks = 3;
    CHECK_THROWS_AS(canonical_form(m, o), InvalidArgument);

    for (MdsMethod mm : {MdsMethod::full, MdsMethod::landmark}) {
      CanonicalFormOptions d;
      d.method = mm;
      d.landmarks = 10;
      try {
        canonical_form(test::disjoint_union(test::icosphere(1), test::icosphere(1), {5, 0, 0}), d);
        FAIL("no throw");
      } catch (const InvalidMeshError& e) {
        CHECK(std::string(e.what()).find("not connected") != std::string::npos);
      }
    }
    CHECK_THROWS_AS(canonical_form(EigenMesh{}), InvalidMeshError);
  }
}
