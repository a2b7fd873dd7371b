// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>
#include <fenv.h>

#include <cmath>
#include <descry/mesh/measures.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {
// The unit right tetrahedron, outward oriented: area 1.5 + sqrt(3)/2, volume 1/6.
EigenMesh corner_tetrahedron(double scale) {
  EigenMesh m;
  m.V.resize(4, 3);
  m.F.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.V *= scale;
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}
const double kArea = 1.5 + std::sqrt(3.0) / 2;
// Results beyond the double range pass through inf (and inf - inf inside a cross product), which
// is IEEE's default behaviour; the test main traps FE_INVALID, so these checks run untrapped.
struct UntrappedInvalid {
  int saved = fegetexcept();
  UntrappedInvalid() { fedisableexcept(FE_INVALID | FE_DIVBYZERO); }
  ~UntrappedInvalid() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(saved);
  }
};
}  // namespace

TEST_CASE("measures: area and volume of a unit shape, and of the same shape at extreme scales") {
  CHECK(surface_area(corner_tetrahedron(1)) == doctest::Approx(kArea));
  CHECK(signed_volume(corner_tetrahedron(1)) == doctest::Approx(1.0 / 6));
  const UntrappedInvalid untrapped;
  // The squared edge cross product leaves the double range although the area does not.
  CHECK(surface_area(corner_tetrahedron(1e150)) / 1e300 == doctest::Approx(kArea));
  CHECK(surface_area(corner_tetrahedron(1e-160)) / 1e-320 ==
        doctest::Approx(kArea).epsilon(1e-3));  // subnormal
  CHECK(signed_volume(corner_tetrahedron(1e100)) / 1e300 == doctest::Approx(1.0 / 6));
  CHECK(signed_volume(corner_tetrahedron(1e-100)) / 1e-300 == doctest::Approx(1.0 / 6));
  // Results beyond the double range are infinite, never NaN (the caller refuses them).
  CHECK(std::isinf(surface_area(corner_tetrahedron(1e200))));
  CHECK(std::isinf(signed_volume(corner_tetrahedron(1e200))));
  // Coordinates of opposite sign near 1e308: the edge differences overflow, the area is infinite.
  EigenMesh far = corner_tetrahedron(1);
  far.V.row(0) << -1e308, -1e308, -1e308;
  far.V.row(1) << 1e308, 0, 0;
  CHECK(std::isinf(surface_area(far)));
  CHECK(!std::isnan(signed_volume(far)));
}

TEST_CASE("measures: the rescaled path changes nothing in the normal range (bit for bit)") {
  const EigenMesh m = test::icosphere(3, 0.9);
  double sum = 0;
  for (Index f = 0; f < m.F.rows(); ++f) {
    const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double old_area = 0.5 * (b - a).cross(c - a).norm();
    CHECK(face_area(m, f) == old_area);
    sum += old_area;
  }
  CHECK(surface_area(m) == sum);
  // A degenerate face stays exactly zero.
  EigenMesh d = corner_tetrahedron(1);
  d.V.row(3) = 0.5 * (d.V.row(1) + d.V.row(2));
  CHECK(face_area(d, 3) == 0.0);
}
