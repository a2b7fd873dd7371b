// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/sequence/retrieval.hpp>

using namespace descry;

TEST_SUITE("sequence") {
  TEST_CASE("one ranking: NN, tiers, DCG, E-measure and interpolated PR by hand") {
    // C = 3 relevant; ranking R N R N N R (1-based ranks 1, 3, 6 relevant).
    const std::vector<std::uint8_t> rel = {1, 0, 1, 0, 0, 1};
    const QueryRetrieval q =
        score_ranking(rel, 3, {.recall_levels = {0, 0.2, 1.0 / 3, 0.5, 2.0 / 3, 0.9, 1.0}});
    CHECK(q.nn == 1);
    CHECK(q.first_tier == doctest::Approx(2.0 / 3));  // ranks 1 and 3 within top 3
    CHECK(q.second_tier == doctest::Approx(1.0));     // all three within top 6
    const double dcg = 1 + 1 / std::log2(3.0) + 1 / std::log2(6.0), ideal = 1 + 1 + 1 / std::log2(3.0);
    CHECK(q.dcg == doctest::Approx(dcg / ideal));
    // E over the top 32 (all 6 results): P = 3/6, R = 1 -> 2 / (2 + 1).
    CHECK(q.e_measure == doctest::Approx(2.0 / 3));
    // Precision at recall 1/3, 2/3, 1: 1, 2/3, 1/2; interpolated = max to the right.
    const std::vector<double> expect = {1, 1, 1, 2.0 / 3, 2.0 / 3, 0.5, 0.5};
    for (std::size_t k = 0; k < expect.size(); ++k) CHECK(q.precision[k] == doctest::Approx(expect[k]));
  }
  TEST_CASE("interpolation takes the best precision at higher recall") {
    // ranks 2, 3 relevant of C = 2: precision 1/2 at recall 1/2, 2/3 at recall 1.
    const QueryRetrieval q =
        score_ranking(std::vector<std::uint8_t>{0, 1, 1}, 2, {.recall_levels = {0, 0.5, 1}});
    CHECK(q.nn == 0);
    CHECK(q.precision[0] == doctest::Approx(2.0 / 3));
    CHECK(q.precision[1] == doctest::Approx(2.0 / 3));
    CHECK(q.precision[2] == doctest::Approx(2.0 / 3));
    CHECK(q.first_tier == doctest::Approx(0.5));
  }
  TEST_CASE("leave-one-out over a matrix: perfect clusters score 1, averages, Table 1 shape") {
    // Two classes {0,1,2} and {3,4}, dissimilarity small within a class.
    Eigen::MatrixXd D(5, 5);
    D << 0, 1, 1, 5, 5,  //
        1, 0, 1, 5, 5,   //
        1, 1, 0, 5, 5,   //
        5, 5, 5, 0, 2,   //
        5, 5, 5, 2, 0;
    const std::vector<int> labels = {7, 7, 7, 3, 3};
    const RetrievalResult r = evaluate_retrieval(D, labels);
    CHECK(r.nn == 1);
    CHECK(r.first_tier == 1);
    CHECK(r.second_tier == 1);
    CHECK(r.dcg == doctest::Approx(1));
    CHECK(r.recall.size() == 11);
    for (double p : r.precision) CHECK(p == doctest::Approx(1));
    std::vector<int> cls;
    const Eigen::MatrixXd T = class_mean_dissimilarity(D, labels, &cls);
    CHECK(cls == std::vector<int>{3, 7});
    CHECK(T(0, 0) == doctest::Approx(2));
    CHECK(T(1, 1) == doctest::Approx(1));
    CHECK(T(0, 1) == doctest::Approx(5));
    // Swap object 2 into the far cluster's distances: query 2 ranks 3, 4 first.
    D.row(2) << 1, 1, 0, 0.5, 0.5;
    D.col(2) = D.row(2).transpose();
    const RetrievalResult w = evaluate_retrieval(D, labels);
    // Query 2: ranking 3(N) 4(N) 0(R) 1(R) with ties 0,1 at 1: NN 0, first tier 0, second tier 1.
    CHECK(w.per_query[2].nn == 0);
    CHECK(w.per_query[2].first_tier == 0);
    CHECK(w.per_query[2].second_tier == 1);
    // Query 3: 2 (0.5, N) then 4 (2, R): NN 0; C = 1, first tier 0, second tier 1.
    CHECK(w.per_query[3].nn == 0);
    CHECK(w.per_query[3].second_tier == 1);
    // Mean NN over 5 queries: 0, 1 still find each other (1 < 5); 2 fails; 3, 4 fail (0.5 < 2).
    CHECK(w.nn == doctest::Approx(2.0 / 5));
  }
  TEST_CASE("singleton classes are skipped; errors") {
    Eigen::MatrixXd D = Eigen::MatrixXd::Ones(3, 3) - Eigen::MatrixXd::Identity(3, 3);
    const RetrievalResult r = evaluate_retrieval(D, std::vector<int>{0, 0, 1});
    CHECK(r.skipped_queries == 1);
    CHECK(!r.evaluated[2]);
    CHECK_THROWS_AS(evaluate_retrieval(D, std::vector<int>{0, 1, 2}), InvalidArgument);
    CHECK_THROWS_AS(evaluate_retrieval(D, std::vector<int>{0, 1}), InvalidArgument);
    CHECK_THROWS_AS(evaluate_retrieval(Eigen::MatrixXd::Ones(2, 3), std::vector<int>{0, 0}), InvalidArgument);
  }
}
