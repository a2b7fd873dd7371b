// SPDX-License-Identifier: MPL-2.0
#pragma once
// Frame folders for the sequence tests: an OFF writer, a fresh scratch folder, and a toy "walk".

#include <cmath>
#include <cstdint>
#include <descry/mesh/eigen_mesh.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/meshes.hpp"

namespace descry::test {

/// Writes `m` as an ASCII OFF file with 17 significant digits (coordinates round-trip).
inline void write_off(const std::filesystem::path& p, const EigenMesh& m) {
  std::ofstream os(p);
  os.precision(17);
  os << "OFF\n" << m.V.rows() << " " << m.F.rows() << " 0\n";
  for (int v = 0; v < m.V.rows(); ++v) os << m.V(v, 0) << " " << m.V(v, 1) << " " << m.V(v, 2) << "\n";
  for (int f = 0; f < m.F.rows(); ++f)
    os << "3 " << m.F(f, 0) << " " << m.F(f, 1) << " " << m.F(f, 2) << "\n";
}

/// An empty folder <tmp>/descry_test_sequence_<name> (removed first if it exists).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("descry_test_sequence_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A toy "walk": an ellipsoid whose x radius and height oscillate with the gait phase, so the
/// extent descriptor (height, max and mean horizontal radius) is a one-to-one function of it.
inline EigenMesh toy_frame(double phase) {
  EigenMesh m = icosphere(1);
  const double ax = 1.2 + 0.4 * std::sin(phase), az = 1.0 + 0.3 * std::cos(phase);
  m.V.col(0) *= ax;
  m.V.col(1) *= 0.5;
  m.V.col(2) *= az;
  return m;
}

/// A path <tmp>/descry_test_sequence_io/<name> (the folder is created).
inline std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "descry_test_sequence_io";
  std::filesystem::create_directories(dir);
  return dir / name;
}

/// The big-endian 32-bit word at byte `at` of `b` (PNG lengths and CRCs).
inline std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) |
         b[at + 3];
}

}  // namespace descry::test
