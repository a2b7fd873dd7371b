// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/sequence/roc.hpp>
#include <random>

using namespace descry;

TEST_SUITE("sequence") {
  TEST_CASE("eq. 13-14 and the eq. 12 counts on a hand-made 3x3 case") {
    Eigen::MatrixXd S1(3, 3), S2(2, 2);
    S1 << 0, 2, 4, 2, 0, 6, 4, 6, 0;
    S2 << 0, 8, 8, 0;
    const std::vector<Eigen::MatrixXd> db = {S1, S2};
    const double smax = database_max_dissimilarity(db);
    CHECK(smax == 8);
    const Eigen::MatrixXd N = normalise_dissimilarity(S1, smax);
    CHECK(N(0, 1) == 0.25);
    CHECK(N(1, 2) == 0.75);
    GroundTruthMatrix gt(3, 3);
    gt << 1, 1, 0, 1, 1, 0, 0, 0, 1;
    const GroundTruthMatrix c = classify_similar(N, 0.5);  // s' < 0.5: 0, 0.25 -> similar; 0.5, 0.75 not
    CHECK(c(0, 2) == 0);                                   // s' = 0.5 is not < 0.5
    CHECK(c(0, 1) == 1);
    // All 9 pairs: similar pred = {diag x3, (0,1),(1,0)}; GT similar = {diag, (0,1),(1,0)}: perfect.
    auto k = count_confusion(N, gt, 0.5);
    CHECK(k.ts == 5);
    CHECK(k.fs == 0);
    CHECK(k.td == 4);
    CHECK(k.fd == 0);
    // tau = 0.6 adds (0,2),(2,0) (0.5 < 0.6) which are GT dissimilar.
    k = count_confusion(N, gt, 0.6);
    CHECK(k.fs == 2);
    CHECK(k.td == 2);
    CHECK(k.fpr() == doctest::Approx(0.5));
    CHECK(k.tpr() == 1.0);
    // Upper triangle without the diagonal: pairs (0,1) sim, (0,2), (1,2) dissim.
    k = count_confusion(N, gt, 0.3, {.upper_triangle = true, .exclude_band = 0});
    CHECK(k.ts + k.fs + k.td + k.fd == 3);
    CHECK(k.ts == 1);
    CHECK(k.td == 2);
    CHECK(normalise_dissimilarity(Eigen::MatrixXd::Zero(2, 2), 0).sum() == 0);
  }
  TEST_CASE("ROC curve points and AUC on a hand-made case, and agreement with counting") {
    // scores: lower = more similar. labels 1 = GT similar.
    const std::vector<double> s = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
    const std::vector<std::uint8_t> l = {1, 0, 1, 1, 0, 0};
    const RocCurve c = roc_curve(s, l);
    REQUIRE(c.fpr.size() == 7);
    CHECK(c.positives == 3);
    CHECK(c.negatives == 3);
    const std::vector<double> tpr = {0, 1. / 3, 1. / 3, 2. / 3, 1, 1, 1},
                              fpr = {0, 0, 1. / 3, 1. / 3, 1. / 3, 2. / 3, 1};
    for (std::size_t k = 0; k < 7; ++k) {
      CHECK(c.tpr[k] == doctest::Approx(tpr[k]));
      CHECK(c.fpr[k] == doctest::Approx(fpr[k]));
    }
    // Pairs (pos, neg) correctly ordered: pos 0.1 beats 3 negs, 0.3 beats 2, 0.4 beats 2 -> 7/9.
    CHECK(c.auc == doctest::Approx(7.0 / 9));
    // Each point equals eq. 12 counted at a threshold just above its score.
    Eigen::MatrixXd S(1, 6);
    GroundTruthMatrix G(1, 6);
    for (int k = 0; k < 6; ++k) {
      S(0, k) = s[static_cast<std::size_t>(k)];
      G(0, k) = l[static_cast<std::size_t>(k)];
    }
    for (std::size_t k = 1; k < 7; ++k) {
      const auto cc = count_confusion(S, G, c.threshold[k] + 1e-9);
      CHECK(cc.tpr() == doctest::Approx(c.tpr[k]));
      CHECK(cc.fpr() == doctest::Approx(c.fpr[k]));
    }
    CHECK(c.tpr_at_fpr(0.0) == doctest::Approx(1. / 3));
    CHECK(c.tpr_at_fpr(1. / 6) == doctest::Approx(1. / 3));
    CHECK(c.tpr_at_fpr(0.5) == doctest::Approx(1.0));
    const RocCurve r = c.resampled(4);
    CHECK(r.fpr.size() == 4);
    CHECK(r.tpr.back() == 1.0);
  }
  TEST_CASE("AUC: perfect classifier 1, inverted 0, all ties 0.5, random about 0.5") {
    std::vector<double> s;
    std::vector<std::uint8_t> l;
    for (int k = 0; k < 100; ++k) {
      s.push_back(k);
      l.push_back(k < 30 ? 1 : 0);
    }
    CHECK(roc_curve(s, l).auc == doctest::Approx(1.0));
    for (auto& v : s) v = -v;
    CHECK(roc_curve(s, l).auc == doctest::Approx(0.0));
    for (auto& v : s) v = 3.0;
    const RocCurve tie = roc_curve(s, l);
    CHECK(tie.auc == doctest::Approx(0.5));
    CHECK(tie.fpr.size() == 2);  // one diagonal step
    std::mt19937 g(11);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> rs;
    std::vector<std::uint8_t> rl;
    for (int k = 0; k < 20000; ++k) {
      rs.push_back(u(g));
      rl.push_back(u(g) < 0.2 ? 1 : 0);
    }
    CHECK(std::abs(roc_curve(rs, rl).auc - 0.5) < 0.02);
    CHECK_THROWS_AS(roc_curve(std::vector<double>{1, 2}, std::vector<std::uint8_t>{0, 0}), InvalidArgument);
  }
  TEST_CASE("accumulator pools matrices, normalises by the database maximum, honours the pair selection") {
    Eigen::MatrixXd A(3, 3), B(3, 3);
    A << 0, 1, 9, 1, 0, 2, 9, 2, 0;
    B << 0, 3, 4, 3, 0, 5, 4, 5, 0;
    GroundTruthMatrix g(3, 3);
    g << 1, 1, 0, 1, 1, 1, 0, 1, 1;
    RocAccumulator acc;
    const PairSelection sel{.upper_triangle = true, .exclude_band = 0};
    acc.add(A, g, sel);
    acc.add(B, g, sel);
    CHECK(acc.pairs() == 6);
    CHECK(acc.positives() == 4);  // 1, 2, 3, 5 similar; 9, 4 not
    CHECK(RocAccumulator{}.positives() == 0);
    CHECK(acc.s_max() == 9);
    const RocCurve c = acc.curve();
    // Positives (1,2,3,5) and negatives (9,4): pos < neg pairs: 1,2,3 beat both; 5 beats 9 only -> 7/8.
    CHECK(c.auc == doctest::Approx(7.0 / 8));
    CHECK(c.threshold.back() == doctest::Approx(1.0));  // 9 / 9
    CHECK(c.threshold[1] == doctest::Approx(1.0 / 9));
    CHECK_THROWS_AS(acc.add(Eigen::MatrixXd::Zero(2, 2), g), InvalidArgument);
    // Excluding the band |i - j| <= 1 keeps only (0, 2).
    RocAccumulator band;
    band.add(A, g, {.exclude_band = 1});
    CHECK(band.pairs() == 2);
    CHECK(band.positives() == 0);  // (0, 2) and (2, 0): dissimilar
  }
}
