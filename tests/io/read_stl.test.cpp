// SPDX-License-Identifier: MPL-2.0
// read_stl.hpp: binary and ASCII STL, corners welded; the malformed-file corpus.
#include <doctest/doctest.h>

#include <cctype>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/read_stl.hpp>
#include <descry/mesh/validate.hpp>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("io") {
  TEST_CASE("STL: binary and ASCII, corners welded into an indexed closed mesh") {
    const EigenMesh m = test::icosphere(1);  // 42 vertices, 80 faces
    EigenMesh mf = m;
    mf.V = m.V.cast<float>().cast<double>();
    for (const std::string& bytes : {binary_stl(m), binary_stl(m, "solid but binary"), ascii_stl(mf)}) {
      const EigenMesh r = parse_stl(bytes, "t.stl");
      CHECK(r.V.rows() == 42);
      CHECK(r.F.rows() == 80);
      const auto rep = validate(r);
      CHECK(rep.closed);
      CHECK(rep.manifold);
      CHECK(rep.consistently_oriented);
      CHECK(rep.euler_characteristic == 2);
      CHECK(signed_volume(r) == doctest::Approx(signed_volume(m)).epsilon(1e-6));
    }
    // -0.0 and 0.0 weld together.
    const std::string two =
        "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
        "vertex -0 1 -0\nendloop\nendfacet\nendsolid z\n";
    CHECK(parse_stl(two).V.rows() == 4);
    CHECK(read_mesh(test::write_bytes("up.STL", binary_stl(m))).F.rows() == 80);
  }

  TEST_CASE("STL corpus") {
    CHECK_NOTHROW(parse_stl(stl_binary(2, 2)));
    expect("s1.stl", stl_binary(3, 2), "byte 80",
           "binary STL announces 3 triangles (234 bytes) but the file has 184 bytes");
    expect("s2.stl", stl_binary(4000000000u, 1), "byte 80", "announces 4000000000 triangles");
    expect("s3.stl", stl_binary(1, 1, std::numeric_limits<float>::infinity()), "byte 96",
           "triangle 0 has a non-finite coordinate");
    expect("s4.stl",
           "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 "
           "0\nendloop\nendfacet\n",
           "line 9", "missing 'endsolid'");
    expect("s5.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zero\nvertex 0 1 0\n",
           "line 5", "coordinate 'zero' is not a number");
    expect(
        "s6.stl",
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
        "line 6", "facet 0 has 2 vertices");
    expect("s7.stl", "solid x\nfacet normal 0 0 1\nvertex 0 0 0\n", "line 3", "expected 'outer loop'");
    expect("s8.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n", "line 4",
           "non-finite coordinate 'nan'");
    expect("s9.stl", "garbage", "", "not an STL file");
    expect("s10.stl", std::string(200, '\x13'), "byte 80", "(truncated or not STL)");
    expect("s11.stl", "solid x\nendsolid x\nfacet\n", "line 3", "expected 'solid'");
  }
}
