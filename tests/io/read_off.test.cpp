// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/read_off.hpp>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("io") {
  TEST_CASE("OFF: header variants, comments, blank lines, polygons") {
    const char* text =
        "# leading comment\n"
        "\n"
        "COFF\n"
        "# counts follow\n"
        "5 2 0\n"
        "0 0 0 255 0 0 255\n"
        "1 0 0 255 0 0 255   # trailing comment\n"
        "\n"
        "1 1 0 0 0 0 0\n"
        "0 1 0 1 1 1 1\n"
        "+2e0 0.5 -0.0 1 1 1 1\n"
        "4 0 1 2 3 255 0 0\n"
        "3 1 4 2\n";
    const EigenMesh m = parse_off(text, "mem.off");
    CHECK(m.V.rows() == 5);
    CHECK(m.F.rows() == 3);  // quad -> 2 triangles + 1 triangle
    CHECK(m.V(4, 0) == 2.0);
    CHECK(m.V(4, 1) == 0.5);
    // Quad triangles keep the winding (normal +Z).
    for (Index f = 0; f < 2; ++f) {
      const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      CHECK((b - a).cross(c - a).z() > 0);
    }
  }
  TEST_CASE("OFF: counts on the header line, NOFF keyword") {
    const EigenMesh m = parse_off("NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    CHECK(m.V.rows() == 3);
    CHECK(m.F.rows() == 1);
  }
  TEST_CASE("OFF: underflowing coordinates are 0 (the nearest double), overflowing ones refused") {
    const EigenMesh m = parse_off(
        "OFF\n3 1 0\n1e-400 -1e-400 0.000000000000000000000000000000000000000000000000000"
        "00000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "00000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "00000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "00000000000000000000000001\n1 0 1e-310\n0 1 -2e-324\n3 0 1 2\n",
        "u.off");
    CHECK(m.V(0, 0) == 0.0);
    CHECK(m.V(0, 1) == 0.0);
    CHECK(std::signbit(m.V(0, 1)));
    CHECK(m.V(0, 2) == 0.0);
    CHECK(m.V(1, 2) == 1e-310);  // subnormal: kept
    CHECK(m.V(2, 2) == 0.0);
    CHECK_THROWS_WITH_AS(
        parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 -1e400\n3 0 1 2\n", "o.off"),
        "o.off:line 5: vertex 2 has a coordinate '-1e400' beyond the range of a double (+-1.8e308)", IoError);
    CHECK_THROWS_WITH_AS(
        parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e99999999999999999999\n3 0 1 2\n", "o.off"),
        doctest::Contains("beyond the range of a double"), IoError);
    CHECK(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e-99999999999999999999\n3 0 1 2\n", "o.off").V(2, 2) ==
          0.0);
  }
  TEST_CASE("OFF: a CGAL mesh through read_mesh, upper-case extension dispatch") {
    const EigenMesh m = read_mesh(test::cgal_mesh("meshes/cube.off"));
    CHECK(m.V.rows() == 8);
    CHECK(m.F.rows() == 12);
    CHECK_THROWS_AS(read_mesh("/nonexistent/x.OFF"), IoError);
  }

  TEST_CASE("OFF corpus") {
    expect("t1.off", "OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n", "line 5",
           "file ends after 2 of 4 vertices (truncated)");
    expect("t1b.off", "OFF\n40 40 0\n0 0 0\n1 0 0\n", "line 2",
           "header announces 40 vertices but only 12 bytes follow");
    expect("t2.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "line 7",
           "file ends after 1 of 2 faces (truncated)");
    expect("t3.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", "line 7",
           "unexpected content after the 1 announced faces");
    expect("t4.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "line 6", "vertex index 3 outside [0, 3)");
    expect("t5.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "line 6",
           "vertex index -1 outside [0, 3)");
    expect("t6.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "line 4",
           "vertex 1 has a non-finite coordinate 'nan'");
    expect("t7.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", "line 5", "non-finite coordinate 'inf'");
    expect("t8.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e999 0\n3 0 1 2\n", "line 5",
           "vertex 2 has a coordinate '1e999' beyond the range of a double");
    expect("t9.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "line 4",
           "coordinate 'x' is not a number");
    expect("t10.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", "line 6",
           "vertex index '2.5' is not an integer");
    expect("t11.off", "OFF\nthree 1 0\n", "line 2", "count 'three' is not an integer");
    expect("t12.off", "OFF\n-3 1 0\n0 0 0\n", "line 2", "negative vertices count -3");
    expect("t13.off", "OFF\n3 -1 0\n0 0 0\n", "line 2", "negative faces count -1");
    expect("t14.off", "OFF\n2000000000 2000000000 0\n0 0 0\n", "line 2",
           "header announces 2000000000 vertices but only 6 bytes follow (file truncated or count wrong)");
    expect("t15.off", "OFF\n99999999999999 1 0\n", "line 2", "more than descry's index type supports");
    expect("t16.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "line 6",
           "face 0 has 2 corners (a polygon needs at least 3)");
    expect("t17.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "line 6",
           "announces 4 corners but lists 3");
    expect("t18.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "line 4",
           "vertex 1 has fewer than 3 coordinates");
    expect("t19.off", "OFF\n", "line 2", "file ends before the vertex/face counts");
    expect("t20.off", "# only a comment\n\n", "", "no content");
    expect("t21.off", "OFF BINARY\n3 1 0\n", "line 1", "binary OFF is not supported");
    expect("t22.off", "4OFF\n3 1 0\n", "line 1", "4D OFF");
    expect("t23.off", "PLY\n3 1 0\n", "line 1", "not an OFF file");
    expect("t24.off", std::string("\x7f\x45\x4c\x46\x02\x01\x01\0\0\0", 10), "line 1",
           "not an OFF file: expected the 'OFF' keyword");
    expect("t25.off", "OFF\n3\n", "line 2", "expected '#vertices #faces [#edges]'");
    expect("t26.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 x\n", "line 6",
           "vertex index 'x' is not an integer");
  }
}
