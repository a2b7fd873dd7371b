// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/srg/endpoint_dissimilarity.hpp>
#include <descry/srg/endpoint_features.hpp>
#include <vector>

#include "support/skeletons.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("srg") {
  TEST_CASE("endpoint dissimilarities") {
    const auto a = compute_endpoint_features(star({1.0, 2.0, 3.0}, 2));
    const auto b = compute_endpoint_features(star({1.0, 2.0, 3.5, 1.2}, 2));
    const AssignmentMatching as;
    const AllPairsSum all;
    CHECK(as(a, a).distance == doctest::Approx(0.0));
    CHECK(as(a, b).distance > 0.0);
    CHECK(as(a, b).distance == doctest::Approx(as(b, a).distance));
    CHECK(all(a, b).distance == doctest::Approx(all(b, a).distance));
    // Eq. 6 by hand.
    double s = 0;
    for (int i = 0; i < a.size(); ++i)
      for (int j = 0; j < b.size(); ++j) s += (a.w.row(i) - b.w.row(j)).norm();
    CHECK(all(a, b).distance == doctest::Approx(s));
    CHECK(AllPairsSum{.mean = true}(a, b).distance == doctest::Approx(s / 12));
    // Padding: 3 vs 4 endpoints leaves one dummy pair; the cost includes its ||w||.
    const auto m = as(a, b);
    CHECK(m.pairs.size() == 4);
    int dummies = 0;
    double check = 0;
    for (const auto& [i, j] : m.pairs) {
      if (i < 0) {
        ++dummies;
        check += b.w.row(j).norm();
      } else {
        check += (a.w.row(i) - b.w.row(j)).norm();
      }
    }
    CHECK(dummies == 1);
    CHECK(check == doctest::Approx(m.distance));
    // Empty against non-empty: every endpoint unmatched.
    EndpointFeatures none;
    none.w.resize(0, 3);
    CHECK(as(none, a).distance == doctest::Approx(a.w.rowwise().norm().sum()));
  }
}
