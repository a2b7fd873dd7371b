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
/// near-uniform meshes it gives less fill than AMD (docs/benchmarks.md, bench_spectral), and the
/// ordering itself costs
/// O(E log N). It does not win everywhere (AMD was better on CGAL's scanned meshes), so
/// analyse_ordering() computes it only where AMD's factor has dense blocks
/// (kNestedDissectionMinFlopsPerEntry) and then keeps the cheaper of the two. The analysis
/// also predicts the factor's size and flops. Matrices sharing one pattern (the heat method's
/// three) share one ordering, and with the supernodal backend one symbolic analysis.
///
/// **Backends** (LdltBackend). By default SparseLdlt factors with descry's own multifrontal
/// supernodal LL^T (linalg/supernodal_cholesky.hpp; its timings against Eigen's SimplicialLDLT
/// and CHOLMOD are in docs/benchmarks.md); built with SuiteSparse CHOLMOD (CMake option DESCRY_WITH_CHOLMOD,
/// which defines DESCRY_HAS_CHOLMOD=1) it orders with CHOLMOD's AMD. Eigen's SimplicialLDLT and CHOLMOD's
/// supernodal LL^T remain on request. CHOLMOD is used only inside the constructor, each call with its own
/// cholmod_common; its factor is then copied into plain arrays and solved by our own (const, reentrant)
/// substitution, optionally on two threads, like the supernodal backend's. CHOLMOD's speed
/// comes from the BLAS behind it: use an optimised one (Debian: libopenblas0-serial; the
/// threaded libopenblas0-pthread keeps idle threads spinning after each factorisation).

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/linalg/supernodal_cholesky.hpp"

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

inline void nested_dissection_rec(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                  std::vector<int>& verts, int lo, int hi, std::vector<int>& order,
                                  std::vector<char>& side, int leaf, std::vector<int>& scratch) {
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
inline SymmetricPermutation nested_dissection_ordering(const Eigen::SparseMatrix<double>& A,
                                                       const VertexMatrix& X, int leaf = 16) {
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
inline std::pair<double, double> ldlt_fill(const Eigen::SparseMatrix<double>& A,
                                           const SymmetricPermutation& P) {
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

namespace detail {

/// The upper triangle of P A P^T (A symmetric, its lower triangle read) in compressed columns
/// with sorted rows: the form Eigen's simplicial factorisation reads in place (an `Upper`
/// factorisation of a column-major matrix takes it without a copy, while a `Lower` one
/// transposes its input in both the analysis and the factorisation). One counting and one
/// filling pass, then a short insertion sort per column (about the valence).
inline Eigen::SparseMatrix<double> permuted_upper(const Eigen::SparseMatrix<double>& A,
                                                  const SymmetricPermutation& P) {
  const auto n = static_cast<int>(A.rows());
  const int* pos = P.indices().data();
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() >= j) ++start[static_cast<std::size_t>(std::max(pos[it.row()], pos[j])) + 1];
  for (int j = 0; j < n; ++j) start[static_cast<std::size_t>(j) + 1] += start[static_cast<std::size_t>(j)];
  Eigen::SparseMatrix<double> U(n, n);
  U.resizeNonZeros(start[static_cast<std::size_t>(n)]);
  int* outer = U.outerIndexPtr();
  int* inner = U.innerIndexPtr();
  double* val = U.valuePtr();
  std::copy(start.begin(), start.end(), outer);
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() >= j) {
        const int a = pos[it.row()], b = pos[j];
        const int k = start[static_cast<std::size_t>(std::max(a, b))]++;
        inner[k] = std::min(a, b);
        val[k] = it.value();
      }
  for (int j = 0; j < n; ++j)
    for (int p = outer[j] + 1; p < outer[j + 1]; ++p) {
      const int r = inner[p];
      const double v = val[p];
      int q = p;
      for (; q > outer[j] && inner[q - 1] > r; --q) {
        inner[q] = inner[q - 1];
        val[q] = val[q - 1];
      }
      inner[q] = r;
      val[q] = v;
    }
  return U;
}

}  // namespace detail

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
  automatic,  ///< `supernodal` (docs/benchmarks.md); orderings by CHOLMOD's AMD when
              ///< built in (DESCRY_HAS_CHOLMOD), else Eigen's
  eigen,      ///< Eigen's SimplicialLDLT (always available)
  cholmod,    ///< SuiteSparse CHOLMOD, supernodal LL^T (InvalidArgument if not built in)
  supernodal  ///< descry's own multifrontal supernodal LL^T (linalg/supernodal_cholesky.hpp),
              ///< always available; optionally on two threads
};

/// The thread count an option like `solve_threads` stands for: `requested` when positive, else
/// (0, "automatic") two on a machine with two or more cores and one otherwise.
inline int resolve_ldlt_threads(int requested) {
  if (requested > 0) return requested;
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

/// True when descry was built with CHOLMOD (the CMake option DESCRY_WITH_CHOLMOD found it).
inline constexpr bool cholmod_available = DESCRY_HAS_CHOLMOD != 0;

/// The backend `automatic` stands for (`supernodal`), or `b` itself.
constexpr LdltBackend resolve_backend(LdltBackend b) {
  return b == LdltBackend::automatic ? LdltBackend::supernodal : b;
}

/// True when analyse_ordering() orders for `b` with CHOLMOD's AMD and analysis (CHOLMOD built
/// in and a backend other than Eigen's); its nonzeros then count the diagonal.
constexpr bool orders_with_cholmod(LdltBackend b) {
  return cholmod_available && resolve_backend(b) != LdltBackend::eigen;
}

namespace detail {

/// In place: y <- (L D L^T)^{-1} y, with L unit lower triangular by columns without its diagonal
/// (colptr, rowidx, val; n columns) and inv_d = D^{-1}: Eigen's SimplicialLDLT::solve without its
/// temporaries and with the backward dot products of sub_sparse_dot (same result up to rounding).
inline void ldl_solve_in_place(int n, const int* colptr, const int* rowidx, const double* val,
                               const double* inv_d, double* y) {
  for (int j = 0; j < n; ++j) {
    const double yj = y[j];
    if (yj == 0.0) continue;
    for (int k = colptr[j]; k < colptr[j + 1]; ++k) y[rowidx[k]] -= val[k] * yj;
  }
  for (int j = n - 1; j >= 0; --j)
    y[j] = sub_sparse_dot(y[j] * inv_d[j], rowidx, val, colptr[j], colptr[j + 1], y);
}

#if DESCRY_HAS_CHOLMOD
/// False when the BLAS behind CHOLMOD is a sequential OpenBLAS build: that one keeps unlocked
/// global buffers, and two factorisations at once in one process corrupt each other (e.g.
/// Debian's libopenblas0-serial: spurious "not positive definite"). The reference BLAS,
/// threaded OpenBLAS and MKL are reentrant.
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

/// A CHOLMOD view of the lower triangle of a column-major symmetric matrix (CHOLMOD reads only
/// that triangle of a stype < 0 matrix): no copy when A is compressed, else a compressed copy
/// kept in `scratch`, which must outlive the view.
inline cholmod_sparse cholmod_lower_view(const Eigen::SparseMatrix<double>& A,
                                         Eigen::SparseMatrix<double>& scratch) {
  const Eigen::SparseMatrix<double>& M = compressed_view(A, scratch);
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

/// CHOLMOD's symbolic analysis of A with one ordering: its AMD (`given` null) or the pivot
/// order `given` (given[k] = vertex eliminated k-th).
struct CholmodOrdering {
  std::vector<int> order;  // order[k] = vertex eliminated k-th (post-ordered when `given`)
  double nonzeros = 0.0;   // predicted nnz(L) including the diagonal (CHOLMOD's lnz)
  double flops = 0.0;      // predicted factorisation flops (CHOLMOD's fl)
};
inline CholmodOrdering cholmod_ordering(const Eigen::SparseMatrix<double>& A, const std::vector<int>* given) {
  Eigen::SparseMatrix<double> compressed;
  cholmod_sparse S = cholmod_lower_view(A, compressed);
  CholmodSession cm;
  if (!given) {
    // AMD alone: cholmod_amd reports AMD's own exact fill and flop counts in lnz and fl (the
    // same numbers as a full analysis), without the elimination tree, post-ordering and column
    // counts of cholmod_analyze, which would add to the ordering time.
    // The factorisations re-analyse (and CHOLMOD post-orders) anyway.
    std::vector<int> order(static_cast<std::size_t>(A.rows()));
    if (!cholmod_amd(&S, nullptr, 0, order.data(), &cm.c) || cm.c.status < CHOLMOD_OK) {
      if (cm.c.status == CHOLMOD_OUT_OF_MEMORY || cm.c.status == CHOLMOD_TOO_LARGE)
        throw ResourceError("fill_reducing_ordering: CHOLMOD ran out of memory");
      throw NumericalError("fill_reducing_ordering: CHOLMOD AMD failed (status " +
                           std::to_string(cm.c.status) + ")");
    }
    return {std::move(order), cm.c.lnz, cm.c.fl};
  }
  cm.c.supernodal = CHOLMOD_SIMPLICIAL;  // the ordering and counts are all we want: skip supernodal symbolic
  cm.c.nmethods = 1;
  cm.c.method[0].ordering = given ? CHOLMOD_GIVEN : CHOLMOD_AMD;
  cm.L = cholmod_analyze_p(&S, given ? const_cast<int*>(given->data()) : nullptr, nullptr, 0, &cm.c);
  if (!cm.L || cm.c.status < CHOLMOD_OK) {
    if (cm.c.status == CHOLMOD_OUT_OF_MEMORY || cm.c.status == CHOLMOD_TOO_LARGE)
      throw ResourceError("fill_reducing_ordering: CHOLMOD ran out of memory");
    throw NumericalError("fill_reducing_ordering: CHOLMOD analysis failed (status " +
                         std::to_string(cm.c.status) + ")");
  }
  const int* perm = static_cast<const int*>(cm.L->Perm);
  return {std::vector<int>(perm, perm + cm.L->n), cm.c.lnz, cm.c.fl};
}

/// Supernodal Cholesky of P A P^T by CHOLMOD with the given pivot order `order` (order[k] = the
/// vertex eliminated k-th); CHOLMOD may post-order it (same fill). Every CHOLMOD object lives
/// and dies inside this call, with its own cholmod_common, so concurrent calls are safe.
/// \throws NumericalError if A is not positive definite; ResourceError if CHOLMOD runs out of
///         memory or the factor has more than 2^31 - 1 entries (int indices).
inline ColumnFactor cholmod_supernodal(const Eigen::SparseMatrix<double>& A, std::vector<int> order,
                                       const std::string& who) {
  CholmodSession cm;
  cm.c.supernodal = CHOLMOD_SUPERNODAL;
  cm.c.nmethods = 1;
  cm.c.method[0].ordering = CHOLMOD_GIVEN;
  Eigen::SparseMatrix<double> compressed;
  cholmod_sparse S = cholmod_lower_view(A, compressed);
  auto fail = [&](const char* what) {
    if (cm.c.status == CHOLMOD_OUT_OF_MEMORY || cm.c.status == CHOLMOD_TOO_LARGE)
      throw ResourceError(who + ": CHOLMOD ran out of memory (" + what + ")");
    throw NumericalError(who + ": CHOLMOD " + what + " failed (status " + std::to_string(cm.c.status) + ")");
  };
  cm.L = cholmod_analyze_p(&S, order.data(), nullptr, 0, &cm.c);
  if (!cm.L || cm.c.status < CHOLMOD_OK) fail("analysis");
  if (cm.c.lnz > static_cast<double>(std::numeric_limits<int>::max()))
    throw ResourceError(who + ": the factor would have more than 2^31 - 1 entries (int indices)");
  std::unique_lock<std::mutex> lock(cholmod_blas_mutex(), std::defer_lock);
  if (!blas_is_reentrant()) lock.lock();
  const int ok = cholmod_factorize(&S, cm.L, &cm.c);
  if (cm.c.status == CHOLMOD_NOT_POSDEF || (ok && cm.L->minor < cm.L->n))
    throw NumericalError(who + ": sparse Cholesky factorisation failed (matrix not positive definite)");
  if (!ok || cm.c.status < CHOLMOD_OK) fail("factorisation");
  if (!cm.L->is_super || !cm.L->is_ll || cm.L->xtype != CHOLMOD_REAL)
    fail("factorisation (not a real supernodal factor)");
  if (lock.owns_lock()) lock.unlock();
  const cholmod_factor& L = *cm.L;
  ColumnFactor F;
  const auto n = static_cast<std::size_t>(L.n);
  const int ns = static_cast<int>(L.nsuper);
  const int* perm = static_cast<const int*>(L.Perm);
  const int* super = static_cast<const int*>(L.super);
  const int* pi = static_cast<const int*>(L.pi);
  const int* px = static_cast<const int*>(L.px);
  const int* srows = static_cast<const int*>(L.s);
  const double* x = static_cast<const double*>(L.x);
  F.perm.assign(perm, perm + n);
  F.colptr.assign(n + 1, 0);
  F.inv_d.resize(n);
  F.rowidx.reserve(static_cast<std::size_t>(cm.c.lnz));
  F.val.reserve(static_cast<std::size_t>(cm.c.lnz));
  for (int s = 0; s < ns; ++s) {
    const int k1 = super[s], nc = super[s + 1] - k1, nr = pi[s + 1] - pi[s];
    const double* block = x + px[s];  // nr x nc, column-major
    for (int jj = 0; jj < nc; ++jj) {
      const double ljj = block[static_cast<std::size_t>(jj) * nr + jj];
      F.inv_d[static_cast<std::size_t>(k1 + jj)] = 1.0 / (ljj * ljj);
      for (int ii = jj + 1; ii < nr; ++ii) {
        const double v = block[static_cast<std::size_t>(jj) * nr + ii];
        if (v == 0.0) continue;  // padding of a relaxed supernode
        F.rowidx.push_back(srows[pi[s] + ii]);
        F.val.push_back(v / ljj);
      }
      F.colptr[static_cast<std::size_t>(k1 + jj) + 1] = static_cast<int>(F.rowidx.size());
    }
  }
  F.nonzeros = cm.c.lnz - static_cast<double>(n);  // structural count, as Eigen reports it
  F.plan_parallel_solve(ns, super, pi, srows);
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

/// A fill-reducing ordering and the predicted cost of its factor.
struct LdltOrdering {
  /// P.indices()[v] = elimination position of vertex v.
  SymmetricPermutation P;
  /// Predicted entries of L (including its diagonal) and factorisation flops: CHOLMOD's
  /// analysis for the CHOLMOD backend, ldlt_fill() for Eigen's (there only when `automatic`
  /// had to compare); negative when not predicted.
  double nonzeros = -1.0, flops = -1.0;
  /// flops / nonzeros (large for factors with big dense blocks), or -1.
  double flops_per_entry() const { return nonzeros > 0.0 && flops >= 0.0 ? flops / nonzeros : -1.0; }
};

/// FillOrdering::automatic tries nested dissection only when AMD's factor predicts at least
/// this many flops per entry of L, i.e. has large dense separator blocks: only there can the
/// geometric nested dissection win (regular meshes such as icospheres; on scanned meshes AMD's
/// factor is smaller; docs/benchmarks.md). Below it the second ordering and its analysis are
/// skipped. Not a clean divide, so above it both are computed and the cheaper one kept.
inline constexpr double kNestedDissectionMinFlopsPerEntry = 120.0;

/// The ordering chosen by `how` for a factorisation by `backend`, with its predicted cost.
/// With `automatic`: AMD, and where its factor has dense blocks
/// (kNestedDissectionMinFlopsPerEntry) also geometric nested dissection, keeping the one with
/// the smaller factor: neither wins everywhere (nested dissection on regular meshes, AMD on
/// scanned ones). For the Eigen backend the measure
/// is ldlt_fill() over Eigen's AMD (flops); where orders_with_cholmod(backend) it is CHOLMOD's
/// AMD with AMD's own fill and flop counts (nnz(L)), and CHOLMOD's analysis of the
/// nested-dissection order.
/// \throws InvalidArgument on a size mismatch; ResourceError / NumericalError if CHOLMOD's
///         analysis runs out of memory or fails.
inline LdltOrdering analyse_ordering(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                     FillOrdering how = FillOrdering::automatic,
                                     LdltBackend backend = LdltBackend::automatic) {
  if (A.rows() != A.cols() || X.rows() != A.rows())
    throw InvalidArgument("fill_reducing_ordering: size mismatch");
#if DESCRY_HAS_CHOLMOD
  if (orders_with_cholmod(backend)) {
    auto to_result = [&](const detail::CholmodOrdering& o) {
      LdltOrdering r{SymmetricPermutation(A.rows()), o.nonzeros, o.flops};
      for (std::size_t k = 0; k < o.order.size(); ++k) r.P.indices()[o.order[k]] = static_cast<int>(k);
      return r;
    };
    auto nd_order = [&] {
      const SymmetricPermutation nd = nested_dissection_ordering(A, X);
      std::vector<int> order(static_cast<std::size_t>(nd.size()));
      for (Eigen::Index v = 0; v < nd.size(); ++v)
        order[static_cast<std::size_t>(nd.indices()[v])] = static_cast<int>(v);
      return order;
    };
    if (how == FillOrdering::nested_dissection) {
      const std::vector<int> order = nd_order();
      return to_result(detail::cholmod_ordering(A, &order));
    }
    const detail::CholmodOrdering amd = detail::cholmod_ordering(A, nullptr);
    if (how == FillOrdering::amd || !(amd.flops >= kNestedDissectionMinFlopsPerEntry * amd.nonzeros))
      return to_result(amd);
    const std::vector<int> order = nd_order();
    const detail::CholmodOrdering nd = detail::cholmod_ordering(A, &order);
    return to_result(nd.nonzeros < amd.nonzeros ? nd : amd);
  }
#else
  (void)backend;
#endif
  if (how == FillOrdering::amd) return {amd_ordering(A)};
  if (how == FillOrdering::nested_dissection) return {nested_dissection_ordering(A, X)};
  LdltOrdering amd{amd_ordering(A)};
  std::tie(amd.nonzeros, amd.flops) = ldlt_fill(A, amd.P);
  if (!(amd.flops >= kNestedDissectionMinFlopsPerEntry * amd.nonzeros)) return amd;
  LdltOrdering nd{nested_dissection_ordering(A, X)};
  std::tie(nd.nonzeros, nd.flops) = ldlt_fill(A, nd.P);
  return nd.flops <= amd.flops ? nd : amd;
}

/// The permutation of analyse_ordering(A, X, how, backend).
inline SymmetricPermutation fill_reducing_ordering(const Eigen::SparseMatrix<double>& A,
                                                   const VertexMatrix& X,
                                                   FillOrdering how = FillOrdering::automatic,
                                                   LdltBackend backend = LdltBackend::automatic) {
  return analyse_ordering(A, X, how, backend).P;
}

/// Sparse Cholesky (supernodal LL^T, ours or CHOLMOD's, or Eigen's simplicial LDL^T) of P A P^T
/// for a symmetric positive definite A, solving A x = b; an indefinite or singular A is an
/// error. solve() is const and may run concurrently from several threads: the CHOLMOD backend
/// keeps no CHOLMOD object after the constructor (the factor is copied into plain column arrays
/// and solved by our own substitutions), so no cholmod_common is ever shared between threads.
///
/// Why a supernodal factorisation: it does the dense parts of the factor (the separators of a
/// surface mesh) with dense kernels, and ours also avoids CHOLMOD's per-call overheads on the
/// small supernodes of surface meshes (linalg/supernodal_cholesky.hpp).
class SparseLdlt {
 public:
  /// \param A symmetric, both triangles or the lower one stored (the lower one is used).
  /// \param P a symmetric permutation, e.g. nested_dissection_ordering(A, X).
  /// \param backend see LdltBackend; all give the same solution up to rounding.
  /// \param factor_threads >= 2 lets the supernodal backend factor the two halves of the
  ///        elimination tree concurrently (bit-identical factor); ignored by the others.
  /// \throws NumericalError (message prefixed by `who`) if the factorisation fails;
  ///         InvalidArgument for LdltBackend::cholmod in a build without CHOLMOD or a size
  ///         mismatch; ResourceError for a factor beyond int indices (2^31 - 1 entries).
  SparseLdlt(const Eigen::SparseMatrix<double>& A, const SymmetricPermutation& P,
             const char* who = "sparse_ldlt", LdltBackend backend = LdltBackend::automatic,
             int factor_threads = 1)
      : P_(P), backend_(resolve_backend(backend)) {
    init(A, who, factor_threads);
  }
  /// The same with an analysed ordering (analyse_ordering() for this A or a matrix with the same
  /// pattern).
  SparseLdlt(const Eigen::SparseMatrix<double>& A, const LdltOrdering& ordering,
             const char* who = "sparse_ldlt", LdltBackend backend = LdltBackend::automatic,
             int factor_threads = 1)
      : P_(ordering.P), backend_(resolve_backend(backend)) {
    init(A, who, factor_threads);
  }
  /// The supernodal backend with a symbolic analysis done once for A's pattern and ordering
  /// (supernodal_analysis(), or symbolic() of another SparseLdlt): only the numeric
  /// factorisation runs. The analysis is shared, read-only.
  /// \throws NumericalError if A is not positive definite; InvalidArgument if `symbolic` is
  ///         null or A does not have its pattern.
  SparseLdlt(const Eigen::SparseMatrix<double>& A, std::shared_ptr<const SupernodalSymbolic> symbolic,
             const char* who = "sparse_ldlt", int factor_threads = 1)
      : backend_(LdltBackend::supernodal), symbolic_(std::move(symbolic)) {
    if (!symbolic_) throw InvalidArgument(std::string(who) + ": no symbolic analysis given");
    super_ = supernodal_factor(*symbolic_, A, who, factor_threads);
    // P_ = the analysis's (post-ordered) pivot order, for rows() and symmetry with the others.
    P_.resize(symbolic_->n);
    for (int k = 0; k < symbolic_->n; ++k) P_.indices()[symbolic_->perm[static_cast<std::size_t>(k)]] = k;
  }
  SparseLdlt(const SparseLdlt&) = delete;
  SparseLdlt& operator=(const SparseLdlt&) = delete;

 private:
  void init(const Eigen::SparseMatrix<double>& A, const char* who, int factor_threads) {
    if (A.rows() != A.cols() || P_.size() != A.rows())
      throw InvalidArgument(std::string(who) + ": matrix and permutation sizes differ");
    if (backend_ == LdltBackend::supernodal) {
      symbolic_ = std::make_shared<const SupernodalSymbolic>(supernodal_analysis(A, P_));
      super_ = supernodal_factor(*symbolic_, A, who, factor_threads);
      return;
    }
    if (backend_ == LdltBackend::cholmod) {
#if DESCRY_HAS_CHOLMOD
      std::vector<int> order(static_cast<std::size_t>(P_.size()));
      for (Eigen::Index v = 0; v < P_.size(); ++v)
        order[static_cast<std::size_t>(P_.indices()[v])] = static_cast<int>(v);
      super_ = detail::cholmod_supernodal(A, std::move(order), who);
      return;
#else
      throw InvalidArgument(std::string(who) + ": descry was built without CHOLMOD (DESCRY_WITH_CHOLMOD)");
#endif
    }
    const Eigen::SparseMatrix<double> Ap = detail::permuted_upper(A, P_);
    ldlt_.compute(Ap);
    // Eigen only fails on an exactly zero pivot; a negative one means A is indefinite, which
    // CHOLMOD reports, so report it here too (same contract for both backends).
    if (ldlt_.info() != Eigen::Success || !(ldlt_.vectorD().array() > 0.0).all())
      throw NumericalError(std::string(who) +
                           ": sparse LDL^T factorisation failed (matrix not positive definite)");
    if (!ldlt_.matrixL().nestedExpression().isCompressed())
      throw NumericalError(std::string(who) + ": unexpected uncompressed factor");
    inv_d_ = ldlt_.vectorD().cwiseInverse();
  }

 public:
  Eigen::Index rows() const { return P_.size(); }
  /// The backend in use (never `automatic`).
  LdltBackend backend() const { return backend_; }
  /// x = A^{-1} b.
  /// \param threads 2 lets the supernodal and CHOLMOD backends solve the two halves of the elimination tree
  ///        on two threads (the caller's and one more) when the factor splits evenly and is large
  ///        enough (~1.5-1.8x on 100K+ vertices); the result is the same for any thread timing.
  ///        Ignored by the Eigen backend.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, int threads = 1) const {
    if (b.size() != rows()) throw InvalidArgument("sparse_ldlt: right-hand side has the wrong size");
    if (backend_ == LdltBackend::cholmod || backend_ == LdltBackend::supernodal) {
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
    // Our substitution over Eigen's factor arrays: the permutations fused into the copies.
    const auto n = static_cast<Eigen::Index>(P_.size());
    const int* pos = P_.indices().data();
    Eigen::VectorXd y(n), x(n);
    for (Eigen::Index v = 0; v < n; ++v) y[pos[v]] = b[v];
    const auto& L = ldlt_.matrixL().nestedExpression();
    detail::ldl_solve_in_place(static_cast<int>(n), L.outerIndexPtr(), L.innerIndexPtr(), L.valuePtr(),
                               inv_d_.data(), y.data());
    for (Eigen::Index v = 0; v < n; ++v) x[v] = y[pos[v]];
    return x;
  }
  /// True when solve(b, 2) really uses two threads (supernodal or CHOLMOD backend, a large factor whose
  /// elimination tree splits into two halves of comparable work).
  bool parallel_solve_available() const { return backend_ != LdltBackend::eigen && !super_.bins[0].empty(); }
  /// The supernodal backend's symbolic analysis (null for the others): pass it to the
  /// constructor above to factor another matrix of the same pattern without re-analysing.
  const std::shared_ptr<const SupernodalSymbolic>& symbolic() const { return symbolic_; }
  /// Number of non-zeros of the factor L below its diagonal (a measure of fill; the same count
  /// for every backend and one ordering).
  Eigen::Index factor_nonzeros() const {
    if (backend_ != LdltBackend::eigen) return static_cast<Eigen::Index>(super_.nonzeros);
    return ldlt_.matrixL().nestedExpression().nonZeros();
  }

 private:
  SymmetricPermutation P_;
  LdltBackend backend_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
  Eigen::VectorXd inv_d_;       // D^{-1} of the Eigen factor
  detail::ColumnFactor super_;  // the CHOLMOD and supernodal backends' factor
  std::shared_ptr<const SupernodalSymbolic> symbolic_;
};

}  // namespace descry
