// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/hilaga_attributes.hpp>
#include <descry/amrg/node_attribute.hpp>
#include <descry/amrg/tung_attributes.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("amrg") {
  TEST_CASE("histogram EMD and similarity") {
    const std::vector<double> a{1, 0, 0, 0}, b{0, 0, 0, 2}, c{0.5, 0, 0, 0};
    CHECK(histogram_emd(a, b) == doctest::Approx(1.0));
    CHECK(histogram_emd(a, c) == doctest::Approx(0.0));
    CHECK(histogram_emd(a, std::vector<double>{0, 1, 0, 0}) == doctest::Approx(1.0 / 3));
    CHECK(histogram_similarity(a, c) == doctest::Approx(0.5));
    CHECK(histogram_similarity(a, b) == doctest::Approx(0.0));
    CHECK(histogram_similarity(b, b) == doctest::Approx(histogram_mass(b)));
  }

  TEST_CASE("attribute set rejects bad weights and duplicates") {
    AttributeSet s;
    CHECK_THROWS_AS(s.add(RelativeArea{}, -1.0), InvalidArgument);
    s.add(RelativeArea{}, 1.0);
    CHECK_THROWS_AS(s.add(RelativeArea{}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(hilaga_attributes(1.5), InvalidArgument);
    CHECK(tung_attributes().size() == 7);
    CHECK(tung_attributes().find("cord-angle-2") == 5);
  }
}
