// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <descry/srg/hungarian.hpp>
#include <numeric>
#include <random>

using namespace descry;

namespace {
// Minimum over all injective maps rows -> columns (n <= m) or columns -> rows, by brute force.
double brute_force(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd a = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) s += a(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}
}  // namespace

TEST_SUITE("srg") {
  TEST_CASE("assignment of the documented 2x3 example") {
    Eigen::MatrixXd C(2, 3);
    C << 4, 1, 3, 2, 0, 5;
    const auto a = solve_assignment(C);
    CHECK(a.cost == doctest::Approx(3.0));
    CHECK(a.row_to_col == std::vector<Index>{1, 0});
    CHECK(a.col_to_row == std::vector<Index>{1, 0, -1});
  }
  TEST_CASE("assignment equals brute force on random matrices") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-2.0, 5.0);
    for (int trial = 0; trial < 300; ++trial) {
      const int n = 1 + trial % 6, m = 1 + (trial / 6) % 6;
      Eigen::MatrixXd C(n, m);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) C(i, j) = trial % 3 == 0 ? std::floor(U(rng)) : U(rng);  // ties too
      const auto a = solve_assignment(C);
      CHECK(a.cost == doctest::Approx(brute_force(C)).epsilon(1e-12));
      // A valid injective assignment whose cost is what it claims.
      double s = 0;
      int assigned = 0;
      std::vector<int> seen(static_cast<std::size_t>(m), 0);
      for (int i = 0; i < n; ++i) {
        const Index j = a.row_to_col[static_cast<std::size_t>(i)];
        if (j < 0) continue;
        ++assigned;
        CHECK(++seen[static_cast<std::size_t>(j)] == 1);
        CHECK(a.col_to_row[static_cast<std::size_t>(j)] == i);
        s += C(i, j);
      }
      CHECK(assigned == std::min(n, m));
      CHECK(s == doctest::Approx(a.cost));
      // Transposing the problem gives the same optimum.
      CHECK(solve_assignment(C.transpose()).cost == doctest::Approx(a.cost));
    }
  }
  TEST_CASE("assignment edge cases") {
    CHECK(solve_assignment(Eigen::MatrixXd(0, 3)).cost == 0.0);
    CHECK(solve_assignment(Eigen::MatrixXd(3, 0)).row_to_col == std::vector<Index>{-1, -1, -1});
    Eigen::MatrixXd C = Eigen::MatrixXd::Ones(2, 2);
    C(1, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(solve_assignment(C), InvalidArgument);
    C(1, 0) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(solve_assignment(C), InvalidArgument);
  }
}
