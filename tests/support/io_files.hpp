// SPDX-License-Identifier: MPL-2.0
#pragma once
// Mesh files for the io tests: exact comparison, awkward coordinates, hand-made STL and PLY bytes,
// and the IoError a malformed file must give (message with the file, location and reason).

#include <doctest/doctest.h>

#include <cctype>
#include <cstdint>
#include <descry/core/error.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/eigen_mesh.hpp>
#include <sstream>
#include <string>
#include <string_view>

#include "support/bytes.hpp"
#include "support/meshes.hpp"
#include "support/temp_dir.hpp"

namespace descry::test {

inline void check_same(const EigenMesh& a, const EigenMesh& b) {
  REQUIRE(a.V.rows() == b.V.rows());
  REQUIRE(a.F.rows() == b.F.rows());
  CHECK(a.V == b.V);  // exact: writers print shortest round-trip decimals or raw doubles
  CHECK(a.F == b.F);
}
/// A mesh with awkward coordinates: irrational, tiny, huge, negative zero.
inline EigenMesh awkward() {
  EigenMesh m = test::torus(7, 5, 1.0 / 3.0, 0.1);
  m.V(0, 0) = 1e-300;
  m.V(1, 1) = -1.2345678901234567e200;
  m.V(2, 2) = -0.0;
  return m;
}
/// Binary STL of the given triangles (normals zero).
inline std::string binary_stl(const EigenMesh& m,
                              const std::string& header = "binary STL by the descry tests") {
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
inline std::string ascii_stl(const EigenMesh& m) {
  std::ostringstream o;
  o.precision(9);
  o << "solid test\n";
  for (Index f = 0; f < m.F.rows(); ++f) {
    o << "  facet normal 0 0 1\n    outer loop\n";
    for (int c = 0; c < 3; ++c)
      o << "      vertex " << m.V(m.F(f, c), 0) << ' ' << m.V(m.F(f, c), 1) << ' ' << m.V(m.F(f, c), 2)
        << "\n";
    o << "    endloop\n  endfacet\n";
  }
  o << "endsolid test\n";
  return o.str();
}
/// Writes `bytes` to a scratch file named `name`, reads it with read_mesh and returns the
/// IoError message; fails the test if reading succeeds or throws anything else.
inline std::string error_of(const std::string& name, std::string_view bytes) {
  const auto path = test::write_bytes(name, bytes);
  try {
    const EigenMesh m = read_mesh(path);
    FAIL("read " << name << " without error: " << m.V.rows() << " vertices, " << m.F.rows() << " faces");
  } catch (const IoError& e) {
    CHECK(e.file() == path.string());
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type for " << name << ": " << e.what());
  }
  return {};
}
/// Checks that the error message has the location and the reason.
inline void expect(const std::string& name, std::string_view bytes, const std::string& where,
                   const std::string& reason) {
  CAPTURE(name);
  const std::string msg = error_of(name, bytes);
  CAPTURE(msg);
  // "line 2" must not match "line 23"; a bare "byte" matches any offset.
  if (!where.empty())
    CHECK(msg.find(":" + where + (std::isdigit(static_cast<unsigned char>(where.back())) ? ": " : " ")) !=
          std::string::npos);
  CHECK(msg.find(reason) != std::string::npos);
  CHECK(msg.find('\n') == std::string::npos);
}
inline const char* ply_head =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
inline std::string ply_triangle(float z0 = 0.f, std::uint8_t corners = 3, std::int32_t last = 2) {
  std::string s = ply_head;
  const float v[9] = {0, 0, z0, 1, 0, 0, 0, 1, 0};
  for (float x : v) put<float>(s, x);
  put<std::uint8_t>(s, corners);
  for (std::int32_t i : {0, 1, last}) put<std::int32_t>(s, i);
  return s;
}
inline std::string stl_binary(std::uint32_t announced, std::uint32_t actual, float x0 = 0.f) {
  std::string s(80, ' ');
  put<std::uint32_t>(s, announced);
  for (std::uint32_t t = 0; t < actual; ++t) {
    const float v[12] = {0, 0, 1, x0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float x : v) put<float>(s, x);
    put<std::uint16_t>(s, 0);
  }
  return s;
}
inline const std::string tet_off =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

}  // namespace descry::test
