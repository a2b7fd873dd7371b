// SPDX-License-Identifier: MPL-2.0
// read_mesh.hpp: dispatch by extension, file-level errors, the CGAL samples, and fuzzed bytes
// (a malformed file gives an IoError naming the file, location and reason, never a crash).
#include <doctest/doctest.h>

#include <cctype>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/write_mesh.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/validate.hpp>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("io") {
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

  TEST_CASE("files: missing, empty, a directory, unknown extension") {
    for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
      CAPTURE(ext);
      const auto missing = test::scratch_dir() / (std::string("missing") + ext);
      CHECK_THROWS_WITH_AS(read_mesh(missing), doctest::Contains("file does not exist"), IoError);
      expect(std::string("empty") + ext, "", "", "file is empty");
    }
    std::filesystem::create_directories(test::scratch_dir() / "dir.off");
    CHECK_THROWS_WITH_AS(read_mesh(test::scratch_dir() / "dir.off"), doctest::Contains("is a directory"),
                         IoError);
    expect("mesh.xyz", tet_off, "", "unknown mesh extension '.xyz'");
    expect("noext", tet_off, "", "unknown mesh extension ''");
    CHECK_THROWS_WITH_AS(write_mesh(test::scratch_dir() / "out.stl", test::tetrahedron()),
                         doctest::Contains("cannot write extension"), IoError);
    CHECK_THROWS_WITH_AS(write_mesh(test::scratch_dir() / "no_such_dir" / "out.off", test::tetrahedron()),
                         doctest::Contains("cannot open for writing"), IoError);
    EigenMesh nan = test::tetrahedron();
    nan.V(0, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(write_mesh(test::scratch_dir() / "nan.off", nan), InvalidMeshError);
    std::istringstream empty;
    CHECK_THROWS_WITH_AS(read_off(empty, "s"), doctest::Contains("stream is empty"), IoError);
  }

  TEST_CASE("fuzz: truncations and byte flips of valid files never crash, only IoError") {
    std::ostringstream ply_bin, ply_asc, obj;
    write_ply(ply_bin, test::tetrahedron(), PlyEncoding::binary_little_endian);
    write_ply(ply_asc, test::tetrahedron(), PlyEncoding::ascii);
    write_obj(obj, test::tetrahedron());
    const std::string stl = stl_binary(3, 3);
    struct Sample {
      std::string bytes;
      EigenMesh (*parse)(std::string_view, const std::string&);
      bool counted_binary;  // any truncation must be detected
    };
    const Sample samples[] = {{tet_off, parse_off, false},
                              {ply_bin.str(), parse_ply, true},
                              {ply_asc.str(), parse_ply, false},
                              {obj.str(), parse_obj, false},
                              {stl, parse_stl, true}};
    std::mt19937 rng(12345);
    int errors = 0, parsed = 0;
    for (const Sample& s : samples) {
      auto attempt = [&](const std::string& bytes, bool must_fail) {
        try {
          const EigenMesh m = s.parse(bytes, "fuzz");
          // Whatever parses is a well-formed mesh: finite, indices in range.
          CHECK(m.V.allFinite());
          if (m.F.size()) {
            CHECK(m.F.minCoeff() >= 0);
            CHECK(m.F.maxCoeff() < m.V.rows());
          }
          CHECK_FALSE(must_fail);
          ++parsed;
        } catch (const IoError&) {
          ++errors;
        }
      };
      const std::size_t header = s.parse == parse_ply ? s.bytes.find("end_header") + 11 : 0;
      for (std::size_t n = 0; n < s.bytes.size(); ++n)
        attempt(s.bytes.substr(0, n), s.counted_binary && n >= header);
      for (int trial = 0; trial < 300; ++trial) {
        std::string b = s.bytes;
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xff);
        attempt(b, false);
      }
    }
    CHECK(errors > 1000);
    CHECK(parsed > 0);
  }
}
