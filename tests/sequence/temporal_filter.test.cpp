// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/sequence/temporal_filter.hpp>
#include <random>

using namespace descry;

namespace {
// eq. 11 summed term by term, truncated window renormalised by its count / weight.
Eigen::MatrixXd direct_filter(const Eigen::MatrixXd& S, const std::vector<double>& w) {
  const int K = static_cast<int>(w.size() / 2);
  Eigen::MatrixXd out(S.rows(), S.cols());
  for (int i = 0; i < S.rows(); ++i)
    for (int j = 0; j < S.cols(); ++j) {
      double s = 0, ws = 0;
      for (int k = -K; k <= K; ++k) {
        if (i + k < 0 || j + k < 0 || i + k >= S.rows() || j + k >= S.cols()) continue;
        s += w[static_cast<std::size_t>(k + K)] * S(i + k, j + k);
        ws += w[static_cast<std::size_t>(k + K)];
      }
      out(i, j) = s / ws;
    }
  return out;
}
Eigen::MatrixXd random_matrix(int r, int c, std::mt19937& g) {
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = u(g);
  return M;
}
}  // namespace

TEST_SUITE("sequence") {
  TEST_CASE("box filter equals the direct eq. 11 for every N_t 0..9, square and non-square") {
    std::mt19937 g(7);
    const std::vector<std::pair<int, int>> sizes = {{1, 1},   {1, 7},  {7, 1},  {5, 5},
                                                    {12, 30}, {31, 9}, {25, 25}};
    for (const auto& size : sizes) {
      const int r = size.first, c = size.second;  // CAPTURE of a structured binding needs Clang >= 16
      const Eigen::MatrixXd S = random_matrix(r, c, g);
      for (int nt = 0; nt <= 9; ++nt) {
        CAPTURE(r);
        CAPTURE(c);
        CAPTURE(nt);
        const Eigen::MatrixXd fast = BoxFilter{nt}.apply(S);
        const Eigen::MatrixXd ref =
            direct_filter(S, std::vector<double>(static_cast<std::size_t>(2 * nt + 1), 1.0));
        CHECK((fast - ref).cwiseAbs().maxCoeff() < 1e-13);
        // The user-filter path with uniform weights is the same filter.
        const Eigen::MatrixXd weighted =
            WeightedFilter{std::vector<double>(static_cast<std::size_t>(2 * nt + 1), 1.0)}.apply(S);
        CHECK((weighted - ref).cwiseAbs().maxCoeff() < 1e-13);
      }
    }
  }
  TEST_CASE("box filter: interior is the plain eq. 11 mean; borders renormalised; constants preserved") {
    Eigen::MatrixXd S(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) S(i, j) = 10 * i + j;
    const Eigen::MatrixXd F = BoxFilter{1}.apply(S);
    CHECK(F(2, 3) == doctest::Approx((S(1, 2) + S(2, 3) + S(3, 4)) / 3));
    CHECK(F(0, 0) == doctest::Approx((S(0, 0) + S(1, 1)) / 2));  // truncated window, 2 terms
    CHECK(F(5, 0) == doctest::Approx(S(5, 0)));                  // anti-corner: its diagonal has one entry
    const Eigen::MatrixXd C = Eigen::MatrixXd::Constant(4, 9, 2.5);
    CHECK((BoxFilter{5}.apply(C).array() - 2.5).abs().maxCoeff() < 1e-14);
    CHECK((GaussianFilter{2.0}.apply(C).array() - 2.5).abs().maxCoeff() < 1e-14);
  }
  TEST_CASE("Gaussian filter matches the direct weighted sum") {
    std::mt19937 g(3);
    const Eigen::MatrixXd S = random_matrix(17, 11, g);
    const GaussianFilter gf{1.5};
    const auto w = gf.weights();
    CHECK(w.size() == 11);  // K = ceil(4.5) = 5
    CHECK(w[5] == doctest::Approx(1.0));
    CHECK(w[4] == doctest::Approx(std::exp(-1.0 / (2 * 2.25))));
    CHECK((gf.apply(S) - direct_filter(S, w)).cwiseAbs().maxCoeff() < 1e-13);
  }
  TEST_CASE("filters reject bad parameters and non-finite input") {
    Eigen::MatrixXd S = Eigen::MatrixXd::Ones(3, 3);
    CHECK_THROWS_AS(BoxFilter{-1}.apply(S), InvalidArgument);
    CHECK_THROWS_AS((WeightedFilter{{1.0, 1.0}}.apply(S)), InvalidArgument);
    CHECK_THROWS_AS((WeightedFilter{{1.0, 0.0, 1.0}}.apply(S)), InvalidArgument);
    CHECK_THROWS_AS((WeightedFilter{{-1.0, 1.0, 1.0}}.apply(S)), InvalidArgument);
    CHECK_THROWS_AS(GaussianFilter{0.0}.apply(S), InvalidArgument);
    S(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(BoxFilter{2}.apply(S), InvalidArgument);
    CHECK(BoxFilter{3}.apply(Eigen::MatrixXd(0, 4)).size() == 0);
  }
  TEST_CASE("Gaussian filter: a huge sigma is capped at the matrix (same result), NaN and a huge K refused") {
    std::mt19937 g(5);
    const Eigen::MatrixXd S = random_matrix(7, 9, g);
    // sigma 1e9 used to overflow int in K = ceil(3 sigma); weights past the longest diagonal are unused.
    const Eigen::MatrixXd F = GaussianFilter{1e9}.apply(S);
    const Eigen::MatrixXd R = WeightedFilter{std::vector<double>(2 * 8 + 1, 1.0)}.apply(S);  // all weights ~1
    CHECK((F - R).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(GaussianFilter{3.0}.apply(S) == direct_filter(S, GaussianFilter{3.0}.weights()));
    CHECK_THROWS_AS(GaussianFilter{1e9}.weights(), ResourceError);
    CHECK_THROWS_AS(GaussianFilter{std::numeric_limits<double>::quiet_NaN()}.apply(S), InvalidArgument);
    CHECK_THROWS_AS(GaussianFilter{std::numeric_limits<double>::infinity()}.apply(S), InvalidArgument);
    CHECK(GaussianFilter{1e9}.apply(Eigen::MatrixXd(0, 0)).size() == 0);
  }
}
