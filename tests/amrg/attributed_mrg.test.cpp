// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/attributed_mrg.hpp>
#include <descry/amrg/tung_attributes.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("amrg") {
  TEST_CASE("attributes are normalised per resolution and coarse = union of fine") {
    const auto m = test::torus(48, 24, 1.0, 0.35);
    const auto a = height_amrg_via_context(m, 3, tung_attributes());
    CHECK(a.num_resolutions() == 4);
    for (const auto& res : a.resolutions)
      for (std::size_t k = 0; k < a.attribute_names.size(); ++k) {
        double s = 0;
        for (const auto& n : res.nodes)
          for (double x : n.attributes[k]) s += x;
        CHECK(s == doctest::Approx(1.0));
      }
    // Raw totals of the extensive histogram attributes agree at every resolution (same surface).
    for (std::size_t k : {0u, 3u, 4u, 5u, 6u})
      for (const auto& res : a.resolutions)
        CHECK(res.attribute_totals[k] ==
              doctest::Approx(a.resolutions.back().attribute_totals[k]).epsilon(1e-9));
    // Torus with a tilted height: finest graph has a loop; end-node counts are consistent.
    const auto& fin = a.resolutions.back();
    Index ends_up = 0;
    for (const auto& n : fin.nodes) ends_up += n.up.empty();
    CHECK(ends_up == 1);  // one maximum region
    for (const auto& n : fin.nodes)
      if (!n.up.empty()) CHECK(n.up_end_nodes == 1);
  }
}
