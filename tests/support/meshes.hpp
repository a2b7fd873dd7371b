// SPDX-License-Identifier: MPL-2.0
#pragma once
// Generated test meshes with known geometry and topology, and access to the CGAL data set.

#include <array>
#include <cmath>
#include <cstdlib>
#include <descry/mesh/eigen_mesh.hpp>
#include <filesystem>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace descry::test {

/// Folder holding CGAL's data/meshes (unpacked by scripts/setup.sh). Env DESCRY_CGAL_DATA wins.
inline std::filesystem::path cgal_data_dir() {
  if (const char* e = std::getenv("DESCRY_CGAL_DATA")) return e;
  return DESCRY_CGAL_DATA_DEFAULT;
}
/// Path of one CGAL mesh, e.g. cgal_mesh("meshes/torus.off"); throws if the data set is missing
/// (run scripts/setup.sh) so a test never passes by skipping.
inline std::filesystem::path cgal_mesh(const std::string& rel) {
  auto p = cgal_data_dir() / rel;
  if (!std::filesystem::exists(p))
    throw std::runtime_error("CGAL test mesh missing: " + p.string() + " (run scripts/setup.sh)");
  return p;
}

/// Flat nx by ny grid of squares split into triangles, spanning [0,w] x [0,h] at z = 0. Open, 1 boundary
/// loop.
inline EigenMesh grid(int nx, int ny, double w = 1.0, double h = 1.0) {
  EigenMesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.V.row(j * (nx + 1) + i) << w * i / nx, h * j / ny, 0.0;
  m.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

/// Unit icosphere (radius r) after `subdivisions` 1-to-4 splits: 10*4^s + 2 vertices, genus 0.
inline EigenMesh icosphere(int subdivisions, double r = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vector3> V = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                            {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = static_cast<Index>(V.size() - 1);
    };
    std::vector<std::array<Index, 3>> G;
    for (auto& f : F) {
      Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      G.push_back({f[0], ab, ca});
      G.push_back({f[1], bc, ab});
      G.push_back({f[2], ca, bc});
      G.push_back({ab, bc, ca});
    }
    F.swap(G);
  }
  EigenMesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) m.V.row(i) = (r * V[i]).transpose();
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < F.size(); ++i) m.F.row(i) << F[i][0], F[i][1], F[i][2];
  return m;
}

/// Torus around +Z with major radius R, minor radius r, nu by nv quads split in two. Genus 1.
inline EigenMesh torus(int nu, int nv, double R = 1.0, double r = 0.3) {
  EigenMesh m;
  m.V.resize(nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      m.V.row(i * nv + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v);
    }
  m.F.resize(2 * nu * nv, 3);
  int f = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                d = i * nv + (j + 1) % nv;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

/// Axis-aligned closed box [0,a] x [0,b] x [0,c], 8 vertices, 12 triangles, outward CCW.
inline EigenMesh box(double a = 1.0, double b = 1.0, double c = 1.0) {
  EigenMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << a * (i & 1), b * ((i >> 1) & 1), c * ((i >> 2) & 1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = 0 (normal -z)
      4, 5, 6, 5, 7, 6,     // z = c
      0, 1, 4, 1, 5, 4,     // y = 0
      2, 6, 3, 3, 6, 7,     // y = b
      0, 4, 2, 2, 4, 6,     // x = 0
      1, 3, 5, 3, 7, 5;     // x = a
  return m;
}

/// Regular tetrahedron, outward CCW.
inline EigenMesh tetrahedron() {
  EigenMesh m;
  m.V.resize(4, 3);
  m.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  return m;
}

/// Open cylinder of radius r and height h around +Z (two boundary loops), nu around, nv along.
inline EigenMesh cylinder(int nu, int nv, double r = 1.0, double h = 1.0) {
  EigenMesh m;
  m.V.resize(nu * (nv + 1), 3);
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * std::numbers::pi * i / nu;
      m.V.row(j * nu + i) << r * std::cos(u), r * std::sin(u), h * j / nv;
    }
  m.F.resize(2 * nu * nv, 3);
  int f = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

/// The disjoint union of two meshes as one (b's vertices moved by `shift_b`, its indices shifted):
/// a mesh with (at least) two components.
inline EigenMesh disjoint_union(const EigenMesh& a, const EigenMesh& b,
                                const Vector3& shift_b = Vector3::Zero()) {
  EigenMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, (b.V.rowwise() + shift_b.transpose());
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
  return m;
}

/// `m` translated by `t`.
inline EigenMesh translated(EigenMesh m, const Vector3& t) {
  m.V.rowwise() += t.transpose();
  return m;
}

/// `m` scaled by `scale`, rotated by `R` and translated by `t` (p -> scale R p + t): a similarity
/// transform for invariance tests.
inline EigenMesh rigidly_moved(const EigenMesh& m, double scale, const Eigen::Matrix3d& R, const Vector3& t) {
  EigenMesh out = m;
  for (Index v = 0; v < num_vertices(m); ++v)
    out.V.row(v) = (scale * R * Vector3(m.V.row(v).transpose()) + t).transpose();
  return out;
}

}  // namespace descry::test
