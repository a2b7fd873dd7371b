// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/sequence/similarity_matrix.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include "support/descriptors.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("similarity matrices: values, symmetry, threads agree, errors name the pair") {
    const std::vector<double> p = {0, 1, 3, 7, 2}, q = {1, 5};
    const CentroidHeight d;
    const Eigen::MatrixXd S = self_similarity_matrix(d, std::span<const double>(p), {.threads = 3});
    CHECK(S.rows() == 5);
    CHECK((S - S.transpose()).cwiseAbs().maxCoeff() == 0);
    CHECK(S(1, 3) == 6);
    CHECK(S.diagonal().sum() == 0);
    const Eigen::MatrixXd C =
        similarity_matrix(d, std::span<const double>(p), std::span<const double>(q), {.threads = 1});
    CHECK(C.rows() == 5);
    CHECK(C.cols() == 2);
    CHECK(C(3, 1) == 2);
    // Same as the full (non-symmetric) evaluation of P against itself.
    const Eigen::MatrixXd F = similarity_matrix(d, std::span<const double>(p), std::span<const double>(p));
    CHECK(F == S);
    // Progress reaches (rows, rows).
    std::size_t last = 0;
    self_similarity_matrix(d, std::span<const double>(p),
                           {.threads = 2, .progress = [&](std::size_t k, std::size_t n) {
                              CHECK(n == 5);
                              last = std::max(last, k);
                            }});
    CHECK(last == 5);
    auto bad = [](Eigen::Index i, Eigen::Index j) { return i == 2 && j == 3 ? -1.0 : 0.0; };
    CHECK_THROWS_WITH_AS(pairwise_matrix(4, 4, bad, false), doctest::Contains("(2, 3)"), NumericalError);
  }
}
