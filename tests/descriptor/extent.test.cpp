// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/descriptor/extent.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("extent descriptor: rotation about the vertical axis invariant, height sensitive") {
    const ExtentDescriptor d;
    const EigenMesh m = toy_frame(0.3);
    EigenMesh r = m;
    const double c = std::cos(1.1), s = std::sin(1.1);
    for (int v = 0; v < r.V.rows(); ++v) {
      const double x = m.V(v, 0), y = m.V(v, 1);
      r.V(v, 0) = c * x - s * y;
      r.V(v, 1) = s * x + c * y;
    }
    CHECK(d.dissimilarity(d.extract(m), d.extract(r)) < 1e-12);
    CHECK(d.dissimilarity(d.extract(m), d.extract(toy_frame(1.3))) > 0.1);
    CHECK_THROWS_AS(d.extract(EigenMesh{}), InvalidMeshError);
  }
}
