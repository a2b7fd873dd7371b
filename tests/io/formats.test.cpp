// SPDX-License-Identifier: MPL-2.0
// Round trips through every writer and reader, format features, and the CGAL sample files.
#include <doctest/doctest.h>

#include <bit>
#include <cstring>
#include <sstream>

#include <descry/io/read_mesh.hpp>
#include <descry/io/write_mesh.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/validate.hpp>

#include "support/meshes.hpp"
#include "support/temp_dir.hpp"

using namespace descry;

#include "support/bytes.hpp"

namespace {
void check_same(const EigenMesh& a, const EigenMesh& b) {
  REQUIRE(a.V.rows() == b.V.rows());
  REQUIRE(a.F.rows() == b.F.rows());
  CHECK(a.V == b.V);  // exact: writers print shortest round-trip decimals or raw doubles
  CHECK(a.F == b.F);
}
/// A mesh with awkward coordinates: irrational, tiny, huge, negative zero.
EigenMesh awkward() {
  EigenMesh m = test::torus(7, 5, 1.0 / 3.0, 0.1);
  m.V(0, 0) = 1e-300;
  m.V(1, 1) = -1.2345678901234567e200;
  m.V(2, 2) = -0.0;
  return m;
}
using descry::test::put;
/// Binary STL of the given triangles (normals zero).
std::string binary_stl(const EigenMesh& m, const std::string& header = "binary STL by the descry tests") {
  std::string s = header;
  s.resize(80, ' ');
  put<std::uint32_t>(s, static_cast<std::uint32_t>(m.F.rows()));
  for (Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) put<float>(s, 0.f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put<float>(s, static_cast<float>(m.V(m.F(f, c), k)));
    put<std::uint16_t>(s, 0);
  }
  return s;
}
std::string ascii_stl(const EigenMesh& m) {
  std::ostringstream o;
  o.precision(9);
  o << "solid test\n";
  for (Index f = 0; f < m.F.rows(); ++f) {
    o << "  facet normal 0 0 1\n    outer loop\n";
    for (int c = 0; c < 3; ++c)
      o << "      vertex " << m.V(m.F(f, c), 0) << ' ' << m.V(m.F(f, c), 1) << ' ' << m.V(m.F(f, c), 2) << "\n";
    o << "    endloop\n  endfacet\n";
  }
  o << "endsolid test\n";
  return o.str();
}
}  // namespace

TEST_SUITE("io") {
  TEST_CASE("round trips: OFF, OBJ, PLY ascii / little / big endian, exact") {
    const EigenMesh m = awkward();
    for (const char* ext : {".off", ".obj", ".OBJ", ".ply"}) {
      CAPTURE(ext);
      const auto p = test::scratch_dir() / (std::string("rt") + ext);
      write_mesh(p, m);
      check_same(m, read_mesh(p));
    }
    for (const PlyEncoding enc : {PlyEncoding::ascii, PlyEncoding::binary_little_endian, PlyEncoding::binary_big_endian}) {
      const auto p = test::scratch_dir() / "rt_enc.ply";
      write_mesh(p, m, {.ply_encoding = enc});
      check_same(m, read_mesh(p));
    }
    // Streams and memory.
    std::stringstream off, obj, ply;
    write_off(off, m);
    write_obj(obj, m);
    write_ply(ply, m, PlyEncoding::binary_big_endian);
    check_same(m, read_off(off));
    check_same(m, read_obj(obj));
    check_same(m, read_ply(ply));
  }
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
    const std::string two = "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                            "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
                            "vertex -0 1 -0\nendloop\nendfacet\nendsolid z\n";
    CHECK(parse_stl(two).V.rows() == 4);
    CHECK(read_mesh(test::write_bytes("up.STL", binary_stl(m))).F.rows() == 80);
  }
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
    CHECK(surface_area(m) == doctest::Approx(1.0 + 3.0));  // the pentagon (0,0),(2,0),(2,2),(1,1),(0,2) has area 3
    for (Index f = 0; f < m.F.rows(); ++f) {
      const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      CHECK((b - a).cross(c - a).z() > 0);  // ear clipping keeps the winding, never flips a triangle
    }
  }
  TEST_CASE("PLY: extra properties and elements skipped, face element first, lists, int types") {
    const char* text =
        "ply\r\nformat ascii 1.0\r\ncomment CRLF header\r\nobj_info x\r\n"
        "element face 2\r\n"
        "property uchar flags\r\n"
        "property list uchar uint vertex_indices\r\n"
        "property list int float texcoord\r\n"
        "element vertex 4\r\n"
        "property short q\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nproperty uchar red\r\n"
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
        "element vertex 4\nproperty double x\nproperty float y\nproperty int z\nproperty list uchar short junk\n"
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
  TEST_CASE("the same CGAL sphere in OFF, PLY and STL") {
    const auto off = read_mesh(test::cgal_mesh("meshes/sphere.off"));
    const auto ply = read_mesh(test::cgal_mesh("meshes/sphere.ply"));
    const auto stl = read_mesh(test::cgal_mesh("meshes/sphere.stl"));
    for (const EigenMesh* m : {&off, &ply, &stl}) {
      CHECK(m->V.rows() == 162);
      CHECK(m->F.rows() == 320);
      const auto r = validate(*m);
      CHECK(r.closed);
      CHECK(r.manifold);
      CHECK(r.genus == 0);
      CHECK(surface_area(*m) == doctest::Approx(surface_area(off)).epsilon(1e-5));
    }
    const auto b9 = read_mesh(test::cgal_mesh("meshes/b9.ply"));  // a point cloud: vertices only
    CHECK(b9.V.rows() == 22300);
    CHECK(b9.F.rows() == 0);
  }
  TEST_CASE("polygon triangulation: concave outline by ear clipping, degenerate by fan") {
    // An L-shaped hexagon: a fan from corner 0 would create a triangle outside the polygon.
    EigenMesh m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0;
    std::vector<Index> tris;
    const std::vector<Index> poly{3, 4, 5, 0, 1, 2};  // starts at the reflex corner
    triangulate_polygon(poly, [&](Index i) -> Vector3 { return m.V.row(i).transpose(); }, tris);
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
    triangulate_polygon(std::vector<Index>{0, 1, 2, 3, 4, 5}, [&](Index i) -> Vector3 { return m.V.row(i).transpose(); },
                        tris);
    CHECK(tris.size() == 12);
  }
}
