// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <sstream>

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
      CHECK(v.counts ==
            (k == BinningKind::shell ? std::array<Index, 3>{5, 1, 1} : std::array<Index, 3>{1, 10, 20}));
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

namespace {
// Archetype of Binning: the minimal model (no column fast path, no azimuth): two bins, above and
// below the centre.
struct HalfBinning {
  std::array<Index, 3> counts() const { return {1, 2, 1}; }
  Index bin_of(const Vector3& p) const { return p.z() >= 0 ? 0 : 1; }
  int periodic_dim() const { return -1; }
  HalfBinning with_azimuth_bins(Index) const { return *this; }
  HalfBinning fitted(const ShapeExtent&) const { return *this; }
  std::string describe() const { return "half"; }
};
static_assert(Binning<HalfBinning> && !ColumnBinning<HalfBinning>);

// Archetype of HistogramDistance: term, finish and name, no merge factor (so no lower_bound).
struct MaxishDistance {
  static constexpr std::string_view name() { return "sq"; }
  double term(double a, double b) const { return (a - b) * (a - b); }
  double finish(double s, double, double) const { return s; }
};
static_assert(HistogramDistance<MaxishDistance> && !MergeBoundedDistance<MaxishDistance>);

template <class D>
concept has_lower_bound = requires(const D& d, const ShapeHistogramValue& v) {
  d.lower_bound(v, v);
};
}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("BasicShapeHistogram: the archetype binning and distance through the descriptor") {
    ShapeHistogramOptions h;
    h.grid.resolution = 40;
    const BasicShapeHistogram<HalfBinning, MaxishDistance> d(HalfBinning{}, {}, h);
    static_assert(!has_lower_bound<decltype(d)>);
    static_assert(has_lower_bound<ShapeHistogramDescriptor>);
    const auto box = d.extract(test::box(0.4, 0.4, 0.4));
    const EigenMesh fig = test::figure();
    const auto moved = d.extract(fig);
    CHECK(box.counts == std::array<Index, 3>{1, 2, 1});
    CHECK(box.binning == "half");
    CHECK(box.coarse[0] == doctest::Approx(0.5).epsilon(0.05));
    CHECK(d.dissimilarity(box, box) == 0.0);
    CHECK(d.dissimilarity(box, moved) == d.dissimilarity(moved, box));
    CHECK(d.dissimilarity(box, moved) > 0.0);
    // Any TriangleMesh: a zero-copy view gives the same value as the EigenMesh.
    const auto viewed = d.extract(MeshView(fig.V, fig.F));
    CHECK(viewed.coarse == moved.coarse);
    CHECK(d.parameters().find("binning=half") != std::string::npos);
    CHECK(d.parameters().find("metric=sq") != std::string::npos);
    std::stringstream ss;
    d.write(ss, box);
    const auto r = d.read(ss);
    CHECK(r.binning == "half");
    CHECK(r.coarse == box.coarse);
    CHECK(d.dissimilarity(r, box) == 0.0);
  }

  TEST_CASE("BasicShapeHistogram over stock policies equals the run-time ShapeHistogramDescriptor") {
    ShapeHistogramDescriptorOptions o = small();
    o.metric = HistogramMetric::l2;
    const ShapeHistogramDescriptor rt(o);
    const BasicShapeHistogram<SphericalBinning, L2Distance> st(SphericalBinning{}, {}, o.histogram);
    CHECK(rt.parameters() == st.parameters());
    const auto a = rt.extract(test::figure()), c = rt.extract(test::icosphere(3, 0.4));
    const auto sa = st.extract(test::figure()), sc = st.extract(test::icosphere(3, 0.4));
    CHECK(a.coarse == sa.coarse);
    CHECK(a.fine == sa.fine);
    CHECK(rt.dissimilarity(a, c) == st.dissimilarity(sa, sc));
    CHECK(rt.lower_bound(a, c) == st.lower_bound(sa, sc));
    static_assert(BinningChoice<AnyBinning> && BinningChoice<SphericalBinning> && !BinningChoice<int>);
    static_assert(HistogramDistanceChoice<HistogramMetric> && !HistogramDistanceChoice<double>);
  }
}
