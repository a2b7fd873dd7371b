// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Marching tetrahedra on a regular grid: the zero level set of an implicit solid as a closed,
/// consistently oriented, 2-manifold triangle mesh.
///
/// Every grid cube is split into the six Kuhn (Freudenthal) tetrahedra around its main
/// diagonal; this split is the same in neighbouring cubes, so the piecewise-linear level set is
/// watertight. Grid values are never taken as exactly zero (zero counts as outside), so each
/// crossing tetrahedron holds one triangle or one quad and the output is a 2-manifold for each
/// component - unlike marching cubes there are no ambiguous cases. Vertices are placed by linear
/// interpolation, clamped a little away from the grid points so no triangle is exactly degenerate.
///
/// Cost: O(grid points x nearby primitives) for the samples (primitives are culled per 8^3
/// block), O(crossing cells) for the triangles; memory two grid layers of edge ids.

#include <array>
#include <cmath>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/synth/implicit.hpp"

namespace descry::synth {

/// Where and how finely to sample.
struct PolygonizeOptions {
  double cell = 0.01;                       ///< grid spacing, metres (> 0)
  Vector3 offset = Vector3::Zero();         ///< grid shift in cells, each in [0,1) (jitter between frames)
  double interpolation_clamp = 0.02;        ///< crossing parameter kept in [c, 1-c]
  long long max_grid_points = 200'000'000;  ///< refuse larger grids (ResourceError)
};

/// Samples of an implicit solid on a regular grid: value(i,j,k) at origin + h*(i,j,k).
struct GridSamples {
  Vector3 origin = Vector3::Zero();
  double h = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> values;  ///< x fastest
  float at(int i, int j, int k) const {
    return values[static_cast<std::size_t>(i) +
                  static_cast<std::size_t>(nx) * (j + static_cast<std::size_t>(ny) * k)];
  }
};

/// Samples `s` on a grid covering its bounds with two empty cells of margin.
/// \throws InvalidArgument for a non-positive cell or an empty solid; ResourceError for a grid
///         larger than `max_grid_points`.
inline GridSamples sample_grid(const ImplicitSurface& s, const PolygonizeOptions& opt) {
  if (!(opt.cell > 0) || !std::isfinite(opt.cell))
    throw InvalidArgument("polygonize: cell size must be positive");
  if (s.primitives.empty()) throw InvalidArgument("polygonize: the implicit solid has no primitives");
  const Box3 b = s.bounds();
  double max_blend = 0;
  for (const Primitive& p : s.primitives) max_blend = std::max(max_blend, p.blend);
  GridSamples g;
  g.h = opt.cell;
  const double pad = 2.0 * g.h + max_blend;
  g.origin = b.lo - Vector3::Constant(pad) - opt.offset * g.h;
  const Vector3 ext = b.hi - g.origin + Vector3::Constant(pad);
  g.nx = static_cast<int>(std::ceil(ext.x() / g.h)) + 1;
  g.ny = static_cast<int>(std::ceil(ext.y() / g.h)) + 1;
  g.nz = static_cast<int>(std::ceil(ext.z() / g.h)) + 1;
  const long long total = static_cast<long long>(g.nx) * g.ny * g.nz;
  if (total > opt.max_grid_points)
    throw ResourceError("polygonize: grid of " + std::to_string(total) + " points exceeds the limit of " +
                        std::to_string(opt.max_grid_points) + " (increase the cell size)");
  g.values.assign(static_cast<std::size_t>(total), 0.0f);
  std::vector<Box3> boxes;
  boxes.reserve(s.primitives.size());
  for (const Primitive& p : s.primitives) boxes.push_back(primitive_bounds(p));
  // A primitive farther than `margin` from a block cannot change the smooth union anywhere the
  // value is below margin - blend, which covers every grid edge that crosses the surface.
  const double margin = 4.0 * g.h + 2.0 * max_blend;
  const float far_value = static_cast<float>(margin);
  constexpr int B = 8;
  std::vector<int> cand;
  for (int bk = 0; bk < g.nz; bk += B)
    for (int bj = 0; bj < g.ny; bj += B)
      for (int bi = 0; bi < g.nx; bi += B) {
        const int ei = std::min(bi + B, g.nx), ej = std::min(bj + B, g.ny), ek = std::min(bk + B, g.nz);
        Box3 blk;
        blk.extend(g.origin + g.h * Vector3(bi, bj, bk));
        blk.extend(g.origin + g.h * Vector3(ei - 1, ej - 1, ek - 1));
        cand.clear();
        for (std::size_t p = 0; p < boxes.size(); ++p) {
          const Vector3 gap = (boxes[p].lo - blk.hi).cwiseMax(blk.lo - boxes[p].hi).cwiseMax(0.0);
          if (gap.norm() < margin) cand.push_back(static_cast<int>(p));
        }
        for (int k = bk; k < ek; ++k)
          for (int j = bj; j < ej; ++j)
            for (int i = bi; i < ei; ++i) {
              float v = far_value;
              if (!cand.empty()) {
                const Vector3 x = g.origin + g.h * Vector3(i, j, k);
                double d = primitive_distance(s.primitives[cand[0]], x);
                for (std::size_t c = 1; c < cand.size(); ++c) {
                  const Primitive& pr = s.primitives[cand[c]];
                  d = smooth_min(d, primitive_distance(pr, x), pr.blend);
                }
                v = static_cast<float>(std::min(d, margin));
              }
              g.values[static_cast<std::size_t>(i) +
                       static_cast<std::size_t>(g.nx) * (j + static_cast<std::size_t>(g.ny) * k)] = v;
            }
      }
  return g;
}

/// Marching tetrahedra over grid samples: the surface {value = 0}, faces counter-clockwise seen
/// from outside (positive values). All components are returned.
inline EigenMesh marching_tetrahedra(const GridSamples& g, double interpolation_clamp = 0.02) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  if (nx < 2 || ny < 2 || nz < 2) return {};
  // The 7 lattice directions of Kuhn tetrahedron edges, and the 6 tetrahedra (corner bit codes
  // x=1, y=2, z=4) as monotone paths 0 -> e_a -> e_a+e_b -> 7.
  static constexpr int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  auto dir_index = [](int code) {  // code in 1..7 -> 0..6
    return code - 1;
  };
  const std::size_t layer = static_cast<std::size_t>(nx) * ny * 7;
  std::vector<Index> ids[2] = {std::vector<Index>(layer, -1), std::vector<Index>(layer, -1)};
  std::vector<Vector3> verts;
  std::vector<std::array<Index, 3>> tris;
  const double c = std::clamp(interpolation_clamp, 0.0, 0.49);
  auto inside = [](float v) { return v < 0.0f; };
  auto corner = [&](int i, int j, int k, int code, int& ci, int& cj, int& ck) {
    ci = i + (code & 1);
    cj = j + ((code >> 1) & 1);
    ck = k + ((code >> 2) & 1);
  };
  for (int k = 0; k + 1 < nz; ++k) {
    std::fill(ids[(k + 1) & 1].begin(), ids[(k + 1) & 1].end(), -1);
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        float cv[8];
        int n_in = 0;
        for (int q = 0; q < 8; ++q) {
          int ci, cj, ck;
          corner(i, j, k, q, ci, cj, ck);
          cv[q] = g.at(ci, cj, ck);
          n_in += inside(cv[q]);
        }
        if (n_in == 0 || n_in == 8) continue;
        auto edge_vertex = [&](int qa, int qb) -> Index {
          // qa < qb componentwise (monotone path), so the edge starts at corner qa.
          int ai, aj, ak;
          corner(i, j, k, qa, ai, aj, ak);
          const int d = dir_index(qb - qa);
          std::vector<Index>& L = ids[ak & 1];
          const std::size_t slot = (static_cast<std::size_t>(ai) + static_cast<std::size_t>(nx) * aj) * 7 + d;
          if (L[slot] >= 0) return L[slot];
          int bi, bj, bk;
          corner(i, j, k, qb, bi, bj, bk);
          const double fa = cv[qa], fb = cv[qb];
          const double t = std::clamp(fa / (fa - fb), c, 1.0 - c);
          const Vector3 pa = g.origin + g.h * Vector3(ai, aj, ak), pb = g.origin + g.h * Vector3(bi, bj, bk);
          L[slot] = static_cast<Index>(verts.size());
          verts.push_back(pa + t * (pb - pa));
          return L[slot];
        };
        auto cpos = [](int q) { return Vector3(q & 1, (q >> 1) & 1, (q >> 2) & 1); };
        for (const auto& pm : perms) {
          const int tv[4] = {0, pm[0], pm[0] + pm[1], 7};
          int in_list[4], out_list[4], ni = 0, no = 0;
          for (int q : tv) (inside(cv[q]) ? in_list[ni++] : out_list[no++]) = q;
          if (ni == 0 || ni == 4) continue;
          auto edge = [&](int x, int y) { return x < y ? edge_vertex(x, y) : edge_vertex(y, x); };
          auto mid = [&](int x, int y) { return Vector3(0.5 * (cpos(x) + cpos(y))); };
          if (ni == 1 || ni == 3) {
            // The lone corner a and the three others; the triangle separates them.
            const int a = ni == 1 ? in_list[0] : out_list[0];
            const int* o = ni == 1 ? out_list : in_list;
            Index t3[3] = {edge(a, o[0]), edge(a, o[1]), edge(a, o[2])};
            const Vector3 n = (mid(a, o[1]) - mid(a, o[0])).cross(mid(a, o[2]) - mid(a, o[0]));
            // Normal must point from inside to outside.
            const double s = n.dot(cpos(o[0]) - cpos(a)) * (ni == 1 ? 1.0 : -1.0);
            if (s < 0) std::swap(t3[1], t3[2]);
            tris.push_back({t3[0], t3[1], t3[2]});
          } else {
            const int a = in_list[0], b = in_list[1], cc = out_list[0], d = out_list[1];
            Index q[4] = {edge(a, cc), edge(a, d), edge(b, d), edge(b, cc)};
            const Vector3 m0 = mid(a, cc), m1 = mid(a, d), m3 = mid(b, cc);
            const Vector3 n = (m1 - m0).cross(m3 - m0);
            if (n.dot(cpos(cc) + cpos(d) - cpos(a) - cpos(b)) < 0) std::swap(q[1], q[3]);
            // Split along the shorter diagonal.
            if ((verts[q[0]] - verts[q[2]]).squaredNorm() <= (verts[q[1]] - verts[q[3]]).squaredNorm()) {
              tris.push_back({q[0], q[1], q[2]});
              tris.push_back({q[0], q[2], q[3]});
            } else {
              tris.push_back({q[0], q[1], q[3]});
              tris.push_back({q[1], q[2], q[3]});
            }
          }
        }
      }
  }
  EigenMesh m;
  m.V.resize(static_cast<Index>(verts.size()), 3);
  for (std::size_t v = 0; v < verts.size(); ++v) m.V.row(static_cast<Index>(v)) = verts[v].transpose();
  m.F.resize(static_cast<Index>(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f)
    m.F.row(static_cast<Index>(f)) << tris[f][0], tris[f][1], tris[f][2];
  return m;
}

/// Samples and polygonises in one call (all components).
/// \throws as sample_grid.
inline EigenMesh polygonize(const ImplicitSurface& s, const PolygonizeOptions& opt = {}) {
  return marching_tetrahedra(sample_grid(s, opt), opt.interpolation_clamp);
}

}  // namespace descry::synth
