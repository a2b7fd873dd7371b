// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <sstream>

#include <descry/histogram/shape_histogram_descriptor.hpp>

#include "histogram/support.hpp"

using namespace descry;

namespace {
ShapeHistogramDescriptorOptions small() {
  ShapeHistogramDescriptorOptions o;
  o.histogram.grid.resolution = 40;
  return o;
}
}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("shvr descriptor: extraction, symmetry, self-distance") {
    const ShapeHistogramDescriptor d(small());
    CHECK(ShapeHistogramDescriptor::name() == "shvr");
    const auto a = d.extract(test::figure());
    const auto b = d.extract(test::rotated(test::figure(), test::rot_z(90)));
    const auto c = d.extract(test::icosphere(3, 0.4));
    CHECK(a.counts == std::array<Index, 3>{5, 10, 20});
    CHECK(a.binning == "spherical(5,10,20,r_max=1.5)");
    CHECK(d.dissimilarity(a, a) == 0.0);
    CHECK(d.dissimilarity(a, c) == d.dissimilarity(c, a));
    CHECK(d.dissimilarity(a, b) < 0.02);
    CHECK(d.dissimilarity(a, c) > 0.5);
    CHECK(d.lower_bound(a, c) <= d.dissimilarity(a, c));
    const auto m = d.match(b, a);
    CHECK(m.angle_deg == doctest::Approx(90.0).epsilon(0.012));
  }

  TEST_CASE("shvr descriptor: serialisation round trip and bad streams") {
    const ShapeHistogramDescriptor d(small());
    const auto a = d.extract(test::figure());
    std::stringstream ss;
    d.write(ss, a);
    const auto r = d.read(ss);
    CHECK(r.coarse == a.coarse);
    CHECK(r.fine == a.fine);
    CHECK(r.occupied == a.occupied);
    CHECK(r.binning == a.binning);
    CHECK(d.dissimilarity(a, r) == 0.0);
    std::string bytes;
    {
      std::stringstream s2;
      d.write(s2, a);
      bytes = s2.str();
    }
    std::stringstream trunc(bytes.substr(0, bytes.size() / 2));
    CHECK_THROWS_AS(d.read(trunc), IoError);
    std::stringstream foreign("EXT1garbage");
    CHECK_THROWS_AS(d.read(foreign), IoError);
    std::string newer = bytes;
    newer[4] = 9;
    std::stringstream s3(newer);
    CHECK_THROWS_AS(d.read(s3), IoError);
  }

  TEST_CASE("shvr descriptor: settings, binnings and metrics") {
    ShapeHistogramDescriptorOptions o = small();
    apply_shvr_setting(o, "metric", "chi2");
    apply_shvr_setting(o, "binning", "cylindrical");
    apply_shvr_setting(o, "bins", "4,6,12");
    apply_shvr_setting(o, "rmax", "1.2");
    apply_shvr_setting(o, "grid", "32");
    CHECK(o.metric == HistogramMetric::chi2);
    CHECK(o.bins == std::array<Index, 3>{4, 6, 12});
    CHECK_THROWS_AS(apply_shvr_setting(o, "colour", "red"), InvalidArgument);
    CHECK_THROWS_AS(apply_shvr_setting(o, "bins", "4,6"), InvalidArgument);
    CHECK_THROWS_AS(apply_shvr_setting(o, "metric", "emd"), InvalidArgument);
    CHECK_THROWS_AS(apply_shvr_setting(o, "grid", "3.5"), InvalidArgument);
    const ShapeHistogramDescriptor d(o);
    CHECK(d.parameters().find("cylindrical(4,6,12") != std::string::npos);
    CHECK(d.parameters().find("metric=chi2") != std::string::npos);
    const auto a = d.extract(test::figure());
    CHECK(a.counts == std::array<Index, 3>{4, 6, 12});
    CHECK(a.fine_per_coarse == 30);
    CHECK(d.dissimilarity(a, a) == 0.0);
    for (auto k : {BinningKind::shell, BinningKind::sector}) {
      ShapeHistogramDescriptorOptions p = small();
      p.binning = k;
      const ShapeHistogramDescriptor e(p);
      const auto v = e.extract(test::figure());
      CHECK(v.counts == (k == BinningKind::shell ? std::array<Index, 3>{5, 1, 1} : std::array<Index, 3>{1, 10, 20}));
      CHECK(e.dissimilarity(v, v) == 0.0);
    }
    ShapeHistogramDescriptorOptions bad;
    bad.bins = {0, 1, 1};
    CHECK_THROWS_AS(ShapeHistogramDescriptor{bad}, InvalidArgument);
  }

  TEST_CASE("shvr descriptor: open mesh needs inside=winding") {
    auto o = small();
    const ShapeHistogramDescriptor d(o);
    auto open = test::icosphere(2, 0.5);
    open.F.conservativeResize(open.F.rows() - 3, 3);
    CHECK_THROWS_WITH_AS(d.extract(open), doctest::Contains("InsideTest::winding"), InvalidMeshError);
    apply_shvr_setting(o, "inside", "winding");
    CHECK(ShapeHistogramDescriptor(o).extract(open).occupied > 0);
  }
}
