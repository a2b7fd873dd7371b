// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/srg/endpoint_features.hpp>
#include <descry/srg/prune_skeleton.hpp>
#include <vector>

#include "support/skeletons.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("srg") {
  TEST_CASE("endpoint features of a star follow eq. 5") {
    const auto raw = star({1.0, 2.0, 3.0}, 4);
    const auto g =
        prune_skeleton(raw, {.contract_chains = true, .min_branch_length = 0, .min_branch_area = 0});
    CHECK(g.num_nodes() == 4);  // centre + 3 tips
    CHECK(g.num_edges() == 3);
    CHECK(total_length(g) == doctest::Approx(6.0));
    const auto f = compute_endpoint_features(g);
    REQUIRE(f.size() == 3);
    // Branch areas 4 of 12 each (4 unit edges contracted into one).
    for (int i = 0; i < 3; ++i) CHECK(f.w(i, 0) == doctest::Approx(4.0 / 12.0));
    // Root sums: 1 + 2 + 3 = 6. Endpoint 1: paths 0 + 3 + 4 = 7 -> 7/6; dc = 1/6.
    CHECK(f.w(0, 1) == doctest::Approx(7.0 / 6.0));
    CHECK(f.w(1, 1) == doctest::Approx((3.0 + 0 + 5.0) / 6.0));
    CHECK(f.w(2, 1) == doctest::Approx((4.0 + 5.0) / 6.0));
    CHECK(f.w(0, 2) == doctest::Approx(1.0 / 6.0));
    CHECK(f.w(2, 2) == doctest::Approx(3.0 / 6.0));
    CHECK(f.w.col(2).sum() == doctest::Approx(1.0));
    // Contraction keeps path lengths: the raw graph gives the same path features.
    const auto fr = compute_endpoint_features(raw);
    CHECK((fr.w.rightCols<2>() - f.w.rightCols<2>()).norm() == doctest::Approx(0.0).epsilon(1e-12));
  }

  TEST_CASE("features are invariant to scaling lengths and areas") {
    auto g = star({1.0, 1.5, 2.5, 0.7}, 3);
    const auto f0 = compute_endpoint_features(g);
    for (auto& e : g.edges) {
      e.length *= 3.7;
      e.area *= 3.7 * 3.7;
    }
    g.total_area *= 3.7 * 3.7;
    const auto f1 = compute_endpoint_features(g);
    CHECK((f0.w - f1.w).norm() == doctest::Approx(0.0).epsilon(1e-12));
  }
}
