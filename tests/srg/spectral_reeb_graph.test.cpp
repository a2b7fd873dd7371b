// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/morse/height.hpp>
#include <descry/srg/spectral_reeb_graph.hpp>

#include "shapes.hpp"
#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("srg") {
  TEST_CASE("height SRG of an A-pose humanoid: head, hands, feet") {
    const auto m = test::humanoid();
    MESSAGE("humanoid: " << num_vertices(m) << " vertices");
    const auto srg = spectral_reeb_graph(m, HeightFunction{Vector3(0.01, 0.02, 1.0)});
    MESSAGE("raw " << srg.raw_nodes << " nodes, pruned " << srg.skeleton.num_nodes());
    CHECK(srg.features.size() == 5);
  }
}
