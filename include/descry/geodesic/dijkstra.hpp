// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Exact shortest paths on the edge graph of a triangle mesh (Euclidean edge lengths): the
/// `DijkstraGeodesics` model of `GeodesicBackend`.
///
/// Graph distances over-estimate surface geodesics ("metrication": on a regular grid the error
/// does not vanish under refinement; docs/algorithms.md, "Geodesics"), but they are exact, deterministic and
/// what Hilaga et al. integrate for the MRG's mu. Use `FastMarchingGeodesics` or the heat method
/// when the surface distance itself matters.
///
/// Performance notes (why the data structures are as they are):
/// - the graph is stored once, in CSR form, with the edge lengths precomputed next to the target
///   indices (one sequential stream per settled vertex). It is built straight from the face list
///   with counting sorts (edges bucketed by their smaller vertex, vertices radix-sorted by Morton
///   code) and no comparison sort over all edges: per-frame descriptors pay this set-up on every
///   frame, and on large meshes its cost is mostly first touches of fresh memory, so the scratch
///   is kept to one index per face side;
/// - vertices are renumbered internally along a Morton (Z-order) curve of their positions so that
///   the vertices a wavefront touches are close in memory (subdivided and scanned meshes are often
///   stored in an order with poor locality); results are mapped back to the caller's numbering;
/// - the priority queue is a 4-ary heap of (key, vertex) entries without decrease-key: a vertex
///   whose distance improves is pushed again and the stale entry is skipped when popped. On a
///   surface a vertex improves only ~0.1 times after its first label, so this costs ~10% extra
///   pops, while decrease-key would make every heap move write the moved vertex's heap position
///   into its (randomly placed) per-vertex slot. The heap holds the wavefront (O(sqrt N)
///   entries, a few KB, cache resident) and the only per-vertex data on the hot path is the
///   distance (8 bytes); the adjacency row of the next vertex is prefetched while the current
///   one is relaxed. The 4-ary decrease-key heap, a lazy binary heap and a radix heap stay
///   selectable (DijkstraHeap); docs/benchmarks.md compares them;
/// - distances are bit-identical across heaps and vertex orders: with non-negative weights and
///   round-to-nearest, fl(d + w) is monotone and >= d, so the labels are the unique fixed point
///   d[v] = min_u fl(d[u] + w(u, v)), whatever order ties are popped in. Predecessors can differ
///   between heaps only among exactly equally short alternatives;
/// - all per-query scratch lives in a `Workspace` the caller may reuse, so a query allocates
///   nothing but its result (and not even that with `distance_into`). No global state.
///
/// \code
/// descry::DijkstraGeodesics dj(mesh);
/// const std::array<descry::Index, 1> src{0};
/// descry::VertexField d = dj.distance(src);        // metres, +inf where unreachable
/// auto tree = dj.shortest_path_tree(src);          // predecessors, for paths
/// std::vector<descry::Index> path = descry::tree_path(tree, 42);
/// \endcode

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

/// Priority queue used by `DijkstraGeodesics`. All give bit-identical distances (see the class
/// notes); predecessors can differ between them only where two paths are exactly equally short.
enum class DijkstraHeap {
  quaternary,               ///< 4-ary heap without decrease-key: an improved vertex is pushed again and its
                            ///< stale entry skipped when popped (default, the fastest)
  quaternary_decrease_key,  ///< 4-ary heap with decrease-key through a position index per vertex
  lazy_binary,              ///< binary heap with duplicate entries, stale ones skipped on pop
  radix,  ///< monotone radix heap on the bits of the (non-negative) keys, stale entries skipped
};

/// Options of `DijkstraGeodesics`.
struct DijkstraOptions {
  /// Renumber vertices internally along a Morton curve of their positions, for memory locality.
  /// Results are always in the caller's numbering; this only changes speed (and, among exactly
  /// equally short alternatives, which predecessor a tree keeps).
  bool reorder_vertices = true;
  /// Priority queue implementation; all give identical distances.
  DijkstraHeap heap = DijkstraHeap::quaternary;
};

/// A shortest-path tree: `distance[v]` in metres (+inf where unreachable or beyond the radius) and
/// `predecessor[v]`, the previous vertex on a shortest path (-1 for sources and unreached vertices).
/// Both in the caller's vertex numbering.
struct DijkstraTree {
  VertexField distance;
  std::vector<Index> predecessor;
};

/// The vertices of the tree path from its source to `target`, source first; empty when `target`
/// was not reached. \throws InvalidArgument if `target` is outside [0, #V).
inline std::vector<Index> tree_path(const DijkstraTree& tree, Index target) {
  const auto nv = static_cast<Index>(tree.predecessor.size());
  if (target < 0 || target >= nv)
    throw InvalidArgument("tree_path: target vertex " + std::to_string(target) + " outside [0, " +
                          std::to_string(nv) + ")");
  std::vector<Index> path;
  if (!std::isfinite(tree.distance[target])) return path;
  // A tree has at most #V vertices on a path: the bound makes a corrupted tree fail, not hang.
  for (Index v = target; v != -1 && static_cast<Index>(path.size()) <= nv; v = tree.predecessor[v])
    path.push_back(v);
  if (static_cast<Index>(path.size()) > nv) throw InvalidArgument("tree_path: predecessor array has a cycle");
  std::reverse(path.begin(), path.end());
  return path;
}

namespace detail {

/// The vertex positions of `mesh` as a contiguous array (caller's numbering).
template <TriangleMesh M>
std::vector<Vector3> vertex_positions(const M& mesh) {
  std::vector<Vector3> p(static_cast<std::size_t>(num_vertices(mesh)));
  for (std::size_t v = 0; v < p.size(); ++v) p[v] = Vector3(position(mesh, static_cast<Index>(v)));
  return p;
}

/// The unique undirected edges of a mesh in CSR form, each in the row of its smaller endpoint:
/// row a, upper[offsets[a] .. offsets[a + 1]), holds the vertices b > a joined to a, ascending.
/// The entries are left uninitialised until filled (a vector would first zero them).
struct UpperEdgeRows {
  std::vector<Index> offsets;
  std::unique_ptr<Index[]> upper;
};

/// Sorts the short range [first, last) ascending: insertion sort for the usual vertex degrees,
/// std::sort when a row is long (a fan of many faces) so that no row costs quadratic time.
inline void sort_short_range(Index* first, Index* last) {
  if (last - first > 32) {
    std::sort(first, last);
    return;
  }
  for (Index* i = first + 1; i < last; ++i) {
    const Index x = *i;
    Index* j = i;
    for (; j > first && *(j - 1) > x; --j) *j = *(j - 1);
    *j = x;
  }
}

/// The upper edge rows of a checked mesh with `nv` vertices, without sorting the edges: every
/// face side goes into the row of its smaller vertex (a counting sort by vertex id), then each
/// row is sorted and its repeats (an interior edge is a side of two faces) dropped in place.
/// O(V + F) plus the per-row sorts; one Index per face side of scratch.
template <TriangleMesh M>
UpperEdgeRows upper_edge_rows(const M& mesh, Index nv) {
  const Index nf = num_faces(mesh);
  UpperEdgeRows r;
  r.offsets.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    for (int k = 0; k < 3; ++k) ++r.offsets[std::min(t[k], t[(k + 1) % 3]) + 1];
  }
  for (Index v = 0; v < nv; ++v) r.offsets[v + 1] += r.offsets[v];
  r.upper.reset(new Index[static_cast<std::size_t>(r.offsets[nv])]);
  // Filling advances offsets[a] to the end of a's bucket (the start of a + 1's).
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3];
      r.upper[r.offsets[std::min(a, b)]++] = std::max(a, b);
    }
  }
  Index begin = 0, out = 0;
  for (Index v = 0; v < nv; ++v) {
    const Index end = r.offsets[v];
    sort_short_range(r.upper.get() + begin, r.upper.get() + end);
    r.offsets[v] = out;
    for (Index j = begin; j < end; ++j)
      if (out == r.offsets[v] || r.upper[out - 1] != r.upper[j]) r.upper[out++] = r.upper[j];
    begin = end;
  }
  r.offsets[nv] = out;
  return r;
}

/// Morton (Z-order) code of each position: its cell in 2^21 - 1 cells per axis of the bounding
/// cube, the three cell coordinates' bits interleaved (x in bit 0, y in 1, z in 2) in 63 bits.
/// An extent that overflowed (finite coordinates near +-1e308) or is subnormal (scale = inf)
/// would make a cell NaN, whose conversion is undefined: then every code is 0.
inline std::vector<std::uint64_t> morton_codes(const std::vector<Vector3>& p) {
  std::vector<std::uint64_t> code(p.size(), 0);
  if (p.empty()) return code;
  Vector3 lo = p[0], hi = p[0];
  for (const Vector3& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double ext = (hi - lo).maxCoeff();
  const double scale =
      ext > 0 && std::isfinite(ext) && std::isfinite(2097151.0 / ext) ? 2097151.0 / ext : 0.0;
  if (scale == 0.0) return code;
  auto spread = [](std::uint64_t x) {  // bit i of x moves to bit 3i
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  auto cell = [&](double c, double l) {
    return static_cast<std::uint64_t>(std::min((c - l) * scale, 2097151.0));
  };
  for (std::size_t v = 0; v < p.size(); ++v) {
    const Vector3& q = p[v];
    code[v] =
        spread(cell(q.x(), lo.x())) | spread(cell(q.y(), lo.y())) << 1 | spread(cell(q.z(), lo.z())) << 2;
  }
  return code;
}

/// `order` (resized to key.size()) becomes the indices 0 .. n-1 sorted by key, equal keys in
/// ascending index: the order std::sort gives on (key, index) pairs. An LSD radix sort on bytes,
/// O(8 n) instead of O(n log n) comparisons; a byte that is the same in every key is skipped.
/// `scratch` is resized to n and left with unspecified contents.
inline void stable_sort_by_key(const std::vector<std::uint64_t>& key, std::vector<Index>& order,
                               std::vector<Index>& scratch) {
  const std::size_t n = key.size();
  order.resize(n);
  scratch.resize(n);
  if (n == 0) return;
  std::array<std::array<Index, 256>, 8> count{};
  for (const std::uint64_t k : key)
    for (int b = 0; b < 8; ++b) ++count[b][(k >> (8 * b)) & 0xff];
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(i);
  for (int b = 0; b < 8; ++b) {
    std::array<Index, 256>& c = count[b];
    if (c[(key[0] >> (8 * b)) & 0xff] == static_cast<Index>(n)) continue;  // one bucket: no change
    Index start = 0;
    for (Index& x : c) start += std::exchange(x, start);
    for (const Index v : order) scratch[c[(key[v] >> (8 * b)) & 0xff]++] = v;
    order.swap(scratch);
  }
}

}  // namespace detail

/// Dijkstra geodesics on the edge graph; models `GeodesicBackend`.
///
/// Preparation is O(V + F) (counting sorts: neighbour lists by vertex, Morton codes by byte);
/// each query is O((V + E) log V).
/// Memory: 24 bytes per undirected edge plus 12 bytes per vertex, plus, in each `Workspace`,
/// 8 bytes per vertex (12 with a tree) and the heap (16 bytes per entry; it holds the wavefront)
/// for the default heap, 32 bytes per vertex for the decrease-key heap.
class DijkstraGeodesics {
 public:
  using Options = DijkstraOptions;

  /// Per-thread scratch for queries: distances, heap and heap positions. Sized on first use and
  /// reused afterwards; one workspace must not be used by two threads at once.
  class Workspace {
   public:
    Workspace() = default;

   private:
    friend class DijkstraGeodesics;
    struct Entry {
      double key;
      Index v;
    };
    // Everything a relaxation touches for one vertex in one 16-byte slot (one cache access).
    struct Slot {
      double dist;
      Index pos;   // heap slot, -1 when not in the heap
      Index pred;  // internal predecessor id (only maintained by tree queries)
    };
    std::vector<Slot> slot_;
    std::vector<Entry> heap_;
    std::vector<Index> src_;  // sources, internal ids
    struct RadixEntry {
      std::uint64_t key;  // bit pattern of a non-negative double: ordered like the double
      Index v;
    };
    std::array<std::vector<RadixEntry>, 65> buckets_;
    // Default heap: distances and predecessors as plain arrays (8 bytes per vertex on the hot
    // path); the heap's storage is kept between queries.
    std::vector<double> dist_;
    std::vector<Index> pred_;
    std::vector<Entry> qheap_;
  };

  /// Prepares the edge graph of `mesh`.
  /// \tparam M a model of TriangleMesh.
  /// \throws InvalidMeshError for non-finite coordinates or bad face indices (check_mesh).
  template <TriangleMesh M>
  explicit DijkstraGeodesics(const M& mesh, Options opts = {}) : opts_(opts) {
    check_mesh(mesh, "DijkstraGeodesics");
    const std::vector<Vector3> p = detail::vertex_positions(mesh);
    nv_ = static_cast<Index>(p.size());
    build_order(p);
    build_csr(detail::upper_edge_rows(mesh, nv_), p);
  }

  /// #V of the prepared mesh.
  Index num_vertices() const { return nv_; }
  /// Number of undirected edges of the graph.
  Index num_edges() const { return static_cast<Index>(targets_.size() / 2); }
  const Options& options() const { return opts_; }

  /// Distances in metres from the nearest source to every vertex; +inf where unreachable.
  /// \throws InvalidArgument for an empty source list or a source outside [0, #V).
  VertexField distance(std::span<const Index> sources) const { return distance(sources, infinity); }

  /// Same, stopping the search at `radius` metres: vertices farther than `radius` are +inf; those
  /// within get exactly the values of the unbounded query.
  /// \throws InvalidArgument as above, or if `radius` is negative or NaN.
  VertexField distance(std::span<const Index> sources, double radius) const {
    Workspace ws;
    return distance(sources, radius, ws);
  }

  /// Same, with caller-provided scratch (no O(#V) allocation besides the result once warm).
  VertexField distance(std::span<const Index> sources, double radius, Workspace& ws) const {
    VertexField out(nv_);
    distance_into(sources, radius, ws, std::span<double>(out.data(), static_cast<std::size_t>(nv_)));
    return out;
  }

  /// Writes the #V distances into `out` (caller's numbering), allocation-free once `ws` is warm.
  /// \throws InvalidArgument as `distance`, or if `out.size() != #V`.
  void distance_into(std::span<const Index> sources, double radius, Workspace& ws,
                     std::span<double> out) const {
    if (out.size() != static_cast<std::size_t>(nv_))
      throw InvalidArgument("DijkstraGeodesics::distance_into: output has " + std::to_string(out.size()) +
                            " entries, the mesh " + std::to_string(nv_) + " vertices");
    run<false>(sources, radius, ws);
    if (opts_.heap == DijkstraHeap::quaternary) {
      const double* dd = ws.dist_.data();
      for (Index v = 0; v < nv_; ++v) {
        const double d = dd[old_to_new_[v]];
        out[static_cast<std::size_t>(v)] = d <= radius ? d : infinity;
      }
      return;
    }
    // Gather in the caller's order (random reads overlap better than random writes).
    const Slot* sl = ws.slot_.data();
    for (Index v = 0; v < nv_; ++v) {
      const double d = sl[old_to_new_[v]].dist;
      out[static_cast<std::size_t>(v)] = d <= radius ? d : infinity;
    }
  }

  /// Distances and the shortest-path tree (predecessors), in the caller's numbering. Ties between
  /// equally short paths are broken by the first relaxation that reached the final value, in the
  /// order the heap settles vertices (so the heap and the internal vertex order can change which
  /// of two exactly equally short predecessors is kept, never a distance; this release changed
  /// both defaults, so such ties may resolve differently than in earlier versions).
  /// \throws InvalidArgument as `distance`.
  DijkstraTree shortest_path_tree(std::span<const Index> sources, double radius = infinity) const {
    Workspace ws;
    return shortest_path_tree(sources, radius, ws);
  }
  DijkstraTree shortest_path_tree(std::span<const Index> sources, double radius, Workspace& ws) const {
    run<true>(sources, radius, ws);
    DijkstraTree t;
    t.distance.resize(nv_);
    t.predecessor.assign(static_cast<std::size_t>(nv_), -1);
    if (opts_.heap == DijkstraHeap::quaternary) {
      for (Index i = 0; i < nv_; ++i) {
        const Index v = new_to_old_[i];
        const double d = ws.dist_[i];
        const bool in = d <= radius;
        t.distance[v] = in ? d : infinity;
        if (in && ws.pred_[i] >= 0) t.predecessor[v] = new_to_old_[ws.pred_[i]];
      }
      return t;
    }
    for (Index i = 0; i < nv_; ++i) {
      const Index v = new_to_old_[i];
      const Slot& s = ws.slot_[i];
      const bool in = s.dist <= radius;
      t.distance[v] = in ? s.dist : infinity;
      if (in && s.pred >= 0) t.predecessor[v] = new_to_old_[s.pred];
    }
    return t;
  }

 private:
  using Entry = Workspace::Entry;
  using Slot = Workspace::Slot;

  static void prefetch([[maybe_unused]] const void* p) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
#endif
  }

  // Internal numbering: Morton (Z-order) of the positions quantised to 2^21 cells per axis of the
  // bounding cube. Edges are short, so graph neighbours share most leading bits; unlike the
  // breadth-first order used before (rings around one seed: long thin strips of consecutive
  // ids), a run of consecutive ids is a compact patch at every scale, which is what a wavefront
  // from an arbitrary source sweeps through (docs/benchmarks.md compares the orders). Vertices
  // in one cell keep the caller's order (the sort is stable).
  void build_order(const std::vector<Vector3>& p) {
    new_to_old_.resize(static_cast<std::size_t>(nv_));
    old_to_new_.resize(static_cast<std::size_t>(nv_));
    if (!opts_.reorder_vertices || nv_ == 0) {
      for (Index v = 0; v < nv_; ++v) new_to_old_[v] = old_to_new_[v] = v;
      return;
    }
    const std::vector<std::uint64_t> code = detail::morton_codes(p);
    detail::stable_sort_by_key(code, new_to_old_, old_to_new_);  // old_to_new_ as scratch
    for (Index i = 0; i < nv_; ++i) old_to_new_[new_to_old_[i]] = i;
  }

  // The CSR in internal order: row i holds the neighbours of vertex new_to_old_[i] in ascending
  // caller's id (the order MeshAdjacency lists them in, so ties between equally short paths
  // resolve as before), renumbered, with the edge lengths next to them. The lower neighbours
  // come first: visiting the edges (a, b), a < b, by ascending a appends them to row b in order.
  void build_csr(const detail::UpperEdgeRows& up, const std::vector<Vector3>& p) {
    const auto n = static_cast<std::size_t>(nv_);
    offsets_.assign(n + 1, 0);
    for (Index a = 0; a < nv_; ++a) {
      offsets_[old_to_new_[a] + 1] += up.offsets[a + 1] - up.offsets[a];
      for (Index j = up.offsets[a]; j < up.offsets[a + 1]; ++j) ++offsets_[old_to_new_[up.upper[j]] + 1];
    }
    for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
    targets_.resize(static_cast<std::size_t>(offsets_[n]));
    weights_.resize(targets_.size());
    // offsets_[i] serves as row i's fill cursor (ending at the start of row i + 1), then is
    // shifted back.
    auto append = [&](Index v, Index w) {
      const Index k = offsets_[old_to_new_[v]]++;
      targets_[k] = old_to_new_[w];
      weights_[k] = (p[v] - p[w]).norm();
    };
    for (Index a = 0; a < nv_; ++a)
      for (Index j = up.offsets[a]; j < up.offsets[a + 1]; ++j) append(up.upper[j], a);
    for (Index a = 0; a < nv_; ++a)
      for (Index j = up.offsets[a]; j < up.offsets[a + 1]; ++j) append(a, up.upper[j]);
    for (std::size_t i = n; i > 0; --i) offsets_[i] = offsets_[i - 1];
    offsets_[0] = 0;
  }

  void prepare(std::span<const Index> sources, double radius, Workspace& ws) const {
    check_sources(sources, nv_, "DijkstraGeodesics");
    if (std::isnan(radius) || radius < 0)
      throw InvalidArgument("DijkstraGeodesics: radius must be >= 0 (got " + std::to_string(radius) + ")");
    const auto n = static_cast<std::size_t>(nv_);
    ws.src_.clear();
    for (Index s : sources) ws.src_.push_back(old_to_new_[s]);
    if (opts_.heap == DijkstraHeap::quaternary) {
      ws.dist_.assign(n, infinity);
      return;
    }
    if (ws.heap_.capacity() < n) ws.heap_.reserve(n);
    ws.slot_.assign(n, Slot{infinity, -1, -1});
  }

  template <bool kPred>
  void run(std::span<const Index> sources, double radius, Workspace& ws) const {
    prepare(sources, radius, ws);
    switch (opts_.heap) {
      case DijkstraHeap::quaternary:
        run_quaternary<kPred>(radius, ws);
        break;
      case DijkstraHeap::quaternary_decrease_key:
        run_decrease_key<kPred>(radius, ws);
        break;
      case DijkstraHeap::lazy_binary:
        run_lazy<kPred>(radius, ws);
        break;
      case DijkstraHeap::radix:
        run_radix<kPred>(radius, ws);
        break;
    }
  }

  // The default: a 4-ary min-heap of (key, vertex) without decrease-key: on a surface each vertex improves
  // only ~0.1 times after its first label (about 1.1 pops per vertex), while decrease-key makes every heap
  // move write the moved vertex's position into its (random) per-vertex slot. Here sifts only touch the small
  // heap (a few KB: it holds the wavefront) and the per-vertex data shrink to a distance. Correctness does
  // not depend on ties: an entry whose key is larger than the vertex's current distance is stale and skipped;
  // keys equal to it are never pushed twice (strict `<`).
  template <bool kPred>
  void run_quaternary(double radius, Workspace& ws) const {
    double* dist = ws.dist_.data();
    if constexpr (kPred) ws.pred_.assign(static_cast<std::size_t>(nv_), -1);
    Index* pred = kPred ? ws.pred_.data() : nullptr;
    std::vector<Entry>& hv = ws.qheap_;
    if (hv.size() < 64) hv.assign(64, Entry{});
    std::size_t cap = hv.size();
    Entry* heap = hv.data();
    Index size = 0;
    const Index* off = offsets_.data();
    const Index* tgt = targets_.data();
    const double* wgt = weights_.data();

    auto push = [&](Entry e) {
      if (static_cast<std::size_t>(size) == cap) {  // rare: the storage is kept between queries
        std::vector<Entry> bigger(2 * cap);
        Entry* nb = bigger.data();
        std::copy(heap, heap + size, nb);
        hv.swap(bigger);
        heap = nb;
        cap *= 2;
      }
      Index i = size++;
      while (i > 0) {
        const Index parent = (i - 1) >> 2;
        if (!(e.key < heap[parent].key)) break;
        heap[i] = heap[parent];
        i = parent;
      }
      heap[i] = e;
    };
    auto pop = [&]() {  // removes heap[0]
      const Entry e = heap[--size];
      Index i = 0;
      for (;;) {
        const Index c = 4 * i + 1;
        if (c >= size) break;
        Index m = c;
        double mk = heap[c].key;
        if (c + 3 < size) {
          // Written so that the compiler selects with min/cmov: these comparisons are unpredictable.
          const Index m01 = heap[c + 1].key < mk ? c + 1 : c;
          const double k01 = std::min(heap[c + 1].key, mk);
          const Index m23 = heap[c + 3].key < heap[c + 2].key ? c + 3 : c + 2;
          const double k23 = std::min(heap[c + 3].key, heap[c + 2].key);
          m = k23 < k01 ? m23 : m01;
          mk = std::min(k23, k01);
        } else {
          for (Index k = c + 1; k < size; ++k)
            if (heap[k].key < mk) {
              mk = heap[k].key;
              m = k;
            }
        }
        if (!(mk < e.key)) break;
        heap[i] = heap[m];
        i = m;
      }
      heap[i] = e;
    };

    for (Index s : ws.src_)
      if (dist[s] != 0.0) {
        dist[s] = 0.0;
        push(Entry{0.0, s});
      }
    while (size > 0) {
      const Entry top = heap[0];
      if (top.key > radius) break;
      pop();
      // The next vertex to settle is now (most likely) heap[0]: start fetching its adjacency row
      // while this one's neighbours are relaxed. The row sits at a random place of the CSR, so
      // this is a cache miss on every mesh larger than the cache.
      if (size > 0) {
        const Index next = heap[0].v;
        prefetch(tgt + off[next]);
        prefetch(wgt + off[next]);
      }
      const double du = top.key;
      if (du > dist[top.v]) continue;  // stale: the vertex was settled with a smaller distance
      for (Index k = off[top.v], ke = off[top.v + 1]; k < ke; ++k) {
        const Index w = tgt[k];
        const double nd = du + wgt[k];
        // A settled vertex can never improve (non-negative weights, monotone rounding).
        if (nd < dist[w]) {
          dist[w] = nd;
          if constexpr (kPred) pred[w] = top.v;
          push(Entry{nd, w});
        }
      }
    }
  }

  // 4-ary min-heap on (key, vertex) with decrease-key, the heap slot of each vertex in its Slot.
  // Children of slot i are 4i+1 .. 4i+4.
  template <bool kPred>
  void run_decrease_key(double radius, Workspace& ws) const {
    Slot* sl = ws.slot_.data();
    std::vector<Entry>& hv = ws.heap_;
    hv.resize(static_cast<std::size_t>(nv_));  // capacity kept between queries: no allocation
    Entry* heap = hv.data();
    Index size = 0;
    const Index* off = offsets_.data();
    const Index* tgt = targets_.data();
    const double* wgt = weights_.data();

    auto sift_up = [&](Index i, Entry e) {
      while (i > 0) {
        const Index parent = (i - 1) >> 2;
        if (!(e.key < heap[parent].key)) break;
        heap[i] = heap[parent];
        sl[heap[i].v].pos = i;
        i = parent;
      }
      heap[i] = e;
      sl[e.v].pos = i;
    };
    auto sift_down = [&](Entry e) {
      Index i = 0;
      for (;;) {
        const Index c = 4 * i + 1;
        if (c >= size) break;
        Index m = c;
        double mk = heap[c].key;
        const Index end = std::min<Index>(c + 4, size);
        for (Index k = c + 1; k < end; ++k)
          if (heap[k].key < mk) {
            mk = heap[k].key;
            m = k;
          }
        if (!(mk < e.key)) break;
        heap[i] = heap[m];
        sl[heap[i].v].pos = i;
        i = m;
      }
      heap[i] = e;
      sl[e.v].pos = i;
    };

    for (Index s : ws.src_)
      if (sl[s].dist != 0.0) {
        sl[s].dist = 0.0;
        sift_up(size++, Entry{0.0, s});
      }
    while (size > 0) {
      const Entry top = heap[0];
      if (top.key > radius) break;
      sl[top.v].pos = -1;
      if (--size > 0) sift_down(heap[size]);
      const double du = top.key;
      for (Index k = off[top.v], ke = off[top.v + 1]; k < ke; ++k) {
        const Index w = tgt[k];
        const double nd = du + wgt[k];
        Slot& sw = sl[w];
        // A settled vertex can never improve (non-negative weights, monotone rounding), so no
        // "settled" flag is needed.
        if (nd < sw.dist) {
          sw.dist = nd;
          if constexpr (kPred) sw.pred = top.v;
          sift_up(sw.pos < 0 ? size++ : sw.pos, Entry{nd, w});
        }
      }
    }
  }

  template <bool kPred>
  void run_lazy(double radius, Workspace& ws) const {
    Slot* sl = ws.slot_.data();
    std::vector<Entry>& heap = ws.heap_;
    heap.clear();
    auto greater = [](const Entry& a, const Entry& b) { return a.key > b.key; };
    for (Index s : ws.src_)
      if (sl[s].dist != 0.0) {
        sl[s].dist = 0.0;
        heap.push_back(Entry{0.0, s});
      }
    std::make_heap(heap.begin(), heap.end(), greater);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), greater);
      const Entry top = heap.back();
      heap.pop_back();
      if (top.key > radius) break;
      if (top.key > sl[top.v].dist) continue;  // stale duplicate
      for (Index k = offsets_[top.v], ke = offsets_[top.v + 1]; k < ke; ++k) {
        const Index w = targets_[k];
        const double nd = top.key + weights_[k];
        if (nd < sl[w].dist) {
          sl[w].dist = nd;
          if constexpr (kPred) sl[w].pred = top.v;
          heap.push_back(Entry{nd, w});
          std::push_heap(heap.begin(), heap.end(), greater);
        }
      }
    }
    heap.clear();
  }

  // Radix heap (Ahuja, Mehlhorn, Orlin & Tarjan): Dijkstra pops keys in non-decreasing order, so
  // an entry is kept in bucket b = bit length of (key XOR last popped key). Bucket 0 holds keys
  // equal to the last popped one; refilling it scans the first non-empty bucket once and spreads
  // it into strictly lower buckets, so each entry moves at most 64 times (in practice a few).
  template <bool kPred>
  void run_radix(double radius, Workspace& ws) const {
    using RE = Workspace::RadixEntry;
    Slot* sl = ws.slot_.data();
    auto& bk = ws.buckets_;
    for (auto& b : bk) b.clear();
    auto bits = [](double d) { return std::bit_cast<std::uint64_t>(d); };
    std::uint64_t last = 0;
    auto bucket_of = [&](std::uint64_t k) { return k == last ? 0 : 64 - std::countl_zero(k ^ last); };
    std::size_t count = 0;
    for (Index s : ws.src_)
      if (sl[s].dist != 0.0) {
        sl[s].dist = 0.0;
        bk[0].push_back(RE{0, s});
        ++count;
      }
    const Index* off = offsets_.data();
    const Index* tgt = targets_.data();
    const double* wgt = weights_.data();
    while (count > 0) {
      if (bk[0].empty()) {
        std::size_t i = 1;
        while (bk[i].empty()) ++i;
        std::uint64_t mn = bk[i][0].key;
        for (const RE& e : bk[i]) mn = std::min(mn, e.key);
        last = mn;
        for (const RE& e : bk[i]) bk[bucket_of(e.key)].push_back(e);
        bk[i].clear();
      }
      const RE top = bk[0].back();
      bk[0].pop_back();
      --count;
      const double du = std::bit_cast<double>(top.key);
      if (du > radius) break;
      if (du > sl[top.v].dist) continue;  // stale
      for (Index k = off[top.v], ke = off[top.v + 1]; k < ke; ++k) {
        const Index w = tgt[k];
        const double nd = du + wgt[k];
        Slot& sw = sl[w];
        if (nd < sw.dist) {
          sw.dist = nd;
          if constexpr (kPred) sw.pred = top.v;
          const std::uint64_t kb = bits(nd);
          bk[bucket_of(kb)].push_back(RE{kb, w});
          ++count;
        }
      }
    }
  }

  Options opts_;
  Index nv_ = 0;
  std::vector<Index> new_to_old_, old_to_new_;
  std::vector<Index> offsets_, targets_;
  std::vector<double> weights_;
};

static_assert(GeodesicBackend<DijkstraGeodesics>);

/// One-shot: Dijkstra distances from `sources` on `mesh` (see DijkstraGeodesics).
/// \throws InvalidMeshError, InvalidArgument as DijkstraGeodesics and its `distance`.
template <TriangleMesh M>
VertexField dijkstra_distance(const M& mesh, std::span<const Index> sources, double radius = infinity,
                              DijkstraOptions opts = {}) {
  return DijkstraGeodesics(mesh, opts).distance(sources, radius);
}

}  // namespace descry
