// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The k smallest eigenpairs of the Laplace-Beltrami operator, C phi = lambda R phi (eq. 2 of
/// Mohamed & Ben Hamza), with C the PSD cotangent stiffness (linalg/cotan_laplacian.hpp) and R
/// the lumped mass (linalg/mass_matrix.hpp). On the unit sphere lambda_l = l (l + 1) with
/// multiplicity 2 l + 1; eigenvalues are in 1/m^2 and scale as 1/length^2.
///
/// **Method.** Shift-and-invert Lanczos on (C - sigma R)^{-1} R in the R-inner product, with
/// sigma a small negative shift (so C - sigma R is symmetric positive definite) factored once
/// by SparseLdlt (linalg/sparse_ldlt.hpp: descry's own supernodal Cholesky by default, CHOLMOD
/// or Eigen's `SimplicialLDLT` on request) over AMD or, where it pays, a geometric
/// nested-dissection ordering; each Lanczos step is one back-substitution, on two threads for
/// large factors (`solve_threads`). The Lanczos run is our own unrestarted one with full
/// re-orthogonalisation, which tests Spectra's convergence criterion after every step and so
/// stops after 12-20 steps on typical meshes (k = 3); only if it has not converged within the
/// basis size `ncv` (by default at least 6 steps per non-zero pair) does Spectra's implicitly
/// restarted `SymGEigsShiftSolver` take over. The kernel of C is
/// known in closed form (one constant function per connected component), so it is *deflated*:
/// the operator projects it out R-orthogonally, Lanczos only sees the non-zero spectrum, and
/// the c zero eigenpairs are reported exactly as (0, 1_component / sqrt(area_component)). So a
/// mesh with c components reports a zero eigenvalue of multiplicity c without relying on a
/// Krylov method to resolve a c-fold eigenvalue (which it cannot do reliably). Small problems
/// (#V <= `dense_max`) are solved densely per component.
///
/// **Conventions.**
/// - eigenvalues ascending; zero eigenpairs first, ordered by the lowest vertex of their component;
/// - eigenvectors R-orthonormal: Phi^T R Phi = I (not Euclidean-orthonormal, LaPy #14);
/// - sign: each eigenvector is flipped so that its entry of largest magnitude is positive; among
///   entries within a relative 1e-9 of that magnitude the lowest vertex index decides. This is
///   deterministic for a given mesh, but an eigenvector of a repeated eigenvalue is only defined
///   up to a rotation inside its eigenspace (on the sphere, the three l = 1 functions).

#include <Spectra/SymGEigsShiftSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/linalg/cotan_laplacian.hpp"
#include "descry/linalg/mass_matrix.hpp"
#include "descry/linalg/sparse_ldlt.hpp"
#include "descry/mesh/topology.hpp"

namespace descry {

/// Options of laplace_beltrami_eigs() and LaplaceBeltramiSolver.
struct LaplaceBeltramiOptions {
  /// Number of eigenpairs (the smallest), 1 <= k <= #V.
  int k = 3;
  /// Vertex areas in R.
  MassType mass = MassType::voronoi;
  /// Build C on the intrinsic Delaunay triangulation (see cotan_laplacian.hpp).
  bool intrinsic_delaunay = false;
  /// Shift sigma times the surface area (dimensionless; sigma = shift / area in 1/m^2). Must be < 0.
  double shift = -1e-6;
  /// Relative tolerance of Spectra on the Ritz values of the shifted-inverted operator.
  double tolerance = 1e-10;
  /// Bound on Lanczos restarts.
  int max_iterations = 1000;
  /// Lanczos basis size; 0 picks min(#V, max(2 k + 1, 20)) for Spectra's restarted solver and
  /// lets the unrestarted pass before it run up to max(that, 6 (k - zero eigenvalues)) steps.
  int ncv = 0;
  /// If fewer than k eigenpairs converge: true throws ConvergenceError; false returns the
  /// converged ones (ascending, possibly with gaps) and sets `converged` and `info`.
  bool strict = true;
  /// |lambda| * area below this counts as a zero eigenvalue in `zero_multiplicity`.
  double zero_tolerance = 1e-8;
  /// Problems with at most this many vertices are solved with a dense eigensolver.
  int dense_max = 200;
  /// Passed to vertex_areas(): 0 throws on vertices with zero area (isolated vertices).
  double min_vertex_area = 0.0;
  /// Lanczos finds one vector per eigenspace, so on meshes with exact symmetries (icospheres,
  /// tori, grids) copies of a repeated eigenvalue can be missed. With this on, extra one-pair
  /// passes with everything found deflated look for them, each from a fresh start vector: first
  /// a short screening pass that stops once its estimate (an upper bound) is below the k-th
  /// eigenvalue or a pessimistic error bound keeps it above (3-5 solves on the benchmark meshes,
  /// versus 12-20 for the first pass at k = 3), and only for a candidate a full-accuracy pass;
  /// each finds at most one missing copy, at most `max_passes` passes. Costs ~20-30% of the
  /// Lanczos time on meshes without symmetry; off, a k-th eigenvalue of a symmetric mesh may
  /// be a higher one.
  bool verify_multiplicity = true;
  int max_passes = 16;
  /// Fill-reducing ordering of the factorisation (linalg/sparse_ldlt.hpp).
  FillOrdering ordering = FillOrdering::automatic;
  /// Sparse Cholesky implementation (descry's supernodal one by default; CHOLMOD or Eigen on
  /// request; linalg/sparse_ldlt.hpp).
  LdltBackend backend = LdltBackend::automatic;
  /// Threads of the supernodal factorisation and of each back-substitution (SparseLdlt::solve):
  /// 1 = the calling thread only, 2 = split the elimination tree over two threads, 0 (default) =
  /// two when the machine has two or more cores. The factor is the same bit for bit on any
  /// thread count; a two-thread solve (factors of ~1.5M+ entries, ~30K+ vertices) adds its two
  /// halves' updates in a fixed order, so results are deterministic per thread count but can
  /// differ from one thread's in the last bits (docs/benchmarks.md gives the gain).
  /// Callers that already run several solvers or solve() calls in parallel should set 1.
  int solve_threads = 0;
};

/// Result of laplace_beltrami_eigs().
struct LaplaceBeltramiResult {
  /// Ascending eigenvalues in 1/m^2 (k of them unless a non-strict solve fell short).
  Eigen::VectorXd eigenvalues;
  /// #V by eigenvalues.size(), R-orthonormal columns, sign as in the file comment.
  Eigen::MatrixXd eigenvectors;
  /// Number of eigenpairs returned that met the tolerance (== eigenvalues.size()).
  int converged = 0;
  /// Spectra's status of the Lanczos solve (Successful when none was needed).
  Spectra::CompInfo info = Spectra::CompInfo::Successful;
  /// Number of zero eigenvalues among those returned (numerically: |lambda| * area < zero_tolerance).
  int zero_multiplicity = 0;
  /// Connected components of the mesh (through faces; isolated vertices count as components).
  int num_components = 0;
  /// Lanczos restarts and operator applications (0 for the dense path).
  int iterations = 0;
  int operations = 0;
};

namespace detail {

/// Flips each column so its largest-magnitude entry (lowest index among near-ties) is positive.
inline void fix_signs(Eigen::MatrixXd& Phi) {
  for (Eigen::Index j = 0; j < Phi.cols(); ++j) {
    const double mx = Phi.col(j).cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < Phi.rows(); ++i)
      if (std::abs(Phi(i, j)) >= (1.0 - 1e-9) * mx) {
        if (Phi(i, j) < 0) Phi.col(j) *= -1.0;
        break;
      }
  }
}

/// R-orthogonal projection onto the complement of the per-component constants and of the
/// already found (locked) eigenvectors W (R-orthonormal columns).
struct KernelProjector {
  const std::vector<Index>* label = nullptr;
  const VertexField* area = nullptr;
  std::vector<double> comp_area;
  const Eigen::MatrixXd* W = nullptr;

  /// x -= R z (z^T x) over the kernel and W: makes x Euclidean-orthogonal to them.
  void project_dual(double* x) const {
    const auto n = static_cast<Index>(label->size());
    if (comp_area.size() == 1) {
      // One component (the usual case): a vectorised pass without the labels.
      Eigen::Map<Eigen::VectorXd> xv(x, n);
      xv -= (xv.sum() / comp_area[0]) * *area;
    } else {
      std::vector<double> s(comp_area.size(), 0.0);
      for (Index i = 0; i < n; ++i) s[(*label)[i]] += x[i];
      for (Index i = 0; i < n; ++i) x[i] -= (*area)[i] * s[(*label)[i]] / comp_area[(*label)[i]];
    }
    if (W && W->cols() > 0) {
      Eigen::Map<Eigen::VectorXd> xv(x, n);
      const Eigen::VectorXd c = W->transpose() * xv;
      xv -= area->cwiseProduct(*W * c);
    }
  }
  /// y -= z (z^T R y) over the kernel and W: makes y R-orthogonal to them.
  void project(double* y) const {
    const auto n = static_cast<Index>(label->size());
    if (comp_area.size() == 1) {
      Eigen::Map<Eigen::VectorXd> yv(y, n);
      yv.array() -= area->dot(yv) / comp_area[0];
    } else {
      std::vector<double> s(comp_area.size(), 0.0);
      for (Index i = 0; i < n; ++i) s[(*label)[i]] += (*area)[i] * y[i];
      for (Index i = 0; i < n; ++i) y[i] -= s[(*label)[i]] / comp_area[(*label)[i]];
    }
    if (W && W->cols() > 0) {
      Eigen::Map<Eigen::VectorXd> yv(y, n);
      const Eigen::VectorXd c = W->transpose() * area->cwiseProduct(yv);
      yv -= *W * c;
    }
  }
};

/// Spectra operator y = P (C - sigma R)^{-1} P' x with the kernel deflated; the factorisation
/// belongs to the caller and was made for the solver's fixed shift.
class DeflatedShiftInvertOp {
 public:
  using Scalar = double;
  DeflatedShiftInvertOp(const SparseLdlt& ldlt, const KernelProjector& P, int threads)
      : ldlt_(ldlt), P_(P), n_(static_cast<Eigen::Index>(P.label->size())), threads_(threads) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double) {}  // the shift is baked into the factorisation
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x_in, n_);
    P_.project_dual(x.data());
    Eigen::Map<Eigen::VectorXd> y(y_out, n_);
    y = ldlt_.solve(x, threads_);
    P_.project(y_out);
  }

 private:
  const SparseLdlt& ldlt_;
  const KernelProjector& P_;
  Eigen::Index n_;
  int threads_;
};

/// Spectra operator y = R x for the diagonal mass matrix.
class DiagonalProdOp {
 public:
  using Scalar = double;
  explicit DiagonalProdOp(const VertexField& d) : d_(d) {}
  Eigen::Index rows() const { return d_.size(); }
  Eigen::Index cols() const { return d_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<Eigen::VectorXd>(y_out, d_.size()) =
        d_.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x_in, d_.size()));
  }

 private:
  const VertexField& d_;
};

inline void check_lb_options(const LaplaceBeltramiOptions& o) {
  if (o.k < 1) throw InvalidArgument("laplace_beltrami_eigs: k must be >= 1, got " + std::to_string(o.k));
  if (!(o.shift < 0.0) || !std::isfinite(o.shift))
    throw InvalidArgument("laplace_beltrami_eigs: shift must be negative and finite");
  if (!(o.tolerance > 0.0 && o.tolerance < 1.0))
    throw InvalidArgument("laplace_beltrami_eigs: tolerance must be in (0, 1)");
  if (o.max_iterations < 1) throw InvalidArgument("laplace_beltrami_eigs: max_iterations must be >= 1");
  if (o.ncv < 0) throw InvalidArgument("laplace_beltrami_eigs: ncv must be >= 0");
  if (!(o.zero_tolerance >= 0.0)) throw InvalidArgument("laplace_beltrami_eigs: zero_tolerance must be >= 0");
  if (o.dense_max < 0) throw InvalidArgument("laplace_beltrami_eigs: dense_max must be >= 0");
  if (o.solve_threads < 0) throw InvalidArgument("laplace_beltrami_eigs: solve_threads must be >= 0");
}

}  // namespace detail

/// Prepares the Laplace-Beltrami eigenproblem of one mesh: assembles C and R and factors
/// C - sigma R once; solve() then runs Lanczos for any k without refactoring. solve() is const
/// and may be called from several threads at once.
class LaplaceBeltramiSolver {
 public:
  /// \tparam M a model of TriangleMesh.
  /// \throws InvalidMeshError for an empty mesh, bad coordinates or indices, zero-area vertices
  ///         (unless `opts.min_vertex_area > 0`).
  /// \throws InvalidArgument for options outside their domain.
  /// \throws NumericalError if C - sigma R cannot be factored.
  template <TriangleMesh M>
  explicit LaplaceBeltramiSolver(const M& mesh, const LaplaceBeltramiOptions& opts = {}) : opts_(opts) {
    detail::check_lb_options(opts_);
    C_ = cotan_laplacian(mesh, {.intrinsic_delaunay = opts_.intrinsic_delaunay});
    area_ = descry::vertex_areas(mesh, {.type = opts_.mass, .min_vertex_area = opts_.min_vertex_area});
    total_area_ = area_.sum();
    {
      // Isolated vertices are components of their own: every matrix row needs a label.
      ConnectedComponents cc = vertex_components(mesh, IsolatedVertices::own_component);
      num_components_ = static_cast<int>(cc.count);
      label_ = std::move(cc.vertex_label);
    }
    proj_.label = &label_;
    proj_.area = &area_;
    proj_.comp_area.assign(static_cast<std::size_t>(num_components_), 0.0);
    for (std::size_t i = 0; i < label_.size(); ++i)
      proj_.comp_area[label_[i]] += area_[static_cast<Eigen::Index>(i)];
    sigma_ = opts_.shift / total_area_;
    if (num_vertices() > opts_.dense_max) {
      VertexMatrix X(num_vertices(), 3);
      for (Index i = 0; i < num_vertices(); ++i) X.row(i) = Vector3(position(mesh, i)).transpose();
      factor(X);
    }
  }

  LaplaceBeltramiSolver(const LaplaceBeltramiSolver&) = delete;
  LaplaceBeltramiSolver& operator=(const LaplaceBeltramiSolver&) = delete;

  /// The k smallest eigenpairs (k from the options).
  /// \throws ConvergenceError (strict) if fewer than k converge; NumericalError on non-finite output;
  ///         InvalidArgument if k > #V.
  LaplaceBeltramiResult solve() const { return solve(opts_.k); }

  /// The k smallest eigenpairs, other settings from the options.
  LaplaceBeltramiResult solve(int k) const {
    const Index n = num_vertices();
    if (k < 1 || k > n)
      throw InvalidArgument("laplace_beltrami_eigs: k = " + std::to_string(k) +
                            " outside [1, #V = " + std::to_string(n) + "]");
    LaplaceBeltramiResult res;
    res.num_components = num_components_;
    std::vector<double> vals;
    std::vector<Eigen::VectorXd> vecs;
    // The kernel: one constant per component, R-normalised.
    const int nzero = std::min(k, num_components_);
    for (int c = 0; c < nzero; ++c) {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      const double s = 1.0 / std::sqrt(proj_.comp_area[c]);
      for (Index i = 0; i < n; ++i)
        if (label_[i] == c) z[i] = s;
      vals.push_back(0.0);
      vecs.push_back(std::move(z));
    }
    const int nev = k - nzero;
    int wanted = k;
    if (nev > 0) {
      if (n <= opts_.dense_max)
        solve_dense(nev, vals, vecs);
      else
        solve_lanczos(nev, vals, vecs, res, wanted);
    }
    res.eigenvalues.resize(static_cast<Eigen::Index>(vals.size()));
    res.eigenvectors.resize(n, static_cast<Eigen::Index>(vals.size()));
    for (std::size_t j = 0; j < vals.size(); ++j) {
      res.eigenvalues[static_cast<Eigen::Index>(j)] = vals[j];
      res.eigenvectors.col(static_cast<Eigen::Index>(j)) = vecs[j];
    }
    detail::fix_signs(res.eigenvectors);
    if (!res.eigenvalues.allFinite() || !res.eigenvectors.allFinite())
      throw NumericalError("laplace_beltrami_eigs: non-finite eigenpairs (degenerate mesh?)");
    res.converged = static_cast<int>(vals.size());
    for (double l : vals) res.zero_multiplicity += std::abs(l) * total_area_ < opts_.zero_tolerance;
    if (opts_.strict && res.converged < wanted)
      throw ConvergenceError("laplace_beltrami_eigs: only " + std::to_string(res.converged) + " of " +
                             std::to_string(wanted) + " eigenpairs converged in " +
                             std::to_string(opts_.max_iterations) +
                             " iterations (raise ncv or max_iterations)");
    return res;
  }

  Index num_vertices() const { return static_cast<Index>(area_.size()); }
  int num_components() const { return num_components_; }
  /// Component label (0..c-1, by lowest vertex) of every vertex.
  const std::vector<Index>& component_labels() const { return label_; }
  /// The stiffness matrix C and the vertex areas (diagonal of R) in use.
  const Eigen::SparseMatrix<double>& stiffness() const { return C_; }
  const VertexField& vertex_areas() const { return area_; }
  /// The absolute shift sigma in 1/m^2.
  double shift() const { return sigma_; }

 private:
  void factor(const VertexMatrix& X) {
    Eigen::SparseMatrix<double> A = C_;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= sigma_ * area_[i];
    // The supernodal backend may factor on as many threads as the solves use (solve_threads).
    const int threads = resolve_ldlt_threads(opts_.solve_threads);
    ldlt_ = std::make_unique<SparseLdlt>(A, analyse_ordering(A, X, opts_.ordering, opts_.backend),
                                         "laplace_beltrami_eigs (C - sigma R)", opts_.backend, threads);
  }

  void solve_dense(int nev, std::vector<double>& vals, std::vector<Eigen::VectorXd>& vecs) const {
    // Per component, so the kernel of each is exactly its constant (dropped: already added).
    const Index n = num_vertices();
    struct Pair {
      double value;
      Eigen::VectorXd vec;
    };
    std::vector<Pair> all;
    const Eigen::MatrixXd Cd(C_);
    for (int c = 0; c < num_components_; ++c) {
      std::vector<Index> idx;
      for (Index i = 0; i < n; ++i)
        if (label_[i] == c) idx.push_back(i);
      const auto m = static_cast<Eigen::Index>(idx.size());
      if (m < 2) continue;
      Eigen::MatrixXd S(m, m);
      Eigen::VectorXd isq(m);
      for (Eigen::Index a = 0; a < m; ++a) isq[a] = 1.0 / std::sqrt(area_[idx[a]]);
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b) S(a, b) = Cd(idx[a], idx[b]) * isq[a] * isq[b];
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
      if (es.info() != Eigen::Success)
        throw NumericalError("laplace_beltrami_eigs: dense eigensolver failed");
      for (Eigen::Index j = 1; j < std::min<Eigen::Index>(m, nev + 1); ++j) {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
        for (Eigen::Index a = 0; a < m; ++a) v[idx[a]] = es.eigenvectors()(a, j) * isq[a];
        all.push_back({std::max(0.0, es.eigenvalues()[j]), std::move(v)});
      }
    }
    std::stable_sort(all.begin(), all.end(), [](const Pair& x, const Pair& y) { return x.value < y.value; });
    for (std::size_t j = 0; j < all.size() && static_cast<int>(j) < nev; ++j) {
      vals.push_back(all[j].value);
      vecs.push_back(std::move(all[j].vec));
    }
  }

  struct LanczosPass {
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
    Spectra::CompInfo info = Spectra::CompInfo::Successful;
    int iterations = 0, operations = 0;
    bool clear = false;  // screening: even a pessimistic bound stays above the threshold
  };

  // One shift-invert Lanczos run for the nev smallest eigenpairs outside the kernel and W.
  // ncv_hint > 0 and tol > 0 override the options (the cheap screening pass below). First an
  // unrestarted Lanczos that tests convergence after every step (krylov_pass); only if it has
  // not converged within the basis size, Spectra's implicitly restarted solver from scratch.
  // `candidate_below` > 0 lets the unrestarted pass stop early once a Ritz value is below it.
  LanczosPass lanczos_pass(int nev, const Eigen::MatrixXd* W, int ncv_hint = 0, double tol = 0.0,
                           double candidate_below = 0.0) const {
    const Index n = num_vertices();
    const Index room = n - num_components_ - (W ? static_cast<Index>(W->cols()) : 0);
    int ncv = ncv_hint > 0 ? ncv_hint : opts_.ncv > 0 ? opts_.ncv : std::max(2 * nev + 1, 20);
    ncv = static_cast<int>(std::min<Index>(ncv, room));
    if (ncv <= nev)
      throw InvalidArgument("laplace_beltrami_eigs: ncv must exceed the number of non-zero eigenpairs");
    detail::KernelProjector P = proj_;
    P.W = W;
    const int threads = resolve_ldlt_threads(opts_.solve_threads);
    detail::DeflatedShiftInvertOp op(*ldlt_, P, threads);
    // A deterministic start vector with no component in the deflated space. Each extra pass
    // (W given) draws a new one: deflating W from the first pass's vector would also remove
    // its whole component in the eigenspace of a found eigenvalue, so a missing copy could
    // then only grow out of rounding errors.
    Eigen::VectorXd v0(n);
    if (!W || W->cols() == 0) {
      for (Index i = 0; i < n; ++i) v0[i] = std::sin(1.0 + 12.9898 * i) + 0.5 * std::cos(78.233 * i);
    } else {
      const auto seed = static_cast<std::uint64_t>(W->cols());
      for (Index i = 0; i < n; ++i) {
        // splitmix64 of (seed, i), mapped to [-1, 1).
        std::uint64_t z = (seed << 32) + static_cast<std::uint64_t>(i) + 0x9e3779b97f4a7c15ull;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        v0[i] = static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
      }
    }
    Eigen::VectorXd Rv = area_.cwiseProduct(v0);
    P.project_dual(Rv.data());
    v0 = Rv.cwiseQuotient(area_);
    const double tolerance = tol > 0.0 ? tol : opts_.tolerance;
    // The unrestarted pass stops at convergence, so a longer one costs nothing where it is not
    // needed; past k = 3 it needs ~6 steps per pair (25-31 for k = 6, 35-55 for k = 10 on the
    // benchmark meshes), and failing at 20 discarded those steps and restarted Spectra from
    // scratch (k = 6 on a 10K mesh: 57 solves instead of 31).
    const int steps =
        ncv_hint > 0 || opts_.ncv > 0 ? ncv : static_cast<int>(std::min<Index>(std::max(ncv, 6 * nev), room));
    LanczosPass out;
    if (krylov_pass(op, v0, nev, steps, tolerance, candidate_below, out)) return out;
    const int wasted = out.operations;
    detail::DiagonalProdOp Bop(area_);
    Spectra::SymGEigsShiftSolver<detail::DeflatedShiftInvertOp, detail::DiagonalProdOp,
                                 Spectra::GEigsMode::ShiftInvert>
        eigs(op, Bop, nev, ncv, sigma_);
    eigs.init(v0.data());
    eigs.compute(Spectra::SortRule::LargestMagn, opts_.max_iterations, tolerance,
                 Spectra::SortRule::SmallestAlge);
    out = LanczosPass{};
    out.info = eigs.info();
    out.iterations = 1 + static_cast<int>(eigs.num_iterations());
    out.operations = wasted + static_cast<int>(eigs.num_operations());
    out.values = eigs.eigenvalues().cwiseMax(0.0);
    out.vectors = eigs.eigenvectors();
    return out;
  }

  // Lanczos without restarts on the shift-inverted operator T = op R in the R-inner product,
  // with full re-orthogonalisation (classical Gram-Schmidt, twice), checking after every step
  // whether the nev largest Ritz values of T have converged by Spectra's criterion
  // (|beta_j s_ji| < tol * max(eps^(2/3), |theta_i|)). Spectra tests only after filling its
  // whole basis (ncv = 20 steps for k = 3) and then restarts; here the pass stops at the first
  // step where the pairs have converged (12-16 steps on the benchmark meshes). Returns false
  // (with the operations spent in `out`) if they have not within `max_steps`; true with the
  // ascending eigenvalues lambda = 1/theta + sigma and R-orthonormal vectors otherwise. With
  // candidate_below > 0 (screening, nev = 1) it also stops as soon as the smallest lambda
  // estimate is below it (Ritz values of T only grow with the basis, so the estimate is an
  // upper bound of the smallest eigenvalue outside the deflated space; the caller recomputes
  // such a candidate), or clearly above it (see below); either way with the estimate.
  bool krylov_pass(const detail::DeflatedShiftInvertOp& op, const Eigen::VectorXd& v0, int nev, int max_steps,
                   double tol, double candidate_below, LanczosPass& out) const {
    const Index n = num_vertices();
    const double eps23 = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);
    Eigen::MatrixXd V(n, max_steps);
    Eigen::VectorXd alpha(max_steps), beta(max_steps);
    Eigen::VectorXd v = v0, w(n), Rw(n), h;
    double nrm = std::sqrt(v.dot(area_.cwiseProduct(v)));
    if (!(nrm > 0.0) || !std::isfinite(nrm)) return false;
    v /= nrm;
    out.operations = 0;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri;
    for (int j = 0; j < max_steps; ++j) {
      V.col(j) = v;
      Rw = area_.cwiseProduct(v);
      op.perform_op(Rw.data(), w.data());
      ++out.operations;
      // The three-term recurrence, then one classical Gram-Schmidt pass against the whole
      // basis, and a second one only if that pass removed much (norm down by 2x or more):
      // each pass reads the basis twice, which on 40K+ vertices costs a third of a solve.
      Rw = area_.cwiseProduct(w);
      alpha[j] = Rw.dot(v);
      w -= alpha[j] * v;
      if (j > 0) w -= beta[j - 1] * V.col(j - 1);
      double before = std::sqrt(std::max(0.0, w.dot(area_.cwiseProduct(w))));
      for (int pass = 0; pass < 2; ++pass) {
        Rw = area_.cwiseProduct(w);
        h.noalias() = V.leftCols(j + 1).transpose() * Rw;
        w.noalias() -= V.leftCols(j + 1) * h;
        alpha[j] += h[j];
        const double after = std::sqrt(std::max(0.0, w.dot(area_.cwiseProduct(w))));
        const bool enough = after > 0.5 * before;
        before = after;
        if (enough) break;
      }
      const double b = before;
      beta[j] = b;
      if (!std::isfinite(b)) return false;
      if (j + 1 < nev) {
        if (!(b > 0.0)) return false;  // invariant subspace too small: leave it to Spectra
        v = w / b;
        continue;
      }
      const int m = j + 1;
      const Eigen::VectorXd d = alpha.head(m);
      const Eigen::VectorXd e = beta.head(std::max(m - 1, 0));
      if (m == 1) {
        Eigen::MatrixXd T(1, 1);
        T(0, 0) = d[0];
        tri.compute(T);
      } else {
        tri.computeFromTridiagonal(d, e);
      }
      if (tri.info() != Eigen::Success) return false;
      // Eigenvalues ascending: the wanted (largest theta) are the last nev.
      const double theta_max = tri.eigenvalues()[m - 1];
      const double tiny = 1e-14 * std::max(std::abs(theta_max), eps23);
      bool converged = true;
      for (int i = m - nev; i < m; ++i) {
        const double theta = tri.eigenvalues()[i];
        if (!(std::abs(b * tri.eigenvectors()(m - 1, i)) < tol * std::max(eps23, std::abs(theta))))
          converged = false;
      }
      const bool invariant = !(b > tiny);
      bool early = false;
      if (candidate_below > 0.0 && theta_max > 0.0) {
        // Screening: a candidate as soon as the estimate is below the threshold; clearly none
        // once even a pessimistic error bound keeps it above: 10 r^2 / delta, the second-order
        // bound r^2 / delta of a Ritz value with residual r and gap delta to the rest of the
        // spectrum (estimated by the next Ritz value), ten times over.
        early = 1.0 / theta_max + sigma_ < candidate_below;
        const double r = std::abs(b * tri.eigenvectors()(m - 1, m - 1));
        if (!early && m >= 3 && r < 0.1 * theta_max) {
          const double delta = theta_max - tri.eigenvalues()[m - 2];
          out.clear = delta > 0.0 && 1.0 / (theta_max + 10.0 * r * r / delta) + sigma_ > candidate_below;
          early = out.clear;
        }
      }
      if (converged || invariant || early) {
        out.info = Spectra::CompInfo::Successful;
        out.iterations = 1;
        out.values.resize(nev);
        out.vectors.resize(n, nev);
        for (int q = 0; q < nev; ++q) {
          const int i = m - 1 - q;  // largest theta first = smallest lambda first
          const double theta = tri.eigenvalues()[i];
          if (!(theta > 0.0)) return false;
          out.values[q] = std::max(0.0, 1.0 / theta + sigma_);
          out.vectors.col(q).noalias() = V.leftCols(m) * tri.eigenvectors().col(i);
        }
        return true;
      }
      v = w / b;
    }
    return false;
  }

  void solve_lanczos(int nev, std::vector<double>& vals, std::vector<Eigen::VectorXd>& vecs,
                     LaplaceBeltramiResult& res, int& wanted) const {
    const Index n = num_vertices();
    const Index room = n - num_components_;  // dimension of the non-kernel spectrum
    if (nev > room - 1) {
      // Spectra needs nev < ncv <= dimension; ask for what exists.
      wanted -= nev - static_cast<int>(std::max<Index>(room - 1, 0));
      nev = static_cast<int>(std::max<Index>(room - 1, 0));
      if (nev == 0) return;
    }
    LanczosPass first = lanczos_pass(nev, nullptr);
    res.info = first.info;
    res.iterations = first.iterations;
    res.operations = first.operations;
    // All found pairs (R-orthonormal, ascending by construction of the merge below).
    std::vector<double> fval(first.values.data(), first.values.data() + first.values.size());
    Eigen::MatrixXd W = first.vectors;
    // A Krylov method sees one direction per eigenspace, so the copies of an exactly repeated
    // eigenvalue (symmetric meshes) are found one per extra pass: look for the smallest
    // eigenvalue outside everything found; keep it if it beats the current k-th.
    if (opts_.verify_multiplicity && first.info == Spectra::CompInfo::Successful) {
      for (int pass = 0; pass < opts_.max_passes; ++pass) {
        if (room - static_cast<Index>(W.cols()) < 3) break;
        std::vector<double> sorted = fval;
        std::sort(sorted.begin(), sorted.end());
        const double kth = sorted[std::min<std::size_t>(static_cast<std::size_t>(nev), sorted.size()) - 1];
        // Screening: a short, loose pass. Its Ritz value is accurate to ~tol relative, so one
        // clearly above the k-th found eigenvalue means no copy is missing; only a candidate
        // near or below it is recomputed at full accuracy (symmetric meshes).
        // Only an eigenvalue below `accept` changes the result (a tie with the k-th is another
        // vector of the same eigenspace). The unrestarted pass stops as soon as its estimate
        // (an upper bound) is below it, or a pessimistic error bound keeps it clearly above.
        const double accept = kth - 1e-9 * std::max(1.0, std::abs(kth));
        LanczosPass extra = lanczos_pass(1, &W, kScreenNcv, std::max(opts_.tolerance, kScreenTol),
                                         opts_.tolerance < kScreenTol ? accept : 0.0);
        res.iterations += extra.iterations;
        res.operations += extra.operations;
        if (extra.info != Spectra::CompInfo::Successful || extra.values.size() == 0 || extra.clear) break;
        if (!(extra.values[0] < kth * (1.0 + kScreenMargin))) break;
        if (opts_.tolerance < kScreenTol) {
          extra = lanczos_pass(1, &W);
          res.iterations += extra.iterations;
          res.operations += extra.operations;
          if (extra.info != Spectra::CompInfo::Successful || extra.values.size() == 0) break;
        }
        const double lam = extra.values[0];
        if (!(lam < accept)) break;
        fval.push_back(lam);
        W.conservativeResize(Eigen::NoChange, W.cols() + 1);
        W.col(W.cols() - 1) = extra.vectors.col(0);
      }
    }
    std::vector<std::size_t> order(fval.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return fval[x] < fval[y]; });
    for (std::size_t j = 0; j < order.size() && static_cast<int>(j) < nev; ++j) {
      vals.push_back(fval[order[j]]);
      vecs.push_back(W.col(static_cast<Eigen::Index>(order[j])));
    }
  }

  // Screening pass of verify_multiplicity: Krylov basis size, tolerance, and the relative margin
  // above the k-th eigenvalue within which a candidate is recomputed at full accuracy (about
  // 100x the screening tolerance: Ritz values of a loosely converged pass can be that far off).
  // (The unrestarted pass needs 4-8 steps on the benchmark meshes; 12 leaves room before the
  // restarted fallback.)
  static constexpr int kScreenNcv = 12;
  static constexpr double kScreenTol = 1e-6, kScreenMargin = 1e-4;

  LaplaceBeltramiOptions opts_;
  Eigen::SparseMatrix<double> C_;
  VertexField area_;
  double total_area_ = 0.0;
  std::vector<Index> label_;
  int num_components_ = 0;
  detail::KernelProjector proj_;
  double sigma_ = 0.0;
  std::unique_ptr<SparseLdlt> ldlt_;
};

/// The `opts.k` smallest eigenpairs of C phi = lambda R phi; see the file comment.
/// \code
/// auto r = descry::laplace_beltrami_eigs(mesh, {.k = 10});
/// // r.eigenvalues[0] == 0, r.eigenvectors.col(1) is the Fiedler function,
/// // r.eigenvectors.transpose() * R * r.eigenvectors == I
/// \endcode
/// \throws as LaplaceBeltramiSolver's constructor and solve().
template <TriangleMesh M>
LaplaceBeltramiResult laplace_beltrami_eigs(const M& mesh, const LaplaceBeltramiOptions& opts = {}) {
  return LaplaceBeltramiSolver(mesh, opts).solve();
}

/// The second eigenfunction phi_2 (Fiedler vector) of a connected mesh, R-normalised, sign as
/// in the file comment; the Morse function of the Spectral Reeb Graph.
/// \throws InvalidMeshError if the mesh has more than one connected component (phi_2 would be a
///         component indicator, not a shape function); others as laplace_beltrami_eigs().
template <TriangleMesh M>
VertexField fiedler_vector(const M& mesh, LaplaceBeltramiOptions opts = {}) {
  opts.k = 2;
  LaplaceBeltramiSolver solver(mesh, opts);
  if (solver.num_components() > 1)
    throw InvalidMeshError("fiedler_vector: the mesh has " + std::to_string(solver.num_components()) +
                           " connected components; phi_2 is only meaningful on a connected mesh "
                           "(keep the largest component first)");
  const auto r = solver.solve(2);
  return r.eigenvectors.col(1);
}

}  // namespace descry
