// SPDX-License-Identifier: MPL-2.0
// Harnesses of the mesh readers, through their in-memory entry points (parse_off, ...).
// Contract: an IoError, or a mesh with finite coordinates and face indices in [0, #V).
#include <cstdio>
#include <cstdlib>
#include <descry/io/read_obj.hpp>
#include <descry/io/read_off.hpp>
#include <descry/io/read_ply.hpp>
#include <descry/io/read_stl.hpp>
#include <exception>
#include <string>
#include <string_view>

#include "harness.hpp"

namespace descry::fuzz {

namespace {
template <class Parse>
int run_reader(const char* harness, Parse parse, const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const EigenMesh m = parse(bytes, "fuzz");
    if (!m.V.allFinite()) violation(harness, "non-finite coordinate in a parsed mesh");
    if (m.V.cols() != 3 || m.F.cols() != 3) violation(harness, "wrong matrix shape");
    if (m.F.size() > 0 && (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.V.rows()))
      violation(harness, "face index outside [0, #V)");
  } catch (const IoError& e) {
    if (std::string_view(e.what()).find('\n') != std::string_view::npos)
      violation(harness, "multi-line message");
    if (e.file() != "fuzz") violation(harness, "IoError without the file name");
  }
  return 0;
}
}  // namespace

int read_off(const std::uint8_t* d, std::size_t n) { return run_reader("read_off", parse_off, d, n); }
int read_obj(const std::uint8_t* d, std::size_t n) { return run_reader("read_obj", parse_obj, d, n); }
int read_ply(const std::uint8_t* d, std::size_t n) { return run_reader("read_ply", parse_ply, d, n); }
int read_stl(const std::uint8_t* d, std::size_t n) { return run_reader("read_stl", parse_stl, d, n); }

}  // namespace descry::fuzz
