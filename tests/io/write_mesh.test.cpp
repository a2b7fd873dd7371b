// SPDX-License-Identifier: MPL-2.0
// write_mesh.hpp: every writer round-trips exactly through its reader.
#include <doctest/doctest.h>

#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/io/write_mesh.hpp>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "support/io_files.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("io") {
  TEST_CASE("round trips: OFF, OBJ, PLY ascii / little / big endian, exact") {
    const EigenMesh m = awkward();
    for (const char* ext : {".off", ".obj", ".OBJ", ".ply"}) {
      CAPTURE(ext);
      const auto p = test::scratch_dir() / (std::string("rt") + ext);
      write_mesh(p, m);
      check_same(m, read_mesh(p));
    }
    for (const PlyEncoding enc :
         {PlyEncoding::ascii, PlyEncoding::binary_little_endian, PlyEncoding::binary_big_endian}) {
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
}
