// SPDX-License-Identifier: MPL-2.0
// Voxelisation of open meshes by the generalised winding number (voxelize's winding path):
// the box and column solver against the previous exact per-voxel evaluation (kept below, verbatim, as
// `legacy::voxelize_exact_per_voxel`) and against the closed path on the same mesh with its holes
// closed, all in the same binary. Meshes: three CGAL meshes with holes and a generated sphere with
// holes (~80K faces); N_g = 64, 128, 200.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <descry/io/read_mesh.hpp>
#include <descry/voxel/voxelize.hpp>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/meshes.hpp"

namespace legacy {
using namespace descry;
// The winding path as it was before the column solver (commit afe752a): every voxel centre inside
// the holes' influence balls evaluated exactly. Identical to the library's closed path.
template <TriangleMesh M>
VoxelSpans voxelize_exact_per_voxel(const M& mesh, const VoxelGrid& grid, const VoxelizeOptions& opts = {}) {
  check_voxel_grid(grid, "voxelize");
  check_nonempty(mesh, "voxelize");
  // check_mesh's checks are fused into the vertex and face passes below (same messages).
  const Index nx = grid.dims[0], ny = grid.dims[1], nz = grid.dims[2];
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  const double inv_cell = 1.0 / grid.cell;
  const bool identity = grid.rotation.isIdentity(0.0);
  // Vertex positions in grid cell units (origin at the grid corner).
  auto to_cells = [&](Index v) {
    const Vector3 p = position(mesh, v);
    return Vector3(((identity ? p : Vector3(grid.rotation * p)) - grid.origin) * inv_cell);
  };
  // One pass over the vertices: finiteness, cell coordinates and their snapped projection. The
  // lattice resolution is first chosen for the grid itself; a vertex farther out than it can
  // represent exactly triggers a second pass at the resolution of the true extent. Cap apexes are
  // means of vertices, so that extent also bounds them.
  detail::ColumnRasteriser R(grid, 0.0);
  // The vertex table lives in a byte buffer that the sorted crossings reuse once it is no longer
  // needed: one block of fresh pages instead of two (page faults are a tenth of the run time of a
  // one-shot call at N_g = 200 when the allocator returns freed blocks to the system).
  using VertexP = detail::ColumnRasteriser::P;
  const std::size_t arena_bytes = sizeof(VertexP) * static_cast<std::size_t>(nv);
  std::unique_ptr<std::byte[]> arena(new std::byte[arena_bytes]);
  VertexP* const S = reinterpret_cast<VertexP*>(arena.get());
  std::uninitialized_default_construct_n(S, static_cast<std::size_t>(nv));
  double max_abs = 0.0;
  {
    const double reach = R.reach();
    bool far = false;
    for (Index v = 0; v < nv; ++v) {
      const Vector3 p = position(mesh, v);
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        throw InvalidMeshError("voxelize: vertex " + std::to_string(v) + " has a non-finite coordinate", {v});
      const Vector3 u(((identity ? p : Vector3(grid.rotation * p)) - grid.origin) * inv_cell);
      const double a = std::max(std::abs(u.x()), std::abs(u.y()));
      max_abs = std::max(max_abs, a);
      if (a < reach)
        S[v] = {R.snap(u.x()), R.snap(u.y()), u.z(), detail::splitmix64(static_cast<std::uint64_t>(v))};
      else
        far = true;
    }
    if (far) {
      R = detail::ColumnRasteriser(grid, max_abs);
      for (Index v = 0; v < nv; ++v) {
        const Vector3 u = to_cells(v);
        S[v] = {R.snap(u.x()), R.snap(u.y()), u.z(), detail::splitmix64(static_cast<std::uint64_t>(v))};
      }
    }
  }
  detail::ColumnRasteriser::RawBuffer raw(2 * static_cast<std::size_t>(grid.num_columns()) + 1024);
  detail::CycleHash cycle;  // even-odd rule
  std::uint64_t nonzero_hash = 0;
  const bool even_odd_cycle = opts.fill == FillRule::even_odd;
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    // One (never taken) branch for all six checks; the message is worked out when it is.
    const auto unv = static_cast<std::uint32_t>(nv);
    const bool bad = (static_cast<std::uint32_t>(t[0]) >= unv) | (static_cast<std::uint32_t>(t[1]) >= unv) |
                     (static_cast<std::uint32_t>(t[2]) >= unv) | (t[0] == t[1]) | (t[1] == t[2]) |
                     (t[0] == t[2]);
    if (bad) [[unlikely]] {
      for (int k = 0; k < 3; ++k)
        if (t[k] < 0 || t[k] >= nv)
          throw InvalidMeshError("voxelize: face " + std::to_string(f) + " has vertex index " +
                                     std::to_string(t[k]) + " outside [0, " + std::to_string(nv) + ")",
                                 {f});
      throw InvalidMeshError(
          "voxelize: face " + std::to_string(f) + " repeats a vertex (run drop_degenerate_faces first)", {f});
    }
    if (even_odd_cycle) {
      cycle.add_face(t, opts.fill);
    } else {
      // Directed edge (u, v) adds g(u) k(v) - g(v) k(u) (k = the vertex hash, g = its high half):
      // antisymmetric, so an edge traversed both ways cancels exactly; per face three products.
      const std::uint64_t ka = S[t[0]].key, kb = S[t[1]].key, kc = S[t[2]].key;
      nonzero_hash += (ka >> 32) * (kb - kc) + (kb >> 32) * (kc - ka) + (kc >> 32) * (ka - kb);
    }
    R.rasterise(S[t[0]], S[t[1]], S[t[2]], 1, raw);
  }

  bool winding = opts.method == InsideTest::winding;
  if (!winding && (even_odd_cycle ? !cycle.zero() : nonzero_hash != 0)) {
    if (opts.method == InsideTest::automatic) {
      winding = true;
    } else {
      const auto be = boundary_edges(mesh, opts.fill);
      std::string msg =
          "voxelize: the mesh is not closed (" + std::to_string(be.size()) + " boundary or unmatched edges";
      std::vector<std::int64_t> elems;
      if (!be.empty()) {
        msg += ", e.g. edge " + std::to_string(be[0].from) + "-" + std::to_string(be[0].to);
        elems = {be[0].from, be[0].to};
      }
      msg +=
          "); use the generalised winding number: VoxelizeOptions::method = InsideTest::winding "
          "(or InsideTest::automatic; CLI: --winding)";
      throw InvalidMeshError(msg, std::move(elems));
    }
  }

  // Boundary caps (winding path): a cone from the mean of each boundary component.
  struct Cap {
    Vector3 a, b, c;  // cell units
    Index weight;
  };
  struct Zone {
    Vector3 centre;  // cell units
    double radius;   // cell units
  };
  std::vector<Cap> caps;
  std::vector<Zone> zones;
  std::vector<Vector3> apex;
  std::vector<std::size_t> cap_offset;
  std::vector<double> cap_area, cap_radius;
  if (winding) {
    std::vector<Vector3> U(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) U[v] = to_cells(v);
    const auto be = boundary_edges(mesh, FillRule::nonzero);
    // Union-find over boundary vertices.
    std::vector<Index> parent(static_cast<std::size_t>(nv), -1);
    auto find = [&](Index x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const auto& e : be)
      for (Index x : {e.from, e.to})
        if (parent[x] < 0) parent[x] = x;
    for (const auto& e : be) {
      const Index ra = find(e.from), rb = find(e.to);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    std::vector<Index> comp_of(static_cast<std::size_t>(nv), -1);
    std::vector<Vector3> sum;
    std::vector<Index> cnt;
    for (Index v = 0; v < nv; ++v) {
      if (parent[v] < 0) continue;
      const Index r = find(v);
      if (comp_of[r] < 0) {
        comp_of[r] = static_cast<Index>(sum.size());
        sum.push_back(Vector3::Zero());
        cnt.push_back(0);
      }
      comp_of[v] = comp_of[r];
      sum[comp_of[v]] += U[v];
      ++cnt[comp_of[v]];
    }
    const std::size_t ncomp = sum.size();
    apex.resize(ncomp);
    for (std::size_t k = 0; k < ncomp; ++k) apex[k] = sum[k] / double(cnt[k]);
    std::vector<double> area(ncomp, 0.0), radius(ncomp, 0.0);
    for (Index v = 0; v < nv; ++v)
      if (comp_of[v] >= 0)
        radius[comp_of[v]] = std::max(radius[comp_of[v]], (U[v] - apex[comp_of[v]]).norm());
    // Caps grouped by component (cap_offset is CSR over components).
    std::vector<std::size_t> order(be.size());
    for (std::size_t e = 0; e < be.size(); ++e) order[e] = e;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return comp_of[be[x].from] < comp_of[be[y].from]; });
    cap_offset.assign(ncomp + 1, 0);
    for (std::size_t idx : order) {
      const auto& e = be[idx];
      const Index k = comp_of[e.from];
      // Edge from->to of S is cancelled by the cap triangle (apex, to, from).
      caps.push_back({apex[k], U[e.to], U[e.from], e.multiplicity});
      ++cap_offset[static_cast<std::size_t>(k) + 1];
      area[k] += 0.5 * e.multiplicity * (U[e.to] - apex[k]).cross(U[e.from] - apex[k]).norm();
    }
    for (std::size_t k = 0; k < ncomp; ++k) cap_offset[k + 1] += cap_offset[k];
    // |w_D| < 1/2 outside the zones: component k gets the share 0.45 * A_k / sum A of the budget,
    // so every zone radius is R_k + sqrt(sum A / (4 pi 0.45)).
    double total_area = 0.0;
    for (double a : area) total_area += a;
    const double reach = std::sqrt(total_area / (4.0 * std::numbers::pi * 0.45));
    for (std::size_t k = 0; k < ncomp; ++k) {
      zones.push_back({apex[k], radius[k] + reach + 1.0});
      cap_area.push_back(area[k]);
      cap_radius.push_back(radius[k]);
    }
  }
  for (const Cap& c : caps) {
    auto sp = [&](const Vector3& p) {
      return detail::ColumnRasteriser::P{R.snap(p.x()), R.snap(p.y()), p.z(), 0};
    };
    R.rasterise(sp(c.a), sp(c.b), sp(c.c), c.weight, raw);
  }

  // Counting sort of the crossings by column.
  const std::size_t ncols = static_cast<std::size_t>(grid.num_columns());
  std::vector<Index> offset(ncols + 1, 0);
  for (const auto& r : raw) ++offset[static_cast<std::size_t>(r.col) + 1];
  for (std::size_t c = 0; c < ncols; ++c) offset[c + 1] += offset[c];
  // Into the vertex table's storage when it is large enough (it is for any closed mesh of more
  // than a few faces per crossing), placed backwards from each column's end (stable, no second
  // offset array); offset[c + 1] then holds the start of column c and is shifted into place.
  std::unique_ptr<detail::ColumnCrossing[]> own;
  detail::ColumnCrossing* cross_data;
  if (raw.size * sizeof(detail::ColumnCrossing) <= arena_bytes) {
    cross_data = reinterpret_cast<detail::ColumnCrossing*>(arena.get());
    std::uninitialized_default_construct_n(cross_data, raw.size);
  } else {
    own.reset(new detail::ColumnCrossing[raw.size]);
    cross_data = own.get();
  }
  for (const detail::ColumnRasteriser::Raw* r = raw.end(); r != raw.begin();) {
    --r;
    cross_data[--offset[static_cast<std::size_t>(r->col) + 1]] = {r->z, r->delta};
  }
  for (std::size_t c = 0; c < ncols; ++c) offset[c] = offset[c + 1];
  offset[ncols] = static_cast<Index>(raw.size);
  const std::span<detail::ColumnCrossing> cross(cross_data, raw.size);
  raw = detail::ColumnRasteriser::RawBuffer(0);

  // Zone intervals per column (winding path).
  struct ZoneRun {
    Index col, k0, k1;
  };
  std::vector<ZoneRun> zone_runs;
  for (const Zone& z : zones) {
    const double r = z.radius;
    const Index ia = std::max<Index>(0, static_cast<Index>(std::floor(z.centre.x() - r - 0.5)));
    const Index ib = std::min<Index>(nx - 1, static_cast<Index>(std::ceil(z.centre.x() + r - 0.5)));
    const Index ja = std::max<Index>(0, static_cast<Index>(std::floor(z.centre.y() - r - 0.5)));
    const Index jb = std::min<Index>(ny - 1, static_cast<Index>(std::ceil(z.centre.y() + r - 0.5)));
    for (Index j = ja; j <= jb; ++j)
      for (Index i = ia; i <= ib; ++i) {
        const double dx = i + 0.5 - z.centre.x(), dy = j + 0.5 - z.centre.y();
        const double h2 = r * r - dx * dx - dy * dy;
        if (h2 <= 0.0) continue;
        const double h = std::sqrt(h2);
        const Index k0 = std::max<Index>(0, static_cast<Index>(std::floor(z.centre.z() - h - 0.5)));
        const Index k1 = std::min<Index>(nz, static_cast<Index>(std::ceil(z.centre.z() + h - 0.5)) + 1);
        if (k0 < k1) zone_runs.push_back({j * nx + i, k0, k1});
      }
  }
  std::sort(zone_runs.begin(), zone_runs.end(), [](const ZoneRun& a, const ZoneRun& b) {
    return a.col < b.col || (a.col == b.col && a.k0 < b.k0);
  });

  VoxelSpans out;
  out.grid = grid;
  out.spans.reserve(cross.size() / 2 + 16);  // a closed surface: about two crossings per span
  out.crossings = static_cast<std::int64_t>(cross.size());
  out.used_winding = winding;
  const bool even_odd = !winding && opts.fill == FillRule::even_odd;
  auto inside = [&](Index w) { return even_odd ? (w & 1) != 0 : w != 0; };
  std::vector<std::pair<Index, Index>> base;  // J != 0 runs of one column
  std::vector<std::size_t> pending;
  auto cap_winding = [&](std::size_t q, const Vector3& p) {
    double w = 0.0;
    for (std::size_t t = cap_offset[q]; t < cap_offset[q + 1]; ++t) {
      const Cap& c = caps[t];
      w += c.weight * detail::solid_angle(c.a - p, c.b - p, c.c - p);
    }
    return w / (4.0 * std::numbers::pi);
  };
  std::size_t zr = 0;
  for (std::size_t col = 0; col < ncols; ++col) {
    const Index lo = offset[col], hi = offset[col + 1];
    const bool has_zone = zr < zone_runs.size() && static_cast<std::size_t>(zone_runs[zr].col) == col;
    if (lo == hi && !has_zone) continue;
    auto* first = cross.data() + lo;
    auto* last = cross.data() + hi;
    if (hi - lo <= 16) {  // insertion sort: most columns have 2-6 crossings
      for (auto* p = first + 1; p < last; ++p)
        for (auto* q = p; q > first && q->z < (q - 1)->z; --q) std::swap(*q, *(q - 1));
    } else {
      std::sort(first, last, [](const auto& a, const auto& b) { return a.z < b.z; });
    }
    const Index i = static_cast<Index>(col % static_cast<std::size_t>(nx));
    const Index j = static_cast<Index>(col / static_cast<std::size_t>(nx));
    base.clear();
    Index w = 0;
    double zin = 0.0;
    for (auto* p = first; p < last; ++p) {
      const bool was = inside(w);
      w += p->delta;
      const bool is = inside(w);
      if (!was && is) zin = p->z;
      if (was && !is) {
        const Index kb = detail::first_centre_at_or_above(zin, nz),
                    ke = detail::first_centre_at_or_above(p->z, nz);
        if (kb < ke) base.emplace_back(kb, ke);
      }
    }
    if (!has_zone) {
      for (const auto& [kb, ke] : base) detail::emit_span(out.spans, out.occupied, i, j, kb, ke);
      continue;
    }
    // Winding path near holes: exact w_S = J - w_D at every centre of the zone runs.
    Index cursor = 0;
    auto emit_base = [&](Index upto) {
      for (const auto& [kb, ke] : base)
        detail::emit_span(out.spans, out.occupied, i, j, std::max(kb, cursor), std::min(ke, upto));
    };
    const auto* cp = first;
    Index J = 0;
    for (; zr < zone_runs.size() && static_cast<std::size_t>(zone_runs[zr].col) == col; ++zr) {
      const Index k0 = std::max(zone_runs[zr].k0, cursor), k1 = zone_runs[zr].k1;
      if (k0 >= k1) continue;
      emit_base(k0);
      for (Index k = k0; k < k1; ++k) {
        const double zc = k + 0.5;
        while (cp < last && cp->z <= zc) J += (cp++)->delta;
        const Vector3 p(i + 0.5, j + 0.5, zc);
        // Exact solid angles of the caps that can matter (bound > 0.02); the others only through
        // their bound |w_k| <= A_k / (4 pi (|p - c_k| - R_k)^2), evaluated too if still undecided.
        double wd = 0.0, rest = 0.0;
        pending.clear();
        for (std::size_t q = 0; q + 1 < cap_offset.size(); ++q) {
          const double gap = (p - apex[q]).norm() - cap_radius[q];
          const double b = gap > 0.0 ? cap_area[q] / (4.0 * std::numbers::pi * gap * gap) : infinity;
          if (b > 0.02) {
            wd += cap_winding(q, p);
          } else {
            rest += b;
            pending.push_back(q);
          }
        }
        const double margin = std::abs(double(J) - wd) - 0.5;
        if (std::abs(margin) <= rest) {
          for (std::size_t q : pending) wd += cap_winding(q, p);
        }
        ++out.winding_evaluations;
        if (std::abs(double(J) - wd) > 0.5) detail::emit_span(out.spans, out.occupied, i, j, k, k + 1);
      }
      cursor = k1;
    }
    emit_base(nz);
  }
  return out;
}
}  // namespace legacy

using namespace descry;

namespace {

// Removes the faces whose centroid direction is within `angle` of any of `dirs`: round holes.
EigenMesh cut_holes(const EigenMesh& m, const std::vector<Vector3>& dirs, double angle) {
  std::vector<Index> keep;
  for (Index f = 0; f < num_faces(m); ++f) {
    const Vector3 c =
        (Vector3(m.V.row(m.F(f, 0))) + Vector3(m.V.row(m.F(f, 1))) + Vector3(m.V.row(m.F(f, 2))))
            .normalized();
    bool cut = false;
    for (const Vector3& d : dirs) cut = cut || c.dot(d.normalized()) > std::cos(angle);
    if (!cut) keep.push_back(f);
  }
  EigenMesh out;
  out.V = m.V;
  out.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) out.F.row(static_cast<Eigen::Index>(i)) = m.F.row(keep[i]);
  return out;
}

// The mesh with every boundary loop closed by a fan from the mean of its vertices (the same cone
// caps the winding path uses): a closed mesh for the closed-path baseline.
EigenMesh close_holes(const EigenMesh& m) {
  const auto be = boundary_edges(m);
  std::vector<Index> parent(static_cast<std::size_t>(num_vertices(m)), -1);
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : be)
    for (Index x : {e.from, e.to})
      if (parent[x] < 0) parent[x] = x;
  for (const auto& e : be) parent[find(e.from)] = find(e.to);
  std::map<Index, std::pair<Vector3, int>> mean;
  for (Index v = 0; v < num_vertices(m); ++v)
    if (parent[v] >= 0) {
      auto& [s, n] = mean.try_emplace(find(v), Vector3::Zero(), 0).first->second;
      s += Vector3(m.V.row(v));
      ++n;
    }
  EigenMesh out;
  out.V.resize(m.V.rows() + static_cast<Eigen::Index>(mean.size()), 3);
  out.V.topRows(m.V.rows()) = m.V;
  std::map<Index, Index> apex;
  Index next = num_vertices(m);
  for (const auto& [r, sn] : mean) {
    out.V.row(next) = (sn.first / sn.second).transpose();
    apex[r] = next++;
  }
  std::int64_t extra = 0;
  for (const auto& e : be) extra += e.multiplicity;
  out.F.resize(m.F.rows() + extra, 3);
  out.F.topRows(m.F.rows()) = m.F;
  Eigen::Index f = m.F.rows();
  for (const auto& e : be)
    for (Index k = 0; k < e.multiplicity; ++k) out.F.row(f++) << apex[find(e.from)], e.to, e.from;
  return out;
}

struct Case {
  EigenMesh open, closed;
  bool ok = false;
  std::string error;
};

const Case& mesh_case(int id) {
  static std::map<int, Case> cache;
  auto it = cache.find(id);
  if (it != cache.end()) return it->second;
  Case c;
  try {
    if (id < 3) {
      static const char* names[] = {"meshes/elephant-with-holes.off", "meshes/holes.off",
                                    "meshes/mech-holes-shark.off"};
      c.open = read_mesh(test::cgal_mesh(names[id]));
      c.closed = close_holes(c.open);
    } else {
      c.closed = test::icosphere(6);  // 81920 faces
      c.open = cut_holes(c.closed, {{0, 0, 1}, {1, 0, 0}, {0, -1, 0.3}, {-1, 1, -1}, {0.2, 0.4, -1}}, 0.35);
    }
    c.ok = true;
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  return cache.emplace(id, std::move(c)).first->second;
}

enum Method { Solver, OldPerVoxel, ClosedPath };

// DESCRY_BENCH_LARGE=1: every per-voxel baseline and label check (see old_cases).
bool large() {
  const char* e = std::getenv("DESCRY_BENCH_LARGE");
  return e && std::string(e) != "0" && std::string(e) != "";
}

template <Method M>
void BM_WindingVoxelize(benchmark::State& st) {
  const Case& c = mesh_case(static_cast<int>(st.range(0)));
  if (!c.ok) {
    st.SkipWithError(c.error.c_str());
    return;
  }
  VoxelGridOptions o;
  o.resolution = static_cast<Index>(st.range(1));
  // One grid for all three methods: the one of the open mesh (the caps stay inside its box).
  const VoxelGrid g = make_voxel_grid(c.open, o);
  VoxelSpans v;
  for (auto _ : st) {
    if constexpr (M == Solver)
      v = voxelize(c.open, g, {InsideTest::winding});
    else if constexpr (M == OldPerVoxel)
      v = legacy::voxelize_exact_per_voxel(c.open, g, {InsideTest::winding});
    else
      v = voxelize(c.closed, g);
    benchmark::DoNotOptimize(v.spans.data());
  }
  st.counters["occupied"] = double(v.occupied);
  st.counters["faces"] = double(num_faces(M == ClosedPath ? c.closed : c.open));
  st.counters["evaluations"] = double(v.winding_evaluations);
  st.counters["reference_evals"] = double(v.winding_reference_evaluations);
  st.counters["gradient_bounds"] = double(v.winding_gradient_bounds);
  st.counters["box_evals"] = double(v.winding_box_evaluations);
  if constexpr (M == Solver) {
    // The labels must be those of the per-voxel evaluation (checked once, outside the timing, at
    // the grids where the old method is affordable).
    if (st.range(1) <= (large() ? 128 : 64)) {
      const auto ref = legacy::voxelize_exact_per_voxel(c.open, g, {InsideTest::winding});
      st.counters["same_as_old"] = ref.spans == v.spans ? 1.0 : 0.0;
    }
  }
}

// Args: mesh (0 elephant-with-holes, 1 holes, 2 mech-holes-shark, 3 sphere with 5 holes), N_g.
void cases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"mesh", "grid"});
  for (int m = 0; m < 4; ++m)
    for (int n : {64, 128, 200}) b->Args({m, n});
  b->Unit(benchmark::kMillisecond);
}
// The per-voxel baseline takes 20-90 s per mesh at N_g = 200 (200 s in all): by default only the
// elephant there, so that the whole suite stays within ~10 minutes; DESCRY_BENCH_LARGE=1 runs all.
void old_cases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"mesh", "grid"});
  for (int m = 0; m < 4; ++m)
    for (int n : {64, 128, 200})
      if (n < 200 || m == 0 || large()) b->Args({m, n});
  b->Unit(benchmark::kMillisecond);
  b->Iterations(1);  // seconds per call at N_g = 200
}

}  // namespace

BENCHMARK_TEMPLATE(BM_WindingVoxelize, Solver)->Apply(cases);
BENCHMARK_TEMPLATE(BM_WindingVoxelize, ClosedPath)->Apply(cases);
BENCHMARK_TEMPLATE(BM_WindingVoxelize, OldPerVoxel)->Apply(old_cases);

BENCHMARK_MAIN();
