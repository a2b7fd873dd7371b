// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/reeb/cut_policy.hpp>
#include <vector>

using namespace descry;

TEST_SUITE("reeb") {
  TEST_CASE(
      "cut policies: uniform defers to the builder, quantiles follow the values, user cuts are checked") {
    VertexField f(9);
    f << 0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.5, 1.0;  // most vertices near 0
    CHECK(UniformCuts{}.cuts(f, 4).empty());
    const auto q = QuantileCuts{}.cuts(f, 4);  // quartiles of the 9 values
    REQUIRE(q.size() == 3);
    CHECK(q[0] == doctest::Approx(0.025));  // between the 3rd and 4th smallest
    CHECK(q[1] == doctest::Approx(0.045));
    CHECK(q[2] == doctest::Approx(0.28));  // between the 7th (0.06) and 8th (0.5)
    // A plateau collapses coinciding quantiles: fewer, still strictly increasing cuts.
    const auto flat = QuantileCuts{}.cuts(VertexField::Zero(8), 8);
    CHECK(flat.size() == 1);
    CHECK_THROWS_AS(QuantileCuts{}.cuts(VertexField(), 4), InvalidArgument);
    CHECK_THROWS_AS(QuantileCuts{}.cuts(f, 0), InvalidArgument);
    CHECK(UserCuts{{0.2, 0.7}}.cuts(f, 5) == std::vector<Scalar>{0.2, 0.7});
    CHECK_THROWS_AS((UserCuts{{0.7, 0.2}}.cuts(f, 1)), InvalidArgument);
    CHECK(UserCuts{{0.5}}.tag() == "user:0.500000");
  }
}
