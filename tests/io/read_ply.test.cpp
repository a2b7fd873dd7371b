// SPDX-License-Identifier: MPL-2.0
// read_ply.hpp: a header that declares an element or property twice, or is otherwise
// inconsistent, is refused with the file, the header line and the reason (issue 16: a second
// `element face` crashed or dropped all faces, a second `element vertex` left y and z unset).
#include <doctest/doctest.h>

#include <bit>
#include <cctype>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/read_ply.hpp>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

namespace {
/// The IoError message of parsing `text` as "h.ply"; fails the test if it parses.
std::string ply_error(const std::string& text) {
  try {
    const EigenMesh m = parse_ply(text, "h.ply");
    FAIL("parsed: " << m.V.rows() << " vertices, " << m.F.rows() << " faces");
  } catch (const IoError& e) {
    CHECK(e.file() == "h.ply");
    return e.what();
  }
  return {};
}
const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
const std::string tri_body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
}  // namespace

TEST_SUITE("io") {
  TEST_CASE("PLY: duplicated elements are refused with both header lines") {
    // A second, empty face element (it segfaulted) and one with other properties (faces dropped).
    CHECK(ply_error("ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                    "element face 1\nproperty list uchar int vertex_indices\nelement face 0\nend_header\n" +
                    tri_body) == "h.ply:line 9: element 'face' declared twice (first on line 7)");
    CHECK(ply_error(
              "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
              "element face 1\nproperty list uchar int vertex_indices\nelement face 1\nproperty uchar flags\n"
              "end_header\n" +
              tri_body + "7\n") == "h.ply:line 9: element 'face' declared twice (first on line 7)");
    // A second vertex element holding y and z (y and z of the first were left uninitialised).
    CHECK(
        ply_error(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement vertex 3\nproperty float y\n"
            "property float z\nend_header\n0\n1\n0\n0 0\n0 0\n1 0\n") ==
        "h.ply:line 5: element 'vertex' declared twice (first on line 3)");
    CHECK(ply_error("ply\nformat ascii 1.0\nelement edge 0\nelement vertex 3\n" + xyz +
                    "element edge 0\nend_header\n" + "0 0 0\n1 0 0\n0 1 0\n") ==
          "h.ply:line 8: element 'edge' declared twice (first on line 3)");
  }
  TEST_CASE("PLY: duplicated or inconsistent properties and format lines") {
    CHECK(
        ply_error(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double x\n"
            "property float z\nend_header\n") ==
        "h.ply:line 6: property 'x' of element 'vertex' declared twice (first on line 4)");
    CHECK(ply_error(
              "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
              "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar int vertex_index\n"
              "end_header\n" +
              tri_body) ==
          "h.ply:line 9: face element has both 'vertex_indices' and 'vertex_index' (line 8)");
    CHECK(ply_error("ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                    "element face 1\nproperty int vertex_indices\n"
                    "end_header\n" +
                    tri_body) == "h.ply:line 8: face property 'vertex_indices' is not a list");
    CHECK(ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar float x\nproperty float y\n"
                    "property float z\nend_header\n") == "h.ply:line 4: vertex property 'x' is a list");
    CHECK(ply_error("ply\nformat ascii 1.0\nformat binary_little_endian 1.0\nelement vertex 0\n" + xyz +
                    "end_header\n") == "h.ply:line 3: second 'format' line (the first is line 2)");
    CHECK(ply_error("ply\nformat ascii 2.0\nelement vertex 0\n" + xyz + "end_header\n") ==
          "h.ply:line 2: PLY version '2.0' is not supported (only 1.0)");
    CHECK(ply_error(
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n") ==
          "h.ply:line 3: vertex element has no 'z' property");
    CHECK(ply_error("ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                    "element face 1\nproperty uchar flags\n"
                    "end_header\n" +
                    tri_body) == "h.ply:line 7: face element has no 'vertex_indices' list property");
  }
  TEST_CASE("PLY: integers are read exactly, never through a double") {
    // A list length near 2^63 (converting it through a double overflowed the cast).
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    CHECK(ply_error(head + "9223372036854775807 0 1 2\n").find("announces 9223372036854775807 corners") !=
          std::string::npos);
    CHECK(ply_error(head + "3 0 1 9223372036854775807\n")
              .find("vertex index 9223372036854775807 outside [0, 3)") != std::string::npos);
    CHECK(ply_error(head + "3 0 1 2.0\n").find("'2.0' is not an integer") != std::string::npos);
  }
  TEST_CASE("PLY: a coordinate below the smallest double is read as 0, one beyond the largest is refused") {
    const EigenMesh m = parse_ply("ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                      "1e-400 -1e-400 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                                  "u.ply");
    CHECK(m.V(0, 0) == 0.0);
    CHECK(m.V(0, 1) == 0.0);
    CHECK(std::signbit(m.V(0, 1)));
    CHECK(ply_error("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "end_header\n0 1e400 0\n") ==
          "h.ply:line 8: vertex 0 has a non-finite coordinate 'y' (NaN, infinite or beyond +-1.8e308)");
  }

  TEST_CASE("PLY: extra properties and elements skipped, face element first, lists, int types") {
    const char* text =
        "ply\r\nformat ascii 1.0\r\ncomment CRLF header\r\nobj_info x\r\n"
        "element face 2\r\n"
        "property uchar flags\r\n"
        "property list uchar uint vertex_indices\r\n"
        "property list int float texcoord\r\n"
        "element vertex 4\r\n"
        "property short q\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nproperty uchar "
        "red\r\n"
        "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
        "end_header\r\n"
        "7 3 0 1 2 2 0.5 0.5\r\n"
        "7 3 0 2 3 0\r\n"
        "-1 0 0 0 255\r\n"
        "-1 1 0 0 255\r\n"
        "-1 1 1 0 255\r\n"
        "-1 0 1 0 255\r\n"
        "0 1\r\n";
    const EigenMesh m = parse_ply(text, "t.ply");
    CHECK(m.V.rows() == 4);
    CHECK(m.F.rows() == 2);
    CHECK(surface_area(m) == doctest::Approx(1.0));
    const auto ct = read_mesh(test::cgal_mesh("meshes/colored_tetra.ply"));
    CHECK(ct.V.rows() == 4);
    CHECK(ct.F.rows() == 4);
    CHECK(validate(ct).closed);
  }

  TEST_CASE("PLY binary with mixed types, skipped lists, quads") {
    std::string s =
        "ply\nformat binary_little_endian 1.0\n"
        "element vertex 4\nproperty double x\nproperty float y\nproperty int z\nproperty list uchar short "
        "junk\n"
        "element face 1\nproperty list int int vertex_index\nproperty float quality\nend_header\n";
    const double xs[] = {0, 1, 1, 0};
    const float ys[] = {0, 0, 1, 1};
    for (int i = 0; i < 4; ++i) {
      put<double>(s, xs[i]);
      put<float>(s, ys[i]);
      put<std::int32_t>(s, 2);
      put<std::uint8_t>(s, 2);
      put<std::int16_t>(s, 7);
      put<std::int16_t>(s, 8);
    }
    put<std::int32_t>(s, 4);
    for (std::int32_t i : {0, 1, 2, 3}) put<std::int32_t>(s, i);
    put<float>(s, 1.f);
    const EigenMesh m = parse_ply(s);
    CHECK(m.F.rows() == 2);
    CHECK(m.V(2, 2) == 2.0);
    CHECK(surface_area(m) == doctest::Approx(1.0));
  }

  TEST_CASE("PLY corpus") {
    CHECK_NOTHROW(parse_ply(ply_triangle()));
    expect("p1.ply", ply_triangle().substr(0, std::strlen(ply_head) + 30), "byte", "truncated");
    expect("p2.ply", ply_triangle(std::numeric_limits<float>::quiet_NaN()), "byte",
           "vertex 0 has a non-finite coordinate");
    expect("p3.ply", ply_triangle(0.f, 3, 3), "byte", "face 0: vertex index 3 outside [0, 3)");
    expect("p4.ply", ply_triangle(0.f, 3, -7), "byte", "vertex index -7 outside");
    expect("p5.ply", ply_triangle(0.f, 2), "byte", "face 0 has 2 corners");
    expect("p6.ply", ply_triangle() + "junk", "byte", "unexpected data after the last element");
    std::string huge_list = ply_head;
    for (int i = 0; i < 9; ++i) put<float>(huge_list, 0.f);
    huge_list = std::string(huge_list).replace(huge_list.find("list uchar int"), 14, "list uint  int");
    put<std::uint32_t>(huge_list, 0xffffffffu);
    expect("p7.ply", huge_list, "byte", "announces 4294967295 corners, more than the file holds");
    expect("p8.ply",
           "ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\nproperty float y\nproperty "
           "float z\nend_header\n",
           "", "more than descry's index type supports");
    expect("p9.ply",
           "ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\nproperty "
           "float z\nend_header\n0 0 0\n",
           "line 8", "header announces 100000000 'vertex' elements but only 6 bytes follow");
    expect("p10.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "line 3",
           "negative element count -1");
    expect("p11.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "line 4",
           "unknown PLY property type 'float128'");
    expect("p12.ply",
           "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar quad vertex_indices\nend_header\n",
           "line 4", "unknown PLY property type 'quad'");
    expect("p13.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "line 4",
           "header has no 'end_header'");
    expect("p14.ply",
           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
           "", "vertex element has no 'z' property");
    expect("p15.ply",
           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 zero\n0 1 0\n3 0 "
           "1 2\n",
           "line 11", "'zero' is not a number");
    expect("p16.ply",
           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
           "line 14", "file ends inside face vertex index (truncated)");
    expect(
        "p16b.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n\n2 0 1\n",
        "line 14", "face 0 has 2 corners");
    expect("p17.ply", "ply\nformat binary_middle_endian 1.0\n", "line 2", "unknown PLY format");
    expect("p18.ply",
           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "end_header\n0 0 0\n1 1 1\n",
           "line 9", "unexpected data after the last element");
    expect("p19.ply", "PK\x03\x04 not a ply", "line 1", "not a PLY file");
    expect("p20.ply",
           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float "
           "z\nend_header\n",
           "", "'vertex' elements but only 0 bytes follow");
    expect("p21.ply", "ply\nformat ascii 1.0\nelement vertex 1\nbogus line\nend_header\n", "line 4",
           "unknown PLY header line");
    expect("p22.ply",
           "ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n", "",
           "no 'format' line");
    expect("p23.ply",
           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "end_header\n0 inf 0\n",
           "line 8", "non-finite coordinate");
  }
}
