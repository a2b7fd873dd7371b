// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/synth/body.hpp>
#include <limits>
#include <set>
#include <string>
#include <vector>

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("fourteen distinct, deterministic people of 1.6-1.9 m") {
    std::set<std::string> names;
    int women = 0, skirts = 0, baggy = 0, hair = 0;
    for (int i = 0; i < person_count; ++i) {
      const Person p = person(i), q = person(i);
      CHECK(p.name == q.name);
      CHECK(p.leg_scale == q.leg_scale);
      CHECK(p.height >= 1.6);
      CHECK(p.height <= 1.9);
      names.insert(p.name);
      women += p.gender == Gender::female;
      skirts += p.lower == LowerGarment::skirt || p.lower == LowerGarment::long_dress;
      baggy += p.lower == LowerGarment::baggy_trousers;
      hair += p.long_hair;
    }
    CHECK(names.size() == person_count);
    CHECK(women == 7);
    CHECK(skirts >= 2);
    CHECK(baggy >= 2);
    CHECK(hair >= 3);
    CHECK_THROWS_AS(person(person_count), InvalidArgument);
    CHECK_THROWS_AS(person(-1), InvalidArgument);
  }
}
