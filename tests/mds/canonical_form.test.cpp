// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <sstream>

#include <descry/mds/canonical_form.hpp>
#include <descry/mds/mds_descriptor.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// A 3 x 1 strip rolled onto a half cylinder: an exact isometry of the flat strip.
EigenMesh rolled(const EigenMesh& flat, double length) {
  EigenMesh m = flat;
  const double R = length / std::numbers::pi;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = flat.V(v, 0), y = flat.V(v, 1);
    m.V.row(v) << R * std::sin(x / R), y, R * (1 - std::cos(x / R));
  }
  return m;
}

// A tube along +z bent onto an arc of radius Rb in the x-z plane (near-isometric for r << Rb).
EigenMesh bent(const EigenMesh& tube, double Rb) {
  EigenMesh m = tube;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = tube.V(v, 0), y = tube.V(v, 1), z = tube.V(v, 2);
    const double phi = z / Rb, rho = Rb + x;
    m.V.row(v) << rho * std::cos(phi) - Rb, y, rho * std::sin(phi);
  }
  return m;
}

// A tube along +z, straight up to z0, bent by `angle` about the y axis over [z0, z0 + len]
// (an arc), straight again after: a limb in two poses with the same vertices.
EigenMesh joint(const EigenMesh& tube, double z0, double len, double angle) {
  EigenMesh m = tube;
  const double Rb = len / angle;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double x = tube.V(v, 0), y = tube.V(v, 1), z = tube.V(v, 2);
    if (z <= z0) continue;
    const double s = std::min(z - z0, len), phi = s / Rb, rho = Rb + x;
    Vector3 p(rho * std::cos(phi) - Rb, y, z0 + rho * std::sin(phi));
    if (z > z0 + len) p += (z - z0 - len) * Vector3(-std::sin(phi), 0, std::cos(phi));
    m.V.row(v) = p.transpose();
  }
  return m;
}

EigenMesh two_components() {
  EigenMesh a = test::icosphere(1);
  const Index n = static_cast<Index>(a.V.rows());
  const EigenMesh one = a;
  a.V.conservativeResize(2 * n, 3);
  a.V.bottomRows(n) = one.V.rowwise() + Eigen::RowVector3d(5, 0, 0);
  a.F.conservativeResize(2 * one.F.rows(), 3);
  a.F.bottomRows(one.F.rows()) = one.F.array() + n;
  return a;
}

double hd(const CanonicalForm& a, const CanonicalForm& b) { return aligned_distance(a.points, b.points).distance; }

// With ICP: needed when two principal variances coincide (a tube's round cross-section), where
// the principal axes in that plane are arbitrary.
double hd_icp(const CanonicalForm& a, const CanonicalForm& b) {
  AlignmentOptions o;
  o.method = AlignmentMethod::principal_axes_icp;
  return aligned_distance(a.points, b.points, o).distance;
}

}  // namespace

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

  TEST_CASE("landmark MDS is close to full MDS") {
    const EigenMesh tube = bent(test::cylinder(10, 24, 0.2, 3.0), 2.0);
    CanonicalFormOptions full;
    full.method = MdsMethod::full;
    CanonicalFormOptions land;
    land.method = MdsMethod::landmark;
    land.landmarks = 40;
    const CanonicalForm a = canonical_form(tube, full), b = canonical_form(tube, land);
    REQUIRE(a.points.rows() == b.points.rows());
    CHECK(b.landmarks.size() == 40);
    CHECK(b.method_used == MdsMethod::landmark);
    const double extent = (a.points.colwise().maxCoeff() - a.points.colwise().minCoeff()).norm();
    const double h = aligned_distance(a.points, b.points).distance;
    MESSAGE("landmark vs full: aligned Hausdorff ", h, ", extent ", extent);
    CHECK(h < 0.05 * extent);
    CHECK(a.mds.eigenvalues[0] == doctest::Approx(b.mds.eigenvalues[0] * a.points.rows() / 40.0).epsilon(0.15));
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
        canonical_form(two_components(), d);
        FAIL("no throw");
      } catch (const InvalidMeshError& e) {
        CHECK(std::string(e.what()).find("not connected") != std::string::npos);
      }
    }
    CHECK_THROWS_AS(canonical_form(EigenMesh{}), InvalidMeshError);
  }

  TEST_CASE("MdsDescriptor models Descriptor: extract, dissimilarity, serialisation") {
    static_assert(Descriptor<MdsDescriptor>);
    CHECK(MdsDescriptor::name() == "mds");
    MdsDescriptorOptions o;
    o.form.keep_points = 100;
    const MdsDescriptor d(o);
    CHECK(d.parameters().find("mds:backend=fmm") == 0);
    CHECK(d.parameters().find("points=100") != std::string::npos);
    const EigenMesh strip = test::grid(16, 6, 3.0, 1.0);
    const auto a = d.extract(strip), b = d.extract(rolled(strip, 3.0)), c = d.extract(test::icosphere(2, 0.6));
    CHECK(a.rows() == 100);
    CHECK(d.dissimilarity(a, a) == 0.0);
    CHECK(d.dissimilarity(a, b) == doctest::Approx(d.dissimilarity(b, a)).epsilon(1e-12));
    CHECK(d.dissimilarity(a, b) < 0.3 * d.dissimilarity(a, c));
    CHECK(MdsDescriptor().extract(test::tetrahedron()).rows() == 4);  // keep_points clamped to #V

    std::stringstream ss;
    d.write(ss, a);
    const auto back = d.read(ss);
    CHECK(back == a);
    std::stringstream bad("not a descriptor at all");
    CHECK_THROWS_AS(d.read(bad), IoError);
    std::string bytes;
    {
      std::stringstream s2;
      d.write(s2, a);
      bytes = s2.str();
    }
    std::stringstream cut(bytes.substr(0, bytes.size() - 5));
    CHECK_THROWS_AS(d.read(cut), IoError);
    MdsDescriptorOptions ch;
    ch.distance = MdsDistance::chamfer;
    CHECK(MdsDescriptor(ch).dissimilarity(a, b) <= d.dissimilarity(a, b));
  }
}
