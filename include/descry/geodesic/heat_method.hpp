// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Geodesic distance by the heat method (Crane, Weischedel & Wardetzky, "Geodesics in heat",
/// ACM TOG 2013), a model of `GeodesicBackend` (geodesic_backend.hpp):
///
/// 1. heat: solve (A + t C) u = delta_sources, with A the lumped mass, C the PSD cotangent
///    stiffness and t = m h^2 (h the mean edge length, m = `t_coef`);
/// 2. per face X = -grad u / |grad u| (unit vectors pointing away from the sources);
/// 3. Poisson: solve C phi = -div X (integrated divergence with the cotangent formula);
/// 4. per connected component, shift phi so that its minimum over the sources is 0.
///
/// The matrices are factored once in the constructor (SparseLdlt, linalg/sparse_ldlt.hpp:
/// descry's supernodal Cholesky, one ordering and one symbolic analysis for their common
/// pattern, over the cheaper of AMD and a geometric nested-dissection ordering; two at a time
/// by default); a query costs two
/// back-substitutions (three on a mesh with boundary) and O(F) work. C is singular (constants
/// per component), so the Poisson matrix pins the lowest vertex of each component (its row and
/// column become the identity): an SPD system whose solution differs from any other by a
/// constant per component, removed in step 4.
///
/// **Boundary.** On a mesh with boundary the heat step averages the Neumann solution (the
/// natural one of the matrix above) and the Dirichlet one (u = 0 on the boundary), as the paper
/// recommends; `boundary` selects one of them alone instead. A query with a source on the
/// boundary uses the Neumann solution only (Dirichlet would erase that source).
///
/// **Robustness** (docs/algorithms.md, "Geodesics"). Far from the sources u decays like exp(-d/sqrt(t))
/// and can underflow on large meshes (geometry-central #36): each face's three u values are
/// divided by their largest magnitude before the gradient (the direction is unchanged), and a
/// face whose u is all zero, non-finite, or whose gradient vanishes, or a face below the area floor
/// of cotan_laplacian.hpp, gets X = 0 instead of a 0/0. So no NaN ever reaches the output;
/// where u underflows the distance is the smooth Poisson interpolation of its surroundings.
/// Negative values (rounding near the sources) are clamped to 0; sources are exactly 0; vertices
/// in components without a source, and vertices farther than `radius`, are +infinity.
/// Accuracy is about first order in h on good meshes; on obtuse meshes the intrinsic-Delaunay
/// Laplacian (`intrinsic_delaunay`) reduces artefacts (gptoolbox #31); then the heat and
/// Poisson matrices use it while the gradient and divergence stay on the input triangles.

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/linalg/cotan_laplacian.hpp"
#include "descry/linalg/mass_matrix.hpp"
#include "descry/linalg/sparse_ldlt.hpp"
#include "descry/mesh/check.hpp"
#include "descry/mesh/topology.hpp"

namespace descry {

namespace detail {

/// 1 for the endpoints of edges with exactly one incident face. Each edge is bucketed at its
/// lower vertex and every bucket (about the valence, twice over) sorted on its own: O(F) plus
/// sorts of valence size, rather than one global sort of the 3F edge keys.
template <TriangleMesh M>
std::vector<char> heat_boundary_vertices(const M& mesh) {
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  std::vector<Index> start(static_cast<std::size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(std::min(t[k], t[(k + 1) % 3])) + 1];
  }
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Index> other(static_cast<std::size_t>(start[nv]));
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index f = 0; f < nf; ++f) {
      const auto t = face(mesh, f);
      for (int k = 0; k < 3; ++k) {
        const Index a = t[k], b = t[(k + 1) % 3];
        other[static_cast<std::size_t>(fill[std::min(a, b)]++)] = std::max(a, b);
      }
    }
  }
  std::vector<char> out(static_cast<std::size_t>(nv), 0);
  for (Index v = 0; v < nv; ++v) {
    Index* first = other.data() + start[v];
    Index* last = other.data() + start[v + 1];
    std::sort(first, last);
    for (Index* p = first; p < last;) {
      Index* q = p + 1;
      while (q < last && *q == *p) ++q;
      if (q - p == 1) {
        out[v] = 1;
        out[*p] = 1;
      }
      p = q;
    }
  }
  return out;
}

/// num_vertices/num_faces by ADL from outside the class (whose members hide them).
template <TriangleMesh M>
Index mesh_num_vertices(const M& m) {
  return num_vertices(m);
}
template <TriangleMesh M>
Index mesh_num_faces(const M& m) {
  return num_faces(m);
}

}  // namespace detail

/// Which heat solution the heat method uses on a mesh with boundary.
enum class HeatBoundary {
  average,   ///< mean of the Neumann and Dirichlet solutions (the paper's recommendation)
  neumann,   ///< zero normal derivative (natural boundary condition)
  dirichlet  ///< u = 0 on the boundary
};

/// Options of HeatMethod and heat_geodesic_distance().
struct HeatMethodOptions {
  /// m in t = m h^2 (dimensionless, > 0). Larger is smoother and more robust, smaller sharper.
  double t_coef = 1.0;
  /// Lumped mass A of the heat step.
  MassType mass = MassType::barycentric;
  /// Use the intrinsic Delaunay cotangent Laplacian for the heat and Poisson matrices.
  bool intrinsic_delaunay = false;
  HeatBoundary boundary = HeatBoundary::average;
  /// Relative face-area floor (see CotanLaplacianOptions::area_floor); faces below it carry no
  /// gradient.
  double area_floor = 1e-10;
  /// Use a second thread: it builds the per-face records, components and boundary during the
  /// assembly and ordering (the mesh is then read from two threads at once), and the matrices
  /// are factored two at a time (the third, with boundary, on both threads).
  bool parallel_setup = true;
  /// Fill-reducing ordering of the factorisations (linalg/sparse_ldlt.hpp).
  FillOrdering ordering = FillOrdering::automatic;
  /// Sparse Cholesky implementation (descry's supernodal one by default; CHOLMOD or Eigen on
  /// request; linalg/sparse_ldlt.hpp).
  LdltBackend backend = LdltBackend::automatic;
  /// Threads per back-substitution of a query (SparseLdlt::solve; supernodal and CHOLMOD backends): 1 = the
  /// calling thread, 2 = split the elimination tree over two threads, 0 = two when the machine
  /// has two or more cores. Default 1: queries are often run in parallel already (distance
  /// matrices), which already keeps the cores busy.
  int solve_threads = 1;
};

/// Heat-method geodesic distances on one mesh, prepared once (two or three sparse LDLT
/// factorisations) and queried any number of times. Models GeodesicBackend; `distance` is
/// const and thread-safe.
/// \code
/// descry::HeatMethod heat(mesh, {.t_coef = 1.0});
/// std::vector<descry::Index> src{0};
/// descry::VertexField d = heat.distance(src);   // metres, d[0] == 0
/// \endcode
class HeatMethod {
 public:
  using Options = HeatMethodOptions;

  /// \tparam M a model of TriangleMesh.
  /// \throws InvalidMeshError for an empty mesh, non-finite coordinates, bad or repeated indices.
  /// \throws InvalidArgument for options outside their domain.
  /// \throws NumericalError if a factorisation fails.
  template <TriangleMesh M>
  explicit HeatMethod(const M& mesh, Options opts = {}) : opts_(opts) {
    check_options(opts_);
    solve_threads_ = resolve_ldlt_threads(opts_.solve_threads);
    check_nonempty(mesh, "heat_method");
    check_mesh(mesh, "heat_method");
    nv_ = detail::mesh_num_vertices(mesh);
    set_time_step(mesh);  // h first: t = m h^2 enters the heat matrix
    // The per-face records, the components and the boundary are needed only after the
    // ordering, so with parallel_setup a second thread builds them meanwhile.
    std::exception_ptr helper_error;
    std::thread helper;
    // Joins the helper on every path out of the constructor (an exception included).
    struct Joiner {
      std::thread& t;
      ~Joiner() {
        if (t.joinable()) t.join();
      }
    } joiner{helper};
    if (opts_.parallel_setup) {
      helper = std::thread([&] {
        try {
          build_faces_and_topology(mesh);
        } catch (...) {
          helper_error = std::current_exception();
        }
      });
    } else {
      build_faces_and_topology(mesh);
    }
    Eigen::SparseMatrix<double> H, P;
    assemble_heat_and_poisson(mesh, H, P);
    // One fill-reducing ordering for the common pattern of all three matrices
    // (linalg/sparse_ldlt.hpp).
    VertexMatrix X(nv_, 3);
    for (Index i = 0; i < nv_; ++i) X.row(i) = Vector3(position(mesh, i)).transpose();
    const LdltOrdering perm = analyse_ordering(H, X, opts_.ordering, opts_.backend);
    // The supernodal backend analyses the common pattern once (while the helper may still run);
    // each factorisation then only computes numbers.
    std::shared_ptr<const SupernodalSymbolic> symbolic;
    if (resolve_backend(opts_.backend) == LdltBackend::supernodal)
      symbolic = std::make_shared<const SupernodalSymbolic>(supernodal_analysis(H, perm.P));
    if (helper.joinable()) helper.join();
    if (helper_error) std::rethrow_exception(helper_error);
    Eigen::SparseMatrix<double> HD;
    const bool dirichlet = has_boundary_ && opts_.boundary != HeatBoundary::neumann;
    pin_systems(dirichlet, H, P, HD);
    factor_systems(dirichlet ? 3 : 2, {&H, &P, &HD}, perm, symbolic);
  }

  /// Number of vertices of the prepared mesh.
  Index num_vertices() const { return nv_; }
  /// The heat time step t = t_coef * h^2 in m^2, and h (mean edge length, m).
  double time_step() const { return t_; }
  double mean_edge_length() const { return h_; }
  bool has_boundary() const { return has_boundary_; }
  int num_components() const { return ncomp_; }

  /// Distances (m) from the nearest source to every vertex; see the file comment.
  /// \throws InvalidArgument for an empty source list or a source outside [0, #V).
  VertexField distance(std::span<const Index> sources) const { return distance(sources, infinity); }

  /// As distance(sources), with vertices farther than `radius` (m) set to +infinity.
  /// \throws InvalidArgument also for a negative or NaN radius.
  VertexField distance(std::span<const Index> sources, double radius) const {
    check_sources(sources, nv_, "heat_method");
    if (!(radius >= 0.0)) throw InvalidArgument("heat_method: radius must be >= 0");
    // 1. Heat.
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(nv_);
    bool source_on_boundary = false;
    for (Index s : sources) {
      delta[s] = 1.0;
      source_on_boundary = source_on_boundary || boundary_[s];
    }
    Eigen::VectorXd u;
    const bool use_dirichlet = heat_dirichlet_ && !source_on_boundary;
    if (use_dirichlet) {
      Eigen::VectorXd ud = heat_dirichlet_->solve(delta, solve_threads_);
      if (opts_.boundary == HeatBoundary::average)
        u = 0.5 * (heat_->solve(delta, solve_threads_) + ud);
      else
        u = std::move(ud);
    } else {
      u = heat_->solve(delta, solve_threads_);
    }
    // 2.-3. Normalised gradient and its integrated divergence.
    Eigen::VectorXd div = Eigen::VectorXd::Zero(nv_);
    // With G_k = grad phi_k the hat-function gradients, grad u = sum u_k G_k, and the cotangent
    // divergence of the face's X at corner k, (cot_{k+2} E_{k+2} - cot_{k+1} E_{k+1}) . X / 2,
    // is -area G_k . X: one 96-byte record per face instead of edges, normal and cotangents.
    for (const FaceData& d : faces_) {
      const double u0 = u[d.v[0]], u1 = u[d.v[1]], u2 = u[d.v[2]];
      const double s = std::max({std::abs(u0), std::abs(u1), std::abs(u2)});
      if (!(s > 0.0) || !std::isfinite(s)) continue;
      const Vector3 g = (u0 / s) * d.G[0] + (u1 / s) * d.G[1] + (u2 / s) * d.G[2];
      const double gn = g.norm();
      if (!(gn > 0.0) || !std::isfinite(gn)) continue;
      const double c = d.area / gn;  // X = -g / |g|, so -area G_k . X = c G_k . g
      for (int k = 0; k < 3; ++k) div[d.v[k]] += c * d.G[k].dot(g);
    }
    // 4. Poisson C phi = -div X, pinned vertices at 0.
    Eigen::VectorXd rhs = -div;
    for (Index i = 0; i < nv_; ++i)
      if (pinned_[i]) rhs[i] = 0.0;
    Eigen::VectorXd phi = poisson_->solve(rhs, solve_threads_);
    // Shift per component so the minimum over its sources is 0; no source -> +inf.
    std::vector<double> shift(static_cast<std::size_t>(ncomp_), infinity);
    for (Index s : sources) shift[label_[s]] = std::min(shift[label_[s]], phi[s]);
    VertexField dist(nv_);
    for (Index i = 0; i < nv_; ++i) {
      const double sh = shift[label_[i]];
      double v = std::isinf(sh) ? infinity : phi[i] - sh;
      if (!(v >= 0.0)) v = std::isnan(v) ? infinity : 0.0;
      dist[i] = v > radius ? infinity : v;
    }
    for (Index s : sources) dist[s] = 0.0;
    if (dist.hasNaN()) throw NumericalError("heat_method: NaN distance (please report this mesh)");
    return dist;
  }

 private:
  struct FaceData {
    std::array<Index, 3> v{};
    std::array<Vector3, 3> G;  // gradient of corner k's hat function: N x E_k / (2 area)
    double area = 0.0;
  };

  /// The options' domain. \throws InvalidArgument.
  static void check_options(const Options& o) {
    if (!(o.t_coef > 0.0) || !std::isfinite(o.t_coef))
      throw InvalidArgument("heat_method: t_coef must be positive and finite");
    if (!(o.area_floor >= 0.0 && o.area_floor <= 0.1))
      throw InvalidArgument("heat_method: area_floor must be in [0, 0.1]");
    if (o.solve_threads < 0) throw InvalidArgument("heat_method: solve_threads must be >= 0");
  }

  /// h_ (mean edge length over the face sides, each interior edge counted twice) and t_ = m h^2.
  template <TriangleMesh M>
  void set_time_step(const M& mesh) {
    const Index nf = detail::mesh_num_faces(mesh);
    double len_sum = 0.0;
    for (Index f = 0; f < nf; ++f) {
      const auto t = face(mesh, f);
      const Vector3 p[3] = {position(mesh, t[0]), position(mesh, t[1]), position(mesh, t[2])};
      for (int k = 0; k < 3; ++k) len_sum += (p[(k + 2) % 3] - p[(k + 1) % 3]).norm();
    }
    h_ = len_sum / (3.0 * nf);
    t_ = opts_.t_coef * h_ * h_;
  }

  /// faces_ (per-face geometry for the gradient and divergence), the components (for pinning,
  /// the shift and +inf) and the boundary vertices. Reads the mesh only: may run on a second
  /// thread while the matrices are assembled.
  template <TriangleMesh M>
  void build_faces_and_topology(const M& mesh) {
    const Index nf = detail::mesh_num_faces(mesh);
    // Faces below the area floor (the test of face_cotangents: |u x v| < area_floor * sum of
    // squared edge lengths, or a point) carry no gradient and are not stored.
    faces_.reserve(static_cast<std::size_t>(nf));
    for (Index f = 0; f < nf; ++f) {
      const auto t = face(mesh, f);
      const Vector3 p[3] = {position(mesh, t[0]), position(mesh, t[1]), position(mesh, t[2])};
      Vector3 E[3];
      for (int k = 0; k < 3; ++k) E[k] = p[(k + 2) % 3] - p[(k + 1) % 3];
      const Vector3 n = E[2].cross(-E[1]);  // (p1 - p0) x (p2 - p0) = 2 A N
      const double sq = E[0].squaredNorm() + E[1].squaredNorm() + E[2].squaredNorm();
      const double cross = n.norm();
      if (!(sq > 0.0) || cross < opts_.area_floor * sq) continue;
      const Vector3 n_over_2a = n / n.squaredNorm();
      FaceData& d = faces_.emplace_back();
      d.v = {t[0], t[1], t[2]};
      for (int k = 0; k < 3; ++k) d.G[k] = n_over_2a.cross(E[k]);
      d.area = 0.5 * cross;
    }
    // Isolated vertices are components of their own: every matrix row needs a label.
    ConnectedComponents cc = vertex_components(mesh, IsolatedVertices::own_component);
    ncomp_ = static_cast<int>(cc.count);
    label_ = std::move(cc.vertex_label);
    boundary_ = detail::heat_boundary_vertices(mesh);
    has_boundary_ = std::find(boundary_.begin(), boundary_.end(), 1) != boundary_.end();
  }

  /// The heat matrix H = A + t C and the Poisson matrix P = C (before pinning), compressed, with
  /// one pattern (every diagonal entry present), so that pinning only rewrites values.
  template <TriangleMesh M>
  void assemble_heat_and_poisson(const M& mesh, Eigen::SparseMatrix<double>& H,
                                 Eigen::SparseMatrix<double>& P) {
    const Eigen::SparseMatrix<double> C = cotan_laplacian(
        mesh, {.area_floor = opts_.area_floor, .intrinsic_delaunay = opts_.intrinsic_delaunay});
    const VertexField a = descry::vertex_areas(
        mesh, {.type = opts_.mass, .area_floor = opts_.area_floor, .min_vertex_area = kMinVertexArea});
    // C has its whole diagonal unless a vertex is in no face (or only in skipped faces); then
    // the sums with the diagonal mass matrix build the common pattern.
    std::vector<Eigen::Index> diag(static_cast<std::size_t>(nv_), -1);
    for (Index j = 0; j < nv_; ++j)
      for (Eigen::Index k = C.outerIndexPtr()[j]; k < C.outerIndexPtr()[j + 1]; ++k)
        if (C.innerIndexPtr()[k] == j) diag[static_cast<std::size_t>(j)] = k;
    if (C.isCompressed() && std::find(diag.begin(), diag.end(), Eigen::Index{-1}) == diag.end()) {
      P = C;
      H = C;
      H *= t_;
      for (Index j = 0; j < nv_; ++j) H.valuePtr()[diag[static_cast<std::size_t>(j)]] += a[j];
    } else {
      Eigen::SparseMatrix<double> A(nv_, nv_);
      A.reserve(Eigen::VectorXi::Constant(nv_, 1));
      for (Index i = 0; i < nv_; ++i) A.insert(i, i) = a[i];
      H = A + t_ * C;
      P = 0.0 * A + C;
    }
    H.makeCompressed();
    P.makeCompressed();
  }

  /// With `dirichlet`, HD = H with every boundary vertex pinned (a component entirely on the
  /// boundary has no Dirichlet interior: its u_D is 0 there); P with the lowest vertex of each
  /// component pinned (pinned_).
  void pin_systems(bool dirichlet, const Eigen::SparseMatrix<double>& H, Eigen::SparseMatrix<double>& P,
                   Eigen::SparseMatrix<double>& HD) {
    if (dirichlet) {
      HD = H;
      for (Index i = 0; i < nv_; ++i)
        if (boundary_[i]) pin(HD, i);
    }
    std::vector<char> pinned_seen(static_cast<std::size_t>(ncomp_), 0);
    pinned_.assign(static_cast<std::size_t>(nv_), 0);
    for (Index i = 0; i < nv_; ++i)
      if (!pinned_seen[label_[i]]) {
        pinned_seen[label_[i]] = 1;
        pinned_[i] = 1;
        pin(P, i);
      }
  }

  /// Factors the first `count` of {heat, Poisson, Dirichlet heat} matrices into heat_, poisson_
  /// and heat_dirichlet_: through the shared symbolic analysis when there is one (and the
  /// pattern is the analysed one), else with the ordering perm. With parallel_setup two
  /// cores' worth of work at a time. \throws the first factorisation's error, in that order.
  void factor_systems(std::size_t count, std::array<const Eigen::SparseMatrix<double>*, 3> matrices,
                      const LdltOrdering& perm, const std::shared_ptr<const SupernodalSymbolic>& symbolic) {
    const Eigen::SparseMatrix<double>& H = *matrices[0];
    const std::array<std::unique_ptr<SparseLdlt>*, 3> out{&heat_, &poisson_, &heat_dirichlet_};
    const std::array<const char*, 3> what{"heat_method (heat matrix)", "heat_method (Poisson matrix)",
                                          "heat_method (Dirichlet heat matrix)"};
    std::vector<std::exception_ptr> errors(count);
    auto same_pattern = [&](const Eigen::SparseMatrix<double>& other) {
      return other.isCompressed() && other.nonZeros() == H.nonZeros() &&
             std::equal(H.outerIndexPtr(), H.outerIndexPtr() + nv_ + 1, other.outerIndexPtr()) &&
             std::equal(H.innerIndexPtr(), H.innerIndexPtr() + H.nonZeros(), other.innerIndexPtr());
    };
    auto run = [&](std::size_t j, int threads) {
      try {
        const Eigen::SparseMatrix<double>& matrix = *matrices[j];
        if (symbolic && same_pattern(matrix))
          *out[j] = std::make_unique<SparseLdlt>(matrix, symbolic, what[j], threads);
        else
          *out[j] = std::make_unique<SparseLdlt>(matrix, perm, what[j], opts_.backend);
      } catch (...) {
        errors[j] = std::current_exception();
      }
    };
    if (opts_.parallel_setup && symbolic) {
      // The heat and Poisson factors side by side, then the Dirichlet one on both threads (its
      // elimination tree split in two; the same factor bit for bit), rather than three threads
      // on two cores.
      std::thread second(run, 1, 1);
      run(0, 1);
      second.join();
      if (count == 3 && !errors[0] && !errors[1]) run(2, 2);
    } else if (opts_.parallel_setup) {
      std::vector<std::thread> threads;
      for (std::size_t j = 1; j < count; ++j) threads.emplace_back(run, j, 1);
      run(0, 1);
      for (auto& t : threads) t.join();
    } else {
      for (std::size_t j = 0; j < count; ++j) run(j, 1);
    }
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  /// Area (m^2) given to isolated or zero-area vertices in the mass matrix: positive, so the
  /// heat matrix stays SPD, and tiny, so such a vertex stays its own (source-less) component.
  static constexpr double kMinVertexArea = 1e-12;

  /// Row and column i of the symmetric M become e_i (pattern kept).
  static void pin(Eigen::SparseMatrix<double>& M, Index i) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, i); it; ++it) {
      if (it.row() == i) {
        it.valueRef() = 1.0;
      } else {
        it.valueRef() = 0.0;
        M.coeffRef(i, it.row()) = 0.0;
      }
    }
  }

  Options opts_;
  int solve_threads_ = 1;
  Index nv_ = 0;
  double h_ = 0.0, t_ = 0.0;
  int ncomp_ = 0;
  bool has_boundary_ = false;
  std::vector<FaceData> faces_;
  std::vector<Index> label_;
  std::vector<char> boundary_, pinned_;
  std::unique_ptr<SparseLdlt> heat_, heat_dirichlet_, poisson_;
};

static_assert(GeodesicBackend<HeatMethod>);

/// One-shot heat-method distances; prefer HeatMethod for more than one query on a mesh.
/// \throws as HeatMethod's constructor and HeatMethod::distance().
template <TriangleMesh M>
VertexField heat_geodesic_distance(const M& mesh, std::span<const Index> sources,
                                   const HeatMethodOptions& opts = {}) {
  if (sources.empty()) throw InvalidArgument("heat_method: no source vertex given");
  for (Index s : sources)
    if (s < 0 || s >= num_vertices(mesh))
      throw InvalidArgument("heat_method: source vertex " + std::to_string(s) + " outside [0, " +
                            std::to_string(num_vertices(mesh)) + ")");
  return HeatMethod(mesh, opts).distance(sources);
}

}  // namespace descry
