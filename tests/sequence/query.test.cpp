// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/sequence/query.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("query: local minima below the threshold, best first, separated") {
    Eigen::VectorXd c(9);
    c << 0.5, 0.1, 0.6, 0.9, 0.05, 0.7, 0.3, 0.2, 0.25;
    QueryResult r = query_matches(c, {.threshold = 0.25, .normalise = false});
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});
    r = query_matches(c, {.threshold = 0.25 / 0.9});  // normalised by the maximum 0.9
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});
    CHECK(r.curve(3) == doctest::Approx(1.0));
    r = query_matches(c, {.threshold = 1.0, .normalise = false, .min_separation = 4});
    CHECK(r.matches == std::vector<Eigen::Index>{4});  // 1 and 7 are within 4 frames of 4
    r = query_matches(c, {.threshold = 1.0, .normalise = false, .min_separation = 3});
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});  // 0 and 8 are not minima
    CHECK_THROWS_AS(query_matches(Eigen::VectorXd()), InvalidArgument);
  }
}
