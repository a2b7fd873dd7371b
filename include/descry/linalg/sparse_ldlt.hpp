// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Sparse LDL^T for the symmetric positive definite systems of the spectral and heat code
/// (C - sigma R, A + t C, pinned C), with a fill-reducing ordering that knows the geometry.
///
/// Eigen's `SimplicialLDLT` orders with AMD by default. On surface meshes a *geometric nested
/// dissection* can do better: recursively split the vertices at the median of the longest axis of
/// their bounding box, take the smaller one-sided vertex separator of the cut (a closed curve on
/// the surface, O(sqrt(N)) vertices), order the two halves first and the separator last. On
/// icospheres of 40K..160K vertices this measured ~10-15% less fill and about 2x faster
/// factorisation and solves than AMD (bench/bench_spectral.cpp), and the ordering itself costs
/// O(E log N). It does not win everywhere (AMD was better on CGAL's scanned meshes), so
/// fill_reducing_ordering() predicts the factorisation cost of both and keeps the cheaper.
/// Matrices sharing one pattern (the heat method's three) share one ordering.

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <numeric>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

#ifndef DESCRY_HAS_CHOLMOD
#define DESCRY_HAS_CHOLMOD 0
#endif
#if DESCRY_HAS_CHOLMOD
#include <cholmod.h>
#include <dlfcn.h>

#include <mutex>
#endif

namespace descry {

/// A symmetric permutation: `P.indices()[v]` is the new position of vertex v.
using SymmetricPermutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

namespace detail {

inline void nested_dissection_rec(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X, std::vector<int>& verts,
                                  int lo, int hi, std::vector<int>& order, std::vector<char>& side, int leaf,
                                  std::vector<int>& scratch) {
  // An explicit stack instead of recursion: depth is log2(N / leaf), but keep it bounded anyway.
  struct Range {
    int lo, hi, sep_begin, sep_end;
    bool emit_sep;
  };
  std::vector<Range> stack{{lo, hi, 0, 0, false}};
  while (!stack.empty()) {
    const Range r = stack.back();
    stack.pop_back();
    if (r.emit_sep) {
      // Separators are emitted after both halves: they were pushed below them on the stack.
      for (int i = r.sep_begin; i < r.sep_end; ++i) order.push_back(verts[i]);
      continue;
    }
    const int n = r.hi - r.lo;
    if (n <= leaf) {
      for (int i = r.lo; i < r.hi; ++i) order.push_back(verts[i]);
      continue;
    }
    Eigen::RowVector3d mn = X.row(verts[r.lo]), mx = mn;
    for (int i = r.lo; i < r.hi; ++i) {
      mn = mn.cwiseMin(X.row(verts[i]));
      mx = mx.cwiseMax(X.row(verts[i]));
    }
    int axis = 0;
    (mx - mn).maxCoeff(&axis);
    const int mid = r.lo + n / 2;
    std::nth_element(verts.begin() + r.lo, verts.begin() + mid, verts.begin() + r.hi, [&](int a, int b) {
      return X(a, axis) < X(b, axis) || (X(a, axis) == X(b, axis) && a < b);
    });
    for (int i = r.lo; i < r.hi; ++i) side[verts[i]] = i < mid ? 1 : 2;
    // The two one-sided separators; keep the smaller.
    auto touches = [&](int v, char other) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, v); it; ++it)
        if (side[it.row()] == other) return true;
      return false;
    };
    int left_sep = 0, right_sep = 0;
    for (int i = r.lo; i < r.hi; ++i) (i < mid ? left_sep : right_sep) += touches(verts[i], i < mid ? 2 : 1);
    const char sep_side = left_sep <= right_sep ? 1 : 2;
    // Partition [lo, hi) into: left part, right part, separator.
    std::vector<int>& left = scratch;
    left.clear();
    std::vector<int> right, sep;
    for (int i = r.lo; i < r.hi; ++i) {
      const int v = verts[i];
      const char sd = i < mid ? 1 : 2;
      if (sd == sep_side && touches(v, sd == 1 ? 2 : 1))
        sep.push_back(v);
      else
        (sd == 1 ? left : right).push_back(v);
    }
    for (int i = r.lo; i < r.hi; ++i) side[verts[i]] = 0;
    int p = r.lo;
    for (int v : left) verts[p++] = v;
    const int left_end = p;
    for (int v : right) verts[p++] = v;
    const int rest_end = p;
    for (int v : sep) verts[p++] = v;
    stack.push_back({0, 0, rest_end, r.hi, true});
    stack.push_back({left_end, rest_end, 0, 0, false});
    stack.push_back({r.lo, left_end, 0, 0, false});
  }
}

}  // namespace detail

/// Geometric nested-dissection ordering of a symmetric matrix whose rows are mesh vertices.
/// \param A #V by #V with a symmetric sparsity pattern (column-major).
/// \param X #V by 3 vertex positions (any units).
/// \param leaf parts of at most this many vertices are not split further.
/// \returns P with P.indices()[v] = elimination position of v; use P * A * P^T.
inline SymmetricPermutation nested_dissection_ordering(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                                       int leaf = 16) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || X.rows() != n) throw InvalidArgument("nested_dissection_ordering: size mismatch");
  std::vector<int> verts(static_cast<std::size_t>(n)), order, scratch;
  std::iota(verts.begin(), verts.end(), 0);
  order.reserve(static_cast<std::size_t>(n));
  std::vector<char> side(static_cast<std::size_t>(n), 0);
  detail::nested_dissection_rec(A, X, verts, 0, n, order, side, std::max(leaf, 1), scratch);
  SymmetricPermutation P(n);
  for (int k = 0; k < n; ++k) P.indices()[order[k]] = k;
  return P;
}

/// Predicted cost of factoring P A P^T: {nnz(L), sum over columns of nnz(L_col)^2 (~ flops)}, by
/// the elimination-tree row-subtree count (Liu), in O(nnz(L)) time and O(#V) memory.
inline std::pair<double, double> ldlt_fill(const Eigen::SparseMatrix<double>& A, const SymmetricPermutation& P) {
  Eigen::SparseMatrix<double> Ap;
  Ap = A.selfadjointView<Eigen::Lower>().twistedBy(P);
  const auto n = static_cast<int>(Ap.rows());
  std::vector<int> parent(static_cast<std::size_t>(n), -1), flag(static_cast<std::size_t>(n), -1);
  std::vector<double> count(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (Eigen::SparseMatrix<double>::InnerIterator it(Ap, k); it; ++it) {
      int i = static_cast<int>(it.row());
      if (i >= k) continue;
      while (flag[i] != k) {
        if (parent[i] == -1) parent[i] = k;
        count[i] += 1.0;
        flag[i] = k;
        i = parent[i];
      }
    }
  }
  double nnz = 0.0, flops = 0.0;
  for (double c : count) {
    nnz += c;
    flops += c * c;
  }
  return {nnz, flops};
}

/// Eigen's AMD ordering as a SymmetricPermutation (same convention as nested_dissection_ordering).
inline SymmetricPermutation amd_ordering(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> full;
  full = A.selfadjointView<Eigen::Lower>();
  SymmetricPermutation Pinv;
  Eigen::AMDOrdering<int>()(full, Pinv);
  return Pinv.inverse();
}

/// Which sparse Cholesky implementation SparseLdlt factors with.
enum class LdltBackend {
  automatic,  ///< CHOLMOD when descry was built with it (DESCRY_HAS_CHOLMOD), else Eigen
  eigen,      ///< Eigen's SimplicialLDLT (always available)
  cholmod     ///< SuiteSparse CHOLMOD, supernodal LL^T (InvalidArgument if not built in)
};

/// True when descry was built with CHOLMOD (the CMake option DESCRY_WITH_CHOLMOD found it).
inline constexpr bool cholmod_available = DESCRY_HAS_CHOLMOD != 0;

/// The backend `automatic` resolves to, or `b` itself.
constexpr LdltBackend resolve_backend(LdltBackend b) {
  if (b != LdltBackend::automatic) return b;
  return cholmod_available ? LdltBackend::cholmod : LdltBackend::eigen;
}

namespace detail {

/// A supernodal factor L (L L^T = P A P^T) copied out of CHOLMOD: supernode s holds columns
/// [super[s], super[s+1]) as a dense column-major block of pi[s+1] - pi[s] rows (the row indices
/// are rows[pi[s] ...], the first ones being the block's own columns) stored at values[px[s]].
/// Solving reads these arrays only, so it is const and thread-safe without any CHOLMOD state.
struct SupernodalFactor {
  std::vector<int> perm;  // perm[k] = original index of the k-th pivot
  std::vector<int> super, pi, rows;
  std::vector<std::size_t> px;
  std::vector<double> values;
  int max_rows = 0;
  double nonzeros = 0.0;  // of L without its diagonal (Eigen's convention)
  /// Two-way split of the supernodal elimination tree for two-thread solves: bins[b] lists the
  /// subtrees (first supernode, root supernode) of thread b; `top` the remaining supernodes
  /// (ancestors of all of them), ascending. Empty bins: no useful split.
  std::array<std::vector<std::pair<int, int>>, 2> bins;
  std::vector<int> top;

  // One supernode of the forward solve L z = y; updates to rows at or beyond `own_end` (the
  // column end of the subtree being solved) go to `far` instead of y.
  void forward_node(int s, double* y, double* work, double* far, int own_end) const {
    const int k1 = super[s], nc = super[s + 1] - k1, nr = pi[s + 1] - pi[s];
    const Eigen::Map<const Eigen::MatrixXd> Ls(values.data() + px[s], nr, nc);
    Eigen::Map<Eigen::VectorXd> z(y + k1, nc);
    Ls.topRows(nc).triangularView<Eigen::Lower>().solveInPlace(z);
    if (nr > nc) {
      Eigen::Map<Eigen::VectorXd> w(work, nr - nc);
      w.noalias() = Ls.bottomRows(nr - nc) * z;
      const int* r = rows.data() + pi[s] + nc;
      for (int i = 0; i < nr - nc; ++i) (r[i] < own_end ? y : far)[r[i]] -= w[i];
    }
  }
  // One supernode of the backward solve L^T x = z (reads only rows already final).
  void backward_node(int s, double* y, double* work) const {
    const int k1 = super[s], nc = super[s + 1] - k1, nr = pi[s + 1] - pi[s];
    const Eigen::Map<const Eigen::MatrixXd> Ls(values.data() + px[s], nr, nc);
    Eigen::Map<Eigen::VectorXd> z(y + k1, nc);
    if (nr > nc) {
      Eigen::Map<Eigen::VectorXd> w(work, nr - nc);
      const int* r = rows.data() + pi[s] + nc;
      for (int i = 0; i < nr - nc; ++i) w[i] = y[r[i]];
      z.noalias() -= Ls.bottomRows(nr - nc).transpose() * w;
    }
    Ls.topRows(nc).transpose().triangularView<Eigen::Upper>().solveInPlace(z);
  }

  /// In place: y <- L^{-T} L^{-1} y (y in pivot order), on one thread.
  void solve_permuted(double* y) const {
    std::vector<double> work(static_cast<std::size_t>(max_rows));
    const auto ns = static_cast<int>(super.size()) - 1;
    const int n = static_cast<int>(perm.size());
    for (int s = 0; s < ns; ++s) forward_node(s, y, work.data(), y, n);
    for (int s = ns - 1; s >= 0; --s) backward_node(s, y, work.data());
  }

  /// The same on two threads: the two bins of subtrees in parallel, then the top separators
  /// (forward); the reverse for the backward solve. Each bin writes only its own columns of y;
  /// its updates of the top rows are accumulated privately and added after the join, in a
  /// fixed order, so the result does not depend on thread timing.
  void solve_permuted_parallel(double* y) const {
    const int n = static_cast<int>(perm.size());
    std::vector<double> far1(static_cast<std::size_t>(n), 0.0);
    auto forward_bin = [&](int b, double* far) {
      std::vector<double> work(static_cast<std::size_t>(max_rows));
      for (const auto& [first, root] : bins[b])
        for (int s = first; s <= root; ++s) forward_node(s, y, work.data(), far, super[root + 1]);
    };
    auto backward_bin = [&](int b) {
      std::vector<double> work(static_cast<std::size_t>(max_rows));
      for (auto it = bins[b].rbegin(); it != bins[b].rend(); ++it)
        for (int s = it->second; s >= it->first; --s) backward_node(s, y, work.data());
    };
    std::vector<double> far0(static_cast<std::size_t>(n), 0.0);
    {
      std::thread helper(forward_bin, 1, far1.data());
      forward_bin(0, far0.data());
      helper.join();
    }
    std::vector<double> work(static_cast<std::size_t>(max_rows));
    for (int s : top)
      for (int k = super[s]; k < super[s + 1]; ++k) y[k] += far0[k] + far1[k];
    for (int s : top) forward_node(s, y, work.data(), y, n);
    for (auto it = top.rbegin(); it != top.rend(); ++it) backward_node(*it, y, work.data());
    std::thread helper(backward_bin, 1);
    backward_bin(0);
    helper.join();
  }

  /// Builds `bins` and `top` from the supernodal elimination tree (post-ordered, so a subtree
  /// is a contiguous range of supernodes ending at its root). Leaves bins empty when the two
  /// halves would be unbalanced (lighter < 30% of the work) or the factor is small.
  void plan_parallel_solve() {
    const auto ns = static_cast<int>(super.size()) - 1;
    const int n = static_cast<int>(perm.size());
    bins[0].clear();
    bins[1].clear();
    top.clear();
    // Below ~1.5M entries (~30K vertices) a solve takes ~1-2 ms and the second thread's
    // start and the merge eat the gain (measured).
    if (ns < 8 || values.size() < 1500000) return;
    std::vector<int> col_super(static_cast<std::size_t>(n)), parent(static_cast<std::size_t>(ns), -1),
        first(static_cast<std::size_t>(ns));
    for (int s = 0; s < ns; ++s)
      for (int k = super[s]; k < super[s + 1]; ++k) col_super[k] = s;
    std::vector<double> work(static_cast<std::size_t>(ns));
    std::vector<std::vector<int>> children(static_cast<std::size_t>(ns));
    std::vector<int> roots;
    for (int s = 0; s < ns; ++s) {
      const int nc = super[s + 1] - super[s], nr = pi[s + 1] - pi[s];
      first[s] = s;
      work[s] += static_cast<double>(nr) * nc;
      if (nr > nc) parent[s] = col_super[rows[pi[s] + nc]];
    }
    for (int s = 0; s < ns; ++s) {
      if (parent[s] < 0) {
        roots.push_back(s);
        continue;
      }
      work[parent[s]] += work[s];
      first[parent[s]] = std::min(first[parent[s]], first[s]);
      children[parent[s]].push_back(s);
    }
    // Expand the heaviest subtree into its children while it outweighs the rest.
    std::vector<int> frontier = roots;
    std::vector<int> expanded;
    for (int guard = 0; guard < 256; ++guard) {
      double total = 0.0;
      for (int s : frontier) total += work[s];
      auto heavy = std::max_element(frontier.begin(), frontier.end(), [&](int x, int y) { return work[x] < work[y]; });
      if (heavy == frontier.end() || work[*heavy] <= 0.5 * total || children[*heavy].empty()) break;
      const int h = *heavy;
      frontier.erase(heavy);
      expanded.push_back(h);
      for (int c : children[h]) frontier.push_back(c);
    }
    std::sort(frontier.begin(), frontier.end(), [&](int x, int y) { return work[x] > work[y]; });
    std::array<double, 2> load{0.0, 0.0};
    for (int s : frontier) {
      const int b = load[0] <= load[1] ? 0 : 1;
      load[b] += work[s];
      bins[b].push_back({first[s], s});
    }
    if (std::min(load[0], load[1]) < 0.3 * (load[0] + load[1])) {
      bins[0].clear();
      bins[1].clear();
      return;
    }
    for (auto& b : bins) std::sort(b.begin(), b.end());
    top = std::move(expanded);
    std::sort(top.begin(), top.end());
  }
};

#if DESCRY_HAS_CHOLMOD
/// False when the BLAS behind CHOLMOD is a sequential OpenBLAS build: that one keeps unlocked
/// global buffers, and two factorisations at once in one process corrupt each other (measured:
/// Debian's libopenblas0-serial, two concurrent 164K-vertex factorisations, spurious "not
/// positive definite"). The reference BLAS, threaded OpenBLAS and MKL are reentrant.
/// OpenBLAS says what it is through openblas_get_parallel() (0 = sequential).
inline bool blas_is_reentrant() {
  static const bool reentrant = [] {
    using Fn = int (*)();
    // NOLINTNEXTLINE: dlsym returns an object pointer; this is the POSIX way to get a function
    void* sym = dlsym(RTLD_DEFAULT, "openblas_get_parallel");
    if (!sym) return true;
    Fn fn = nullptr;
    static_assert(sizeof(fn) == sizeof(sym));
    std::memcpy(&fn, &sym, sizeof(fn));
    return fn() != 0;
  }();
  return reentrant;
}

/// Serialises CHOLMOD factorisations when the BLAS is not reentrant (blas_is_reentrant()).
inline std::mutex& cholmod_blas_mutex() {
  static std::mutex m;
  return m;
}

/// One cholmod_common (and the factor analysed with it), started and finished by RAII; never
/// shared between threads. Printing is off: the library never prints, failures become exceptions.
struct CholmodSession {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  CholmodSession() {
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = nullptr;
    c.useGPU = 0;
    c.postorder = 1;
    c.quick_return_if_not_posdef = 1;
  }
  ~CholmodSession() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;
};

/// A CHOLMOD view (no copy) of the lower triangle of a compressed column-major symmetric matrix:
/// CHOLMOD reads only that triangle of a stype < 0 matrix.
inline cholmod_sparse cholmod_lower_view(const Eigen::SparseMatrix<double>& M) {
  cholmod_sparse S{};
  S.nrow = S.ncol = static_cast<std::size_t>(M.rows());
  S.nzmax = static_cast<std::size_t>(M.nonZeros());
  S.p = const_cast<int*>(M.outerIndexPtr());
  S.i = const_cast<int*>(M.innerIndexPtr());
  S.x = const_cast<double*>(M.valuePtr());
  S.stype = -1;
  S.itype = CHOLMOD_INT;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  return S;
}

/// Pivot order (order[k] = vertex eliminated k-th, post-ordered) chosen by CHOLMOD's analysis
/// among `candidate` (if given) and its own AMD, by the smaller nnz(L). Symbolic only.
inline std::vector<int> cholmod_ordering(const Eigen::SparseMatrix<double>& A, std::vector<int>* candidate) {
  Eigen::SparseMatrix<double> compressed;
  const Eigen::SparseMatrix<double>* M = &A;
  if (!A.isCompressed()) {
    compressed = A;
    compressed.makeCompressed();
    M = &compressed;
  }
  cholmod_sparse S = cholmod_lower_view(*M);
  CholmodSession cm;
  cm.c.supernodal = CHOLMOD_SIMPLICIAL;  // the ordering is all we want: skip supernodal symbolic
  cm.c.nmethods = candidate ? 2 : 1;
  cm.c.method[0].ordering = candidate ? CHOLMOD_GIVEN : CHOLMOD_AMD;
  cm.c.method[1].ordering = CHOLMOD_AMD;
  cm.L = cholmod_analyze_p(&S, candidate ? candidate->data() : nullptr, nullptr, 0, &cm.c);
  if (!cm.L || cm.c.status < CHOLMOD_OK) {
    if (cm.c.status == CHOLMOD_OUT_OF_MEMORY || cm.c.status == CHOLMOD_TOO_LARGE)
      throw ResourceError("fill_reducing_ordering: CHOLMOD ran out of memory");
    throw NumericalError("fill_reducing_ordering: CHOLMOD analysis failed (status " + std::to_string(cm.c.status) + ")");
  }
  const int* perm = static_cast<const int*>(cm.L->Perm);
  return std::vector<int>(perm, perm + cm.L->n);
}

/// Supernodal Cholesky of P A P^T by CHOLMOD with the given pivot order `order` (order[k] = the
/// vertex eliminated k-th); CHOLMOD may post-order it (same fill). Every CHOLMOD object lives
/// and dies inside this call, with its own cholmod_common, so concurrent calls are safe.
/// \throws NumericalError if A is not positive definite; ResourceError if CHOLMOD runs out of memory.
inline SupernodalFactor cholmod_supernodal(const Eigen::SparseMatrix<double>& A, std::vector<int> order,
                                           const std::string& who) {
  CholmodSession cm;
  cm.c.supernodal = CHOLMOD_SUPERNODAL;
  cm.c.nmethods = 1;
  cm.c.method[0].ordering = CHOLMOD_GIVEN;
  Eigen::SparseMatrix<double> compressed;
  const Eigen::SparseMatrix<double>* M = &A;
  if (!A.isCompressed()) {
    compressed = A;
    compressed.makeCompressed();
    M = &compressed;
  }
  cholmod_sparse S = cholmod_lower_view(*M);
  auto fail = [&](const char* what) {
    if (cm.c.status == CHOLMOD_OUT_OF_MEMORY || cm.c.status == CHOLMOD_TOO_LARGE)
      throw ResourceError(who + ": CHOLMOD ran out of memory (" + what + ")");
    throw NumericalError(who + ": CHOLMOD " + what + " failed (status " + std::to_string(cm.c.status) + ")");
  };
  std::unique_lock<std::mutex> lock(cholmod_blas_mutex(), std::defer_lock);
  if (!blas_is_reentrant()) lock.lock();
  cm.L = cholmod_analyze_p(&S, order.data(), nullptr, 0, &cm.c);
  if (!cm.L || cm.c.status < CHOLMOD_OK) fail("analysis");
  const int ok = cholmod_factorize(&S, cm.L, &cm.c);
  if (cm.c.status == CHOLMOD_NOT_POSDEF || (ok && cm.L->minor < cm.L->n))
    throw NumericalError(who + ": sparse Cholesky factorisation failed (matrix not positive definite)");
  if (!ok || cm.c.status < CHOLMOD_OK) fail("factorisation");
  if (!cm.L->is_super || !cm.L->is_ll || cm.L->xtype != CHOLMOD_REAL) fail("factorisation (not a real supernodal factor)");
  if (lock.owns_lock()) lock.unlock();
  const cholmod_factor& L = *cm.L;
  SupernodalFactor F;
  const auto n = static_cast<std::size_t>(L.n), ns = L.nsuper;
  const int* perm = static_cast<const int*>(L.Perm);
  const int* super = static_cast<const int*>(L.super);
  const int* pi = static_cast<const int*>(L.pi);
  const int* px = static_cast<const int*>(L.px);
  const int* srows = static_cast<const int*>(L.s);
  F.perm.assign(perm, perm + n);
  F.super.assign(super, super + ns + 1);
  F.pi.assign(pi, pi + ns + 1);
  F.px.assign(px, px + ns + 1);
  F.rows.assign(srows, srows + pi[ns]);
  const double* x = static_cast<const double*>(L.x);
  F.values.assign(x, x + px[ns]);
  for (std::size_t s = 0; s < ns; ++s) F.max_rows = std::max(F.max_rows, pi[s + 1] - pi[s]);
  F.nonzeros = cm.c.lnz - static_cast<double>(n);
  F.plan_parallel_solve();
  return F;
}
#endif

}  // namespace detail

/// Which fill-reducing ordering SparseLdlt users factor with.
enum class FillOrdering {
  automatic,         ///< the cheaper of the two below by predicted flops (costs both orderings + counts)
  amd,               ///< approximate minimum degree (Eigen's, or CHOLMOD's for that backend)
  nested_dissection  ///< geometric nested dissection (nested_dissection_ordering)
};

/// The ordering chosen by `how` for a factorisation by `backend`. With `automatic`, the cheaper
/// of AMD and geometric nested dissection: neither wins everywhere (on icospheres nested
/// dissection factored ~2x faster; on CGAL's scanned meshes AMD had half the fill), and the
/// choice costs less than one factorisation. For the Eigen backend the criterion is the
/// predicted flops (ldlt_fill) against Eigen's AMD; for CHOLMOD it is CHOLMOD's own analysis
/// (its AMD, ~4x faster than Eigen's port, and the smaller nnz(L)), post-ordered.
inline SymmetricPermutation fill_reducing_ordering(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                                   FillOrdering how = FillOrdering::automatic,
                                                   LdltBackend backend = LdltBackend::automatic) {
#if DESCRY_HAS_CHOLMOD
  if (resolve_backend(backend) == LdltBackend::cholmod && how != FillOrdering::nested_dissection) {
    if (A.rows() != A.cols() || X.rows() != A.rows()) throw InvalidArgument("fill_reducing_ordering: size mismatch");
    std::vector<int> candidate;
    if (how == FillOrdering::automatic) {
      const SymmetricPermutation nd = nested_dissection_ordering(A, X);
      candidate.resize(static_cast<std::size_t>(nd.size()));
      for (Eigen::Index v = 0; v < nd.size(); ++v) candidate[static_cast<std::size_t>(nd.indices()[v])] = static_cast<int>(v);
    }
    const std::vector<int> order = detail::cholmod_ordering(A, candidate.empty() ? nullptr : &candidate);
    SymmetricPermutation P(A.rows());
    for (std::size_t k = 0; k < order.size(); ++k) P.indices()[order[k]] = static_cast<int>(k);
    return P;
  }
#else
  (void)backend;
#endif
  if (how == FillOrdering::amd) return amd_ordering(A);
  SymmetricPermutation nd = nested_dissection_ordering(A, X);
  if (how == FillOrdering::nested_dissection) return nd;
  SymmetricPermutation amd = amd_ordering(A);
  return ldlt_fill(A, nd).second <= ldlt_fill(A, amd).second ? nd : amd;
}

/// Sparse Cholesky (LDL^T with Eigen, supernodal LL^T with CHOLMOD) of P A P^T for a symmetric
/// positive definite A, solving A x = b; an indefinite or singular A is an error.
/// solve() is const and may run concurrently from several threads: the CHOLMOD backend keeps no
/// CHOLMOD object after the constructor (the factor is copied into plain arrays and solved by
/// our own supernodal triangular solves), so no cholmod_common is ever shared between threads.
///
/// Why two backends: CHOLMOD's supernodal factorisation does the dense parts of the factor
/// (the separators of a surface mesh) with BLAS-3 kernels, several times faster than Eigen's
/// simplicial code on 100K+ vertices with an optimised BLAS (OpenBLAS); with the reference
/// BLAS it is not faster. Eigen's is the fallback when descry is built without CHOLMOD.
class SparseLdlt {
 public:
  /// \param A symmetric, both triangles or the lower one stored (the lower one is used).
  /// \param P a symmetric permutation, e.g. nested_dissection_ordering(A, X).
  /// \param backend see LdltBackend; both give the same solution up to rounding.
  /// \throws NumericalError (message prefixed by `who`) if the factorisation fails;
  ///         InvalidArgument for LdltBackend::cholmod in a build without CHOLMOD or a size mismatch.
  SparseLdlt(const Eigen::SparseMatrix<double>& A, const SymmetricPermutation& P, const char* who = "sparse_ldlt",
             LdltBackend backend = LdltBackend::automatic)
      : P_(P), backend_(resolve_backend(backend)) {
    if (A.rows() != A.cols() || P.size() != A.rows())
      throw InvalidArgument(std::string(who) + ": matrix and permutation sizes differ");
    if (backend_ == LdltBackend::cholmod) {
#if DESCRY_HAS_CHOLMOD
      std::vector<int> order(static_cast<std::size_t>(P.size()));
      for (Eigen::Index v = 0; v < P.size(); ++v) order[static_cast<std::size_t>(P.indices()[v])] = static_cast<int>(v);
      super_ = detail::cholmod_supernodal(A, std::move(order), who);
      return;
#else
      throw InvalidArgument(std::string(who) + ": descry was built without CHOLMOD (DESCRY_WITH_CHOLMOD)");
#endif
    }
    Eigen::SparseMatrix<double> Ap;
    Ap = A.selfadjointView<Eigen::Lower>().twistedBy(P_);
    ldlt_.compute(Ap);
    // Eigen only fails on an exactly zero pivot; a negative one means A is indefinite, which
    // CHOLMOD reports, so report it here too (same contract for both backends).
    if (ldlt_.info() != Eigen::Success || !(ldlt_.vectorD().array() > 0.0).all())
      throw NumericalError(std::string(who) + ": sparse LDL^T factorisation failed (matrix not positive definite)");
  }
  SparseLdlt(const SparseLdlt&) = delete;
  SparseLdlt& operator=(const SparseLdlt&) = delete;

  Eigen::Index rows() const { return P_.size(); }
  /// The backend in use (never `automatic`).
  LdltBackend backend() const { return backend_; }
  /// x = A^{-1} b.
  /// \param threads 2 lets the CHOLMOD backend solve the two halves of its elimination tree
  ///        on two threads (the caller's and one more) when the factor splits evenly and is large
  ///        enough (~1.5-1.8x on 100K+ vertices); the result is the same for any thread timing.
  ///        Ignored by the Eigen backend.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, int threads = 1) const {
    if (b.size() != rows()) throw InvalidArgument("sparse_ldlt: right-hand side has the wrong size");
    if (backend_ == LdltBackend::cholmod) {
      const auto n = static_cast<Eigen::Index>(super_.perm.size());
      Eigen::VectorXd y(n), x(n);
      for (Eigen::Index k = 0; k < n; ++k) y[k] = b[super_.perm[static_cast<std::size_t>(k)]];
      if (threads >= 2 && !super_.bins[0].empty())
        super_.solve_permuted_parallel(y.data());
      else
        super_.solve_permuted(y.data());
      for (Eigen::Index k = 0; k < n; ++k) x[super_.perm[static_cast<std::size_t>(k)]] = y[k];
      return x;
    }
    const Eigen::VectorXd pb = P_ * b;
    const Eigen::VectorXd y = ldlt_.solve(pb);
    return P_.transpose() * y;
  }
  /// True when solve(b, 2) really uses two threads (CHOLMOD backend, a large factor whose
  /// elimination tree splits into two halves of comparable work).
  bool parallel_solve_available() const { return backend_ == LdltBackend::cholmod && !super_.bins[0].empty(); }
  /// Number of non-zeros of the factor L below its diagonal (a measure of fill; the same count
  /// for both backends and one ordering).
  Eigen::Index factor_nonzeros() const {
    if (backend_ == LdltBackend::cholmod) return static_cast<Eigen::Index>(super_.nonzeros);
    return ldlt_.matrixL().nestedExpression().nonZeros();
  }

 private:
  SymmetricPermutation P_;
  LdltBackend backend_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
  detail::SupernodalFactor super_;
};

}  // namespace descry
