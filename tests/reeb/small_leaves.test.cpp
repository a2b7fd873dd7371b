// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/reeb/small_leaves.hpp>
#include <limits>

#include "support/fpe.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace {
// A 10 x 10 grid (121 vertices) at value `base` with one interior vertex at `bump`.
VertexField one_bump(const EigenMesh& m, Scalar base, Scalar bump, Index at) {
  VertexField f = VertexField::Constant(m.V.rows(), base);
  f[at] = bump;
  return f;
}
Index finest_nodes(const EigenMesh& m, const VertexField& f, const ReebGraphOptions& o) {
  return static_cast<Index>(build_reeb_graph(m, f, o).finest().nodes.size());
}
}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("small leaves: a bump through a cut is flattened onto the cut, a large one is kept") {
    const EigenMesh m = test::grid(10, 10);
    const ReebGraphOptions o{.resolution = 1};  // one cut at 0.5
    const Index centre = 5 * 11 + 5;
    const VertexField f = one_bump(m, 0.4, 0.55, centre);
    REQUIRE(finest_nodes(m, f, o) == 2);  // the plane and the small region above 0.5
    // The bump's region is part of the one-ring of the centre (6 triangles of 0.005 m^2 each).
    const FlattenedLeaves kept = flatten_small_leaves(m, f, o, {.min_area = 1e-4});
    CHECK(kept.flattened == 0);
    CHECK(kept.passes == 1);
    CHECK((kept.values.array() == f.array()).all());
    const FlattenedLeaves flat = flatten_small_leaves(m, f, o, {.min_area = 0.05});
    CHECK(flat.flattened == 1);
    CHECK(flat.passes == 2);            // the second pass finds nothing left
    CHECK(flat.values[centre] == 0.5);  // a value on the cut lies below it
    CHECK(finest_nodes(m, flat.values, o) == 1);
    for (Index v = 0; v < f.size(); ++v)
      if (v != centre) CHECK(flat.values[v] == f[v]);
  }

  TEST_CASE("small leaves: a dip below a cut moves just above it") {
    const EigenMesh m = test::grid(10, 10);
    const ReebGraphOptions o{.cuts = {0.5}};
    const Index at = 3 * 11 + 7;
    const VertexField f = one_bump(m, 0.6, 0.45, at);
    REQUIRE(finest_nodes(m, f, o) == 2);
    const FlattenedLeaves flat = flatten_small_leaves(m, f, o, {.min_area = 0.05});
    CHECK(flat.flattened == 1);
    CHECK(flat.values[at] > 0.5);
    CHECK(flat.values[at] == std::nextafter(0.5, 1.0));
    CHECK(finest_nodes(m, flat.values, o) == 1);
  }

  TEST_CASE("small leaves: the two halves of a two-node graph are never swapped; min_area 0 is off") {
    const EigenMesh m = test::grid(4, 4);
    const VertexField f = m.V.col(0);  // x in [0, 1]
    const ReebGraphOptions o{.resolution = 1};
    REQUIRE(finest_nodes(m, f, o) == 2);
    const FlattenedLeaves big = flatten_small_leaves(m, f, o, {.min_area = 0.4});  // halves of 0.5
    CHECK(big.flattened == 0);
    CHECK((big.values.array() == f.array()).all());
    const FlattenedLeaves r = flatten_small_leaves(m, f, o, {.min_area = 0.9});  // both small: one moves
    CHECK(r.flattened == 1);
    CHECK(finest_nodes(m, r.values, o) == 1);
    const FlattenedLeaves off = flatten_small_leaves(m, f, o, {});
    CHECK(off.passes == 0);
    CHECK((off.values.array() == f.array()).all());
  }

  TEST_CASE("small leaves: a chain of small leaves needs passes, bounded by max_passes") {
    // A staircase peak: the centre at 0.9, its ring at 0.7, over a plane at 0.1, cuts 0.25, 0.5,
    // 0.75 (R = 2): a leaf above 0.75 on a small region above 0.5 on one above 0.25.
    const EigenMesh m = test::grid(10, 10);
    VertexField f = VertexField::Constant(m.V.rows(), 0.1);
    const Index c = 5 * 11 + 5;
    f[c] = 0.9;
    for (Index d : {c - 1, c + 1, c - 11, c + 11, c - 12, c + 12}) f[d] = 0.7;
    const ReebGraphOptions o{.resolution = 2};
    REQUIRE(finest_nodes(m, f, o) == 4);
    const FlattenedLeaves one = flatten_small_leaves(m, f, o, {.min_area = 0.2, .max_passes = 1});
    CHECK(one.passes == 1);
    CHECK(one.flattened == 1);
    CHECK(finest_nodes(m, one.values, o) == 3);
    const FlattenedLeaves all = flatten_small_leaves(m, f, o, {.min_area = 0.2});
    CHECK(all.flattened == 3);  // the last step merges a two-node graph's smaller half
    CHECK(all.passes == 4);
    CHECK(finest_nodes(m, all.values, o) == 1);
  }

  TEST_CASE("small leaves: bad options and values are refused") {
    const EigenMesh m = test::grid(4, 4);
    const VertexField f = VertexField::Constant(m.V.rows(), 0.3);
    const ReebGraphOptions o{.resolution = 1};
    CHECK_THROWS_AS(flatten_small_leaves(m, f, o, {.min_area = -0.1}), InvalidArgument);
    CHECK_THROWS_AS(flatten_small_leaves(m, f, o, {.min_area = 1}), InvalidArgument);
    {
      test::UntrappedFpe nan_compares;
      CHECK_THROWS_AS(flatten_small_leaves(m, f, o, {.min_area = std::numeric_limits<double>::quiet_NaN()}),
                      InvalidArgument);
    }
    CHECK_THROWS_AS(flatten_small_leaves(m, f, o, {.min_area = 0.1, .max_passes = 0}), InvalidArgument);
    CHECK_THROWS_AS(flatten_small_leaves(m, f, o, {.min_area = 0.1, .max_passes = 65}), InvalidArgument);
    CHECK_THROWS_AS(flatten_small_leaves(m, VertexField::Zero(3), o, {.min_area = 0.1}), InvalidArgument);
  }
}
