// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <numeric>
#include <random>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// Great-circle distance on the sphere of radius |p| from vertex s.
VertexField great_circle(const EigenMesh& m, Index s) {
  VertexField g(m.V.rows());
  const Vector3 p = m.V.row(s).normalized();
  const double r = m.V.row(s).norm();
  for (Index v = 0; v < m.V.rows(); ++v)
    g[v] = r * std::acos(std::clamp(p.dot(m.V.row(v).normalized()), -1.0, 1.0));
  return g;
}

// Grid sheared by x += s y (s > 0): both triangles of every cell are obtuse.
EigenMesh sheared_grid(int nx, int ny, double s) {
  EigenMesh m = test::grid(nx, ny);
  m.V.col(0) += s * m.V.col(1);
  return m;
}

}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("fast-marching triangle update reproduces planar wavefronts exactly") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1, 1), S(0.05, 0.95);
    int tested = 0;
    for (int it = 0; it < 2000 && tested < 300; ++it) {
      const Vector2 A(U(rng), U(rng)), B(U(rng), U(rng)), C(U(rng), U(rng));
      const double b = (A - C).norm(), a = (B - C).norm();
      const double cos_c = (A - C).dot(B - C) / (a * b);
      if (!(cos_c >= 0.0) || std::abs((A - C).x() * (B - C).y() - (A - C).y() * (B - C).x()) < 1e-3) continue;
      // A plane wave whose characteristic through C comes from a point Q of segment AB.
      const Vector2 Q = A + S(rng) * (B - A);
      const Vector2 n = (C - Q).normalized();
      const double ta = n.dot(A), tb = n.dot(B), tc = n.dot(C);
      if (!(tc > std::max(ta, tb))) continue;
      ++tested;
      CHECK(detail::fmm_triangle_update(ta, tb, b, a, cos_c) == doctest::Approx(tc).epsilon(1e-10));
      CHECK(detail::fmm_triangle_update(tb, ta, a, b, cos_c) == doctest::Approx(tc).epsilon(1e-10));
      // The constants computed once per triangle give the same bits, in either orientation.
      const detail::FmmTriangle k = detail::fmm_triangle(b, a, cos_c), k2 = detail::fmm_triangle(a, b, cos_c);
      CHECK(k.c2 == k2.c2);
      CHECK(detail::fmm_triangle_update(ta, tb, k) == detail::fmm_triangle_update(ta, tb, b, a, cos_c));
      CHECK(detail::fmm_triangle_update(tb, ta, k2) == detail::fmm_triangle_update(tb, ta, a, b, cos_c));
    }
    CHECK(tested == 300);
    // Inconsistent data (|tb - ta| >= |AB|) and degenerate triangles give "no update", never NaN.
    CHECK(std::isinf(detail::fmm_triangle_update(0.0, 5.0, 1.0, 1.0, 0.5)));
    CHECK(std::isinf(detail::fmm_triangle_update(0.0, 0.0, 1.0, 1.0, 1.0)));
    CHECK(std::isinf(detail::fmm_triangle_update(0.0, 0.0, 0.0, 1.0, 0.5)));
    CHECK(detail::fmm_triangle(0.0, 1.0, 0.5).c2 == 0.0);  // marked as never valid
    CHECK(detail::fmm_triangle(1.0, 1.0, 1.0).c2 == 0.0);
  }

  TEST_CASE("fast marching: a plane wave on a grid is exact, also with obtuse triangles") {
    for (double shear : {0.0, 0.7}) {
      CAPTURE(shear);
      const int n = 10;
      const auto m = sheared_grid(n, n, shear);
      const FastMarchingGeodesics fm(m);
      if (shear > 0)
        CHECK(fm.num_obtuse_corners() == 2 * n * n);  // the diagonal is the long side of both triangles
      std::vector<Index> bottom(n + 1);
      std::iota(bottom.begin(), bottom.end(), 0);
      const VertexField d = fm.distance(bottom);
      // The parallelogram's distance to its bottom side is y where the foot (x, 0) is on the side
      // (x <= 1); beyond, the front comes from the corner (1, 0) and is not planar. The virtual
      // triangles of unfolded corners reach sideways, so that corner front leaks a few cells
      // leftwards: check exactness where x <= 0.6.
      int planar = 0;
      for (Index v = 0; v < d.size(); ++v)
        if (m.V(v, 0) <= 0.6 + 1e-12) {
          ++planar;
          CHECK(d[v] == doctest::Approx(m.V(v, 1)).epsilon(1e-12));
        } else {
          CHECK(d[v] >= std::hypot(std::max(0.0, m.V(v, 0) - 1.0), m.V(v, 1)) - 1e-12);
        }
      CHECK(planar > n * n / 3);
    }
  }

  TEST_CASE("fast marching on the unit sphere converges to the great-circle distance") {
    // Max error over all vertices from one source vertex; h halves per subdivision level. The
    // observed order is pre-asymptotic here (about 0.6 at levels 4-5, 0.7 at 5-6, tending to the
    // first order of the scheme), while Dijkstra's error stays near 0.12 (metrication).
    std::vector<double> err_fm, err_dj;
    for (int s = 2; s <= 5; ++s) {
      const auto m = test::icosphere(s);
      const VertexField g = great_circle(m, 0);
      const std::array<Index, 1> src{0};
      err_fm.push_back((FastMarchingGeodesics(m).distance(src) - g).cwiseAbs().maxCoeff());
      err_dj.push_back((DijkstraGeodesics(m).distance(src) - g).cwiseAbs().mean());
    }
    for (std::size_t i = 1; i < err_fm.size(); ++i) CHECK(err_fm[i] < 0.8 * err_fm[i - 1]);
    const double order = std::log2(err_fm[2] / err_fm[3]);
    MESSAGE("FMM max error on icospheres 2..5: ", err_fm[0], " ", err_fm[1], " ", err_fm[2], " ", err_fm[3],
            ", observed order ", order, "; Dijkstra mean error ", err_dj[0], " .. ", err_dj[3]);
    CHECK(order > 0.55);
    CHECK(err_fm[3] < 0.025);
    CHECK(err_dj[3] > 0.9 * err_dj[0]);  // metrication does not go away
    CHECK(err_fm[3] < 0.2 * err_dj[3]);
  }

  TEST_CASE("fast marching on a plane: point source converges to Euclidean, beats Dijkstra") {
    std::vector<double> err;
    double err_dj = 0;
    for (int n : {8, 16, 32}) {
      const auto m = test::grid(n, n);
      const Index src = (n / 2) * (n + 1) + n / 2;
      VertexField e(m.V.rows());
      for (Index v = 0; v < e.size(); ++v) e[v] = (m.V.row(v) - m.V.row(src)).norm();
      const std::array<Index, 1> s{src};
      err.push_back((FastMarchingGeodesics(m).distance(s) - e).cwiseAbs().maxCoeff());
      err_dj = (DijkstraGeodesics(m).distance(s) - e).cwiseAbs().maxCoeff();
      // FMM is an upper bound-like approximation here: never below Euclidean by more than rounding.
      CHECK((FastMarchingGeodesics(m).distance(s) - e).minCoeff() > -1e-12);
    }
    CHECK(err[1] < err[0]);
    CHECK(err[2] < err[1]);
    CHECK(err[2] < 0.25 * err_dj);
  }

  TEST_CASE("fast marching: unfolding obtuse triangles improves accuracy") {
    const int n = 16;
    const auto m = sheared_grid(n, n, 0.8);
    const Index src = (n / 2) * (n + 1) + n / 2;
    VertexField e(m.V.rows());
    for (Index v = 0; v < e.size(); ++v) e[v] = (m.V.row(v) - m.V.row(src)).norm();
    const std::array<Index, 1> s{src};
    const FastMarchingGeodesics with(m);
    FastMarchingOptions off;
    off.max_unfold_steps = 0;
    const FastMarchingGeodesics without(m, off);
    CHECK(with.num_unfolded_corners() > 0);
    CHECK(without.num_unfolded_corners() == 0);
    const double ew = (with.distance(s) - e).cwiseAbs().mean(),
                 eo = (without.distance(s) - e).cwiseAbs().mean();
    MESSAGE("sheared grid mean error: unfolded ", ew, ", edges only ", eo);
    CHECK(ew < 0.5 * eo);
    CHECK((with.distance(s) - e).minCoeff() > -1e-9);  // unfolded paths are real surface paths
  }

  TEST_CASE("fast marching: radius stop, disconnected mesh, invariances, bad input") {
    const auto m = test::torus(24, 12);
    const FastMarchingGeodesics fm(m);
    const std::array<Index, 1> src{3};
    const VertexField full = fm.distance(src);
    const VertexField cut = fm.distance(src, 0.8);
    for (Index v = 0; v < full.size(); ++v) {
      if (full[v] <= 0.8)
        CHECK(cut[v] == full[v]);
      else
        CHECK(std::isinf(cut[v]));
    }
    CHECK(full[3] == 0.0);
    CHECK(full.minCoeff() == 0.0);

    // rigid motion
    EigenMesh moved = m;
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.7, Vector3::UnitX()) * Eigen::AngleAxisd(-0.4, Vector3::UnitZ()))
            .toRotationMatrix();
    moved.V = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
    CHECK((FastMarchingGeodesics(moved).distance(src) - full).cwiseAbs().maxCoeff() < 1e-10);

    // vertex re-ordering
    const Index nv = static_cast<Index>(m.V.rows());
    std::vector<Index> perm(static_cast<std::size_t>(nv)), inv(perm.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
    for (Index i = 0; i < nv; ++i) inv[perm[i]] = i;
    EigenMesh sh = m;
    for (Index i = 0; i < nv; ++i) sh.V.row(i) = m.V.row(perm[i]);
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) sh.F(f, k) = inv[m.F(f, k)];
    const VertexField d1 = FastMarchingGeodesics(sh).distance(std::array<Index, 1>{inv[3]});
    for (Index i = 0; i < nv; ++i) CHECK(d1[i] == doctest::Approx(full[perm[i]]).epsilon(1e-12));

    // disconnected: two tori apart
    const EigenMesh two = test::disjoint_union(m, m, {5, 0, 0});
    const VertexField dd = FastMarchingGeodesics(two).distance(src);
    CHECK(dd.head(nv).allFinite());
    CHECK(dd.tail(nv).array().isInf().all());

    CHECK_THROWS_AS(fm.distance(std::span<const Index>{}), InvalidArgument);
    CHECK_THROWS_AS(fm.distance(std::array<Index, 1>{nv}), InvalidArgument);
    CHECK_THROWS_AS(fm.distance(src, -0.5), InvalidArgument);
    FastMarchingOptions bad;
    bad.max_unfold_steps = -1;
    CHECK_THROWS_AS(FastMarchingGeodesics(m, bad), InvalidArgument);
    CHECK(fast_marching_distance(m, src) == full);
  }

  TEST_CASE("fast marching: multi-source is close to the minimum of single sources; near-symmetric") {
    const auto m = test::icosphere(3);
    const FastMarchingGeodesics fm(m);
    const std::array<Index, 2> src{0, 400};
    const VertexField both = fm.distance(src);
    const VertexField mn =
        fm.distance(std::array<Index, 1>{0}).cwiseMin(fm.distance(std::array<Index, 1>{400}));
    // Not bitwise (fronts from two sources interact in triangles where they meet), but close.
    CHECK((both - mn).cwiseAbs().maxCoeff() < 0.02);
    CHECK((both.array() <= mn.array() + 1e-12).all());
    const double dij = fm.distance(std::array<Index, 1>{7})[300],
                 dji = fm.distance(std::array<Index, 1>{300})[7];
    CHECK(dij == doctest::Approx(dji).epsilon(0.02));
  }
}
