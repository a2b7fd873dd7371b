// SPDX-License-Identifier: MPL-2.0
// triangulate_polygon.hpp: complete covers, and time linear in the input for huge polygons
// (issue 16: a 1M-corner polygon) and for many polygons at the ear-clipping limit.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <descry/io/read_off.hpp>
#include <descry/io/triangulate_polygon.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using namespace descry;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
/// A star-shaped outline with n corners: alternately on radius 1 and 0.3 (every other corner
/// reflex), the shape that makes ear tests scan the whole ring.
std::vector<Vector3> star(std::size_t n) {
  std::vector<Vector3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double r = i % 2 ? 0.3 : 1.0;
    p[i] = Vector3(r * std::cos(a), r * std::sin(a), 0);
  }
  return p;
}
}  // namespace

TEST_SUITE("io") {
  TEST_CASE("triangulate_polygon: n - 2 triangles using only the polygon's corners, area preserved") {
    for (const std::size_t n : {4u, 5u, 17u, 64u, 256u, 257u, 1000u}) {
      CAPTURE(n);
      const std::vector<Vector3> p = star(n);
      std::vector<Index> poly(n), out;
      for (std::size_t i = 0; i < n; ++i) poly[i] = static_cast<Index>(i);
      triangulate_polygon(
          poly, [&](Index i) { return p[static_cast<std::size_t>(i)]; }, out);
      REQUIRE(out.size() == 3 * (n - 2));
      if (n <= max_ear_clipping_corners) {  // ear clipping: the star's area exactly, all CCW
        double area = 0, shoelace = 0;
        for (std::size_t t = 0; t < out.size(); t += 3) {
          const Vector3 a = p[out[t]], b = p[out[t + 1]], c = p[out[t + 2]];
          const double z = (b - a).cross(c - a).z();
          CHECK(z > 0);
          area += z / 2;
        }
        for (std::size_t i = 0; i < n; ++i)
          shoelace += p[i].x() * p[(i + 1) % n].y() - p[(i + 1) % n].x() * p[i].y();
        CHECK(area == doctest::Approx(shoelace / 2).epsilon(1e-12));
      }
    }
  }
  TEST_CASE("OFF: a 1M-corner polygon is read in linear time") {
    const std::size_t n = 1000000;
    std::ostringstream os;
    os << "OFF\n" << n << " 1 0\n";
    for (std::size_t i = 0; i < n; ++i) os << i % 1000 << ' ' << i / 1000 << " 0\n";
    os << n;
    for (std::size_t i = 0; i < n; ++i) os << ' ' << i;
    os << '\n';
    const std::string text = os.str();
    const auto t0 = std::chrono::steady_clock::now();
    const EigenMesh m = parse_off(text, "big.off");
    CHECK(m.F.rows() == static_cast<Index>(n - 2));
    CHECK(seconds_since(t0) < 20.0);  // ~0.4 s in Release; generous for the sanitizer build
  }
  TEST_CASE("OFF: many star polygons at the ear-clipping limit stay fast (work bound)") {
    const std::size_t n = max_ear_clipping_corners, faces = 200;
    const std::vector<Vector3> p = star(n);
    std::ostringstream os;
    os.precision(17);
    os << "OFF\n" << n << ' ' << faces << " 0\n";
    for (const Vector3& q : p) os << q.x() << ' ' << q.y() << " 0\n";
    for (std::size_t f = 0; f < faces; ++f) {
      os << n;
      for (std::size_t i = 0; i < n; ++i) os << ' ' << i;
      os << '\n';
    }
    const std::string text = os.str();
    const auto t0 = std::chrono::steady_clock::now();
    const EigenMesh m = parse_off(text, "stars.off");
    CHECK(m.F.rows() == static_cast<Index>(faces * (n - 2)));
    CHECK(seconds_since(t0) < 20.0);
  }

  TEST_CASE("polygon triangulation: concave outline by ear clipping, degenerate by fan") {
    // An L-shaped hexagon: a fan from corner 0 would create a triangle outside the polygon.
    EigenMesh m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0;
    std::vector<Index> tris;
    const std::vector<Index> poly{3, 4, 5, 0, 1, 2};  // starts at the reflex corner
    triangulate_polygon(
        poly, [&](Index i) -> Vector3 { return m.V.row(i).transpose(); }, tris);
    REQUIRE(tris.size() == 12);
    double area = 0;
    for (std::size_t t = 0; t < 4; ++t) {
      const Vector3 a = m.V.row(tris[3 * t]), b = m.V.row(tris[3 * t + 1]), c = m.V.row(tris[3 * t + 2]);
      const double z = (b - a).cross(c - a).z() / 2;
      CHECK(z > 0);
      area += z;
    }
    CHECK(area == doctest::Approx(3.0));
    // Collinear polygon: fan, still n - 2 triangles, no hang.
    m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0, 5, 0, 0;
    tris.clear();
    triangulate_polygon(
        std::vector<Index>{0, 1, 2, 3, 4, 5}, [&](Index i) -> Vector3 { return m.V.row(i).transpose(); },
        tris);
    CHECK(tris.size() == 12);
  }
}
