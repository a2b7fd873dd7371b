// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/geodesic/heat_method.hpp>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// Mean and max absolute error of heat distances from vertex `src` against great circles.
std::pair<double, double> sphere_errors(int level, Index src, HeatMethodOptions opts = {}) {
  const auto m = test::icosphere(level);
  HeatMethod hm(m, opts);
  const std::vector<Index> s{src};
  const VertexField d = hm.distance(s);
  const Vector3 p0 = m.V.row(src).transpose();
  double sum = 0.0, mx = 0.0;
  for (Index i = 0; i < num_vertices(m); ++i) {
    const double exact = std::acos(std::clamp(p0.dot(m.V.row(i).transpose()), -1.0, 1.0));
    const double e = std::abs(d[i] - exact);
    sum += e;
    mx = std::max(mx, e);
  }
  return {sum / num_vertices(m), mx};
}

// Mean absolute error on the unit square from its centre vertex against Euclidean distance.
double plane_error(int n, HeatBoundary b) {
  const auto m = test::grid(n, n);
  HeatMethod hm(m, {.boundary = b});
  const Index c = (n / 2) * (n + 1) + n / 2;
  const std::vector<Index> s{c};
  const VertexField d = hm.distance(s);
  double sum = 0.0;
  for (Index i = 0; i < num_vertices(m); ++i) sum += std::abs(d[i] - (m.V.row(i) - m.V.row(c)).norm());
  return sum / num_vertices(m);
}

}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("HeatMethod models GeodesicBackend") {
    static_assert(GeodesicBackend<HeatMethod>);
    const auto m = test::icosphere(2);
    HeatMethod hm(m);
    CHECK(hm.num_vertices() == num_vertices(m));
    CHECK(hm.num_components() == 1);
    CHECK_FALSE(hm.has_boundary());
    CHECK(hm.time_step() == doctest::Approx(hm.mean_edge_length() * hm.mean_edge_length()));
  }

  TEST_CASE("unit sphere: heat distance approaches the great-circle distance under refinement") {
    const auto [mean2, max2] = sphere_errors(2, 0);
    const auto [mean3, max3] = sphere_errors(3, 0);
    const auto [mean4, max4] = sphere_errors(4, 0);
    MESSAGE("sphere mean/max error, icosphere 2/3/4: " << mean2 << "/" << max2 << " " << mean3 << "/" << max3
                                                       << " " << mean4 << "/" << max4);
    CHECK(mean3 < mean2);
    CHECK(mean4 < mean3);
    CHECK(max4 < max2);
    CHECK(mean4 < 0.02);  // on a diameter of pi
    CHECK(max4 < 0.06);
  }

  TEST_CASE("plane: heat distance approaches Euclidean distance; boundary modes") {
    const double e16 = plane_error(16, HeatBoundary::average), e32 = plane_error(32, HeatBoundary::average);
    const double n32 = plane_error(32, HeatBoundary::neumann), d32 = plane_error(32, HeatBoundary::dirichlet);
    MESSAGE("plane mean error: avg 16/32 " << e16 << " " << e32 << ", neumann " << n32 << ", dirichlet "
                                           << d32);
    CHECK(e32 < e16);
    CHECK(e32 < 0.02);
    CHECK(e32 <= n32);  // the average beats the pure Neumann solution (the paper's observation)
    CHECK(d32 < 0.1);
    // A source on the boundary (a corner): falls back to Neumann, still accurate.
    const auto m = test::grid(32, 32);
    HeatMethod hm(m);
    CHECK(hm.has_boundary());
    const std::vector<Index> s{0};
    const VertexField d = hm.distance(s);
    double err = 0.0;
    for (Index i = 0; i < num_vertices(m); ++i) err += std::abs(d[i] - m.V.row(i).norm());
    CHECK(err / num_vertices(m) < 0.03);
  }

  TEST_CASE("both sparse Cholesky backends give the same distances, also solved from several threads") {
    std::vector<LdltBackend> backends{LdltBackend::eigen};
    if (cholmod_available) backends.push_back(LdltBackend::cholmod);
    for (const EigenMesh& m : {test::grid(24, 24), test::torus(32, 12)}) {  // with boundary: 3 factors
      std::vector<VertexField> ref;
      for (LdltBackend b : backends) {
        const HeatMethod hm(m, {.backend = b});
        const std::vector<Index> s{3, 100};
        ref.push_back(hm.distance(s));
        std::vector<VertexField> out(4);
        std::vector<std::thread> th;
        for (int k = 0; k < 4; ++k) th.emplace_back([&, k] { out[k] = hm.distance(s); });
        for (auto& t : th) t.join();
        for (int k = 0; k < 4; ++k) CHECK((out[k] - ref.back()).cwiseAbs().maxCoeff() == 0.0);
      }
      for (std::size_t b = 1; b < ref.size(); ++b)
        CHECK((ref[b] - ref[0]).cwiseAbs().maxCoeff() < 1e-9 * ref[0].maxCoeff());
      // Sequential set-up is the same factorisation.
      const HeatMethod seq(m, {.parallel_setup = false, .backend = backends.back()});
      const std::vector<Index> s{3, 100};
      CHECK((seq.distance(s) - ref.back()).cwiseAbs().maxCoeff() < 1e-12 * ref.back().maxCoeff());
    }
  }

  TEST_CASE("symmetry d(i, j) ~ d(j, i) and multi-source = min of single sources") {
    const auto m = test::icosphere(3);
    HeatMethod hm(m);
    const Index pick[4] = {0, 100, 321, 600};
    std::vector<VertexField> d;
    for (Index p : pick) {
      const std::vector<Index> s{p};
      d.push_back(hm.distance(s));
    }
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        CHECK(std::abs(d[a][pick[b]] - d[b][pick[a]]) < 0.02 * d[a][pick[b]] + 1e-3);
    const std::vector<Index> two{pick[0], pick[2]};
    const VertexField dm = hm.distance(two);
    double worst = 0.0, mean = 0.0;
    for (Index i = 0; i < num_vertices(m); ++i) {
      const double e = std::abs(dm[i] - std::min(d[0][i], d[2][i]));
      worst = std::max(worst, e);
      mean += e / num_vertices(m);
    }
    MESSAGE("multi-source vs min of single: max diff " << worst << ", mean " << mean);
    // The Poisson step smooths the ridge where the two fronts meet (largest error there; it
    // halves from icosphere 3 to 4); elsewhere the two agree closely.
    CHECK(mean < 0.05);
    CHECK(worst < 0.2);
    CHECK(dm[pick[0]] == 0.0);
    CHECK(dm[pick[2]] == 0.0);
  }

  TEST_CASE("no NaN far from the source, even when the heat underflows") {
    // t_coef = 1e-12: u shrinks by ~1e-12 per ring of vertices and is exactly 0 (underflow) on
    // about 40% of the vertices of icosphere 4; those faces get X = 0 instead of NaN.
    const auto m = test::icosphere(4);
    for (double tc : {1.0, 1e-12}) {
      HeatMethod hm(m, {.t_coef = tc});
      const std::vector<Index> s{5};
      const VertexField d = hm.distance(s);
      CHECK(d.allFinite());
      CHECK(d.minCoeff() >= 0.0);
      CHECK(d.maxCoeff() < 4.0);
      CHECK(d.maxCoeff() > 1.0);
    }
  }

  TEST_CASE("disconnected mesh: the component without a source is +infinity") {
    auto b = test::icosphere(2);
    b.V.col(0).array() += 5.0;
    const auto m = test::disjoint_union(test::icosphere(2), b);
    HeatMethod hm(m);
    CHECK(hm.num_components() == 2);
    const std::vector<Index> s{3};
    const VertexField d = hm.distance(s);
    for (Index i = 0; i < 162; ++i) CHECK(std::isfinite(d[i]));
    for (Index i = 162; i < 324; ++i) CHECK(std::isinf(d[i]));
    // One source per component: both finite, each shifted to 0 at its own source.
    const std::vector<Index> s2{3, 170};
    const VertexField d2 = hm.distance(s2);
    CHECK(d2.allFinite());
    CHECK(d2[170] == 0.0);
    for (Index i = 0; i < 162; ++i) CHECK(d2[i] == doctest::Approx(d[i]).epsilon(1e-9));
  }

  TEST_CASE("radius: beyond it +infinity, within it unchanged") {
    const auto m = test::icosphere(3);
    HeatMethod hm(m);
    const std::vector<Index> s{0};
    const VertexField d = hm.distance(s), dr = hm.distance(s, 1.0);
    for (Index i = 0; i < num_vertices(m); ++i) {
      if (d[i] <= 1.0)
        CHECK(dr[i] == d[i]);
      else
        CHECK(std::isinf(dr[i]));
    }
  }

  TEST_CASE("invariance under rigid motion and vertex re-ordering; thread-safe queries") {
    const auto m = test::torus(32, 12);
    const Index n = num_vertices(m);
    std::vector<Index> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), Index{0});
    std::mt19937 rng(5);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Index> inv(perm.size());
    for (Index i = 0; i < n; ++i) inv[perm[i]] = i;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 2).normalized()).toRotationMatrix();
    EigenMesh q;
    q.V.resize(n, 3);
    for (Index i = 0; i < n; ++i)
      q.V.row(i) = (R * m.V.row(perm[i]).transpose()).transpose() + Eigen::RowVector3d(1, 2, 3);
    q.F = m.F;
    for (Index f = 0; f < q.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) q.F(f, k) = inv[m.F(f, k)];
    HeatMethod a(m), b(q);
    const std::vector<Index> sa{7}, sb{inv[7]};
    const VertexField da = a.distance(sa), db = b.distance(sb);
    for (Index i = 0; i < n; ++i) CHECK(db[i] == doctest::Approx(da[perm[i]]).epsilon(1e-7));

    std::vector<VertexField> out(4);
    std::vector<std::thread> th;
    for (int k = 0; k < 4; ++k)
      th.emplace_back([&, k] {
        const std::vector<Index> s{static_cast<Index>(10 * k)};
        out[k] = a.distance(s);
      });
    for (auto& t : th) t.join();
    for (int k = 0; k < 4; ++k) {
      const std::vector<Index> s{static_cast<Index>(10 * k)};
      CHECK((out[k] - a.distance(s)).cwiseAbs().maxCoeff() == 0.0);
    }
  }

  TEST_CASE("intrinsic Delaunay option and degenerate faces stay finite") {
    auto m = test::grid(12, 12);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-0.015, 0.015);
    for (int j = 1; j < 12; ++j)
      for (int i = 1; i < 12; ++i) {
        m.V(j * 13 + i, 0) += u(rng);
        m.V(j * 13 + i, 1) += u(rng);
      }
    m.V(13 * 6 + 6, 0) = m.V(13 * 6 + 5, 0);  // collapse one edge: zero-area faces
    m.V(13 * 6 + 6, 1) = m.V(13 * 6 + 5, 1);
    const std::vector<Index> s{0};
    for (bool idt : {false, true}) {
      const VertexField d = heat_geodesic_distance(m, s, {.intrinsic_delaunay = idt});
      CHECK(d.allFinite());
      double err = 0.0;
      for (Index i = 0; i < num_vertices(m); ++i) err += std::abs(d[i] - m.V.row(i).norm());
      CHECK(err / num_vertices(m) < 0.05);
    }
  }

  TEST_CASE("bad sources and options throw InvalidArgument") {
    const auto m = test::icosphere(1);
    HeatMethod hm(m);
    const std::vector<Index> none, neg{-1}, big{num_vertices(m)};
    CHECK_THROWS_AS(hm.distance(none), InvalidArgument);
    CHECK_THROWS_AS(hm.distance(neg), InvalidArgument);
    CHECK_THROWS_AS(hm.distance(big), InvalidArgument);
    const std::vector<Index> ok{0};
    CHECK_THROWS_AS(hm.distance(ok, -1.0), InvalidArgument);
    CHECK_THROWS_AS(heat_geodesic_distance(m, big), InvalidArgument);
    CHECK_THROWS_AS(HeatMethod(m, {.t_coef = 0.0}), InvalidArgument);
    EigenMesh empty;
    CHECK_THROWS_AS(HeatMethod{empty}, InvalidMeshError);
  }
}

TEST_CASE("heat method: boundary vertices are exactly the endpoints of one-face edges") {
  const auto g = descry::test::grid(5, 3);
  const auto b = descry::detail::heat_boundary_vertices(g);
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 5; ++i) CHECK(b[j * 6 + i] == ((i == 0 || i == 5 || j == 0 || j == 3) ? 1 : 0));
  const auto s = descry::detail::heat_boundary_vertices(descry::test::icosphere(2));
  CHECK(std::count(s.begin(), s.end(), 1) == 0);
  // One face removed from a closed mesh: exactly its three corners become boundary.
  auto m = descry::test::icosphere(1);
  const descry::Index f0 = m.F(0, 0), f1 = m.F(0, 1), f2 = m.F(0, 2);
  m.F.row(0) = m.F.row(m.F.rows() - 1);
  m.F.conservativeResize(m.F.rows() - 1, 3);
  const auto h = descry::detail::heat_boundary_vertices(m);
  CHECK(std::count(h.begin(), h.end(), 1) == 3);
  CHECK((h[f0] == 1 && h[f1] == 1 && h[f2] == 1));
}
