// SPDX-License-Identifier: MPL-2.0
// read_obj.hpp: OBJ features; the malformed-file corpus.
#include <doctest/doctest.h>

#include <cctype>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/read_obj.hpp>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("io") {
  TEST_CASE("OBJ: polygons, relative indices, v/vt/vn corners, groups, comments") {
    const char* text =
        "# a unit square and a pentagon\n"
        "mtllib missing.mtl\n"
        "o first\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvn 0 0 1\n"
        "g quad\nusemtl none\n"
        "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
        "o second\n"
        "v 0 0 1\nv 2 0 1\nv 2 2 1\nv 1 1 1\nv 0 2 1\n"
        "f -5//1 -4//1 -3//1 -2//1 -1//1\n"
        "l 1 2\n";
    const EigenMesh m = parse_obj(text, "t.obj");
    CHECK(m.V.rows() == 9);
    CHECK(m.F.rows() == 2 + 3);
    CHECK(surface_area(m) ==
          doctest::Approx(1.0 + 3.0));  // the pentagon (0,0),(2,0),(2,2),(1,1),(0,2) has area 3
    for (Index f = 0; f < m.F.rows(); ++f) {
      const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      CHECK((b - a).cross(c - a).z() > 0);  // ear clipping keeps the winding, never flips a triangle
    }
  }

  TEST_CASE("OBJ corpus") {
    expect("b1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4",
           "vertex index 4 out of range (3 vertices)");
    expect("b2.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "line 4", "vertex index -4 out of range");
    expect("b3.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4", "vertex index 0 out of range");
    expect("b4.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "line 2",
           "vertex 1 has a non-finite coordinate 'nan'");
    expect("b5.obj", "v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n", "line 3", "coordinate 'one' is not a number");
    expect("b6.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4", "face 0 has 2 corners");
    expect("b7.obj", "v 0 0 0\nv 1 0\n", "line 2", "vertex 1 has fewer than 3 coordinates");
    expect("b8.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", "line 4",
           "vertex index 'x/1' is not an integer");
    expect("b9.obj", "hello world\nthis is text\n", "", "no vertices or faces");
    expect("b10.obj", std::string("v 0 0 0\n\x01\x02\x03\0binary", 18), "line 2",
           "binary data in a text file");
    std::string big = "v 0 0 0\nv 1 0 0\nf";
    for (int i = 0; i < 300; ++i) big += i % 2 ? " 1" : " 2";
    expect("b11.obj", big + "\n", "line 3", "at most 255 are supported");
    expect("b12.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n", "line 4", "vertex index 4 out of range");
  }
}
