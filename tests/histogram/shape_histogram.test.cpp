// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/histogram/binning.hpp>
#include <descry/histogram/rotation_distance.hpp>
#include <descry/histogram/shape_histogram.hpp>
#include <random>

#include "histogram/support.hpp"

using namespace descry;

namespace {

// Hides for_each_column_segment: forces shape_histogram onto the per-voxel bin_of path.
template <class B>
struct PointOnly {
  B b;
  std::array<Index, 3> counts() const { return b.counts(); }
  Index bin_of(const Vector3& p) const { return b.bin_of(p); }
  int periodic_dim() const { return b.periodic_dim(); }
  PointOnly with_azimuth_bins(Index n) const { return {b.with_azimuth_bins(n)}; }
  PointOnly fitted(const ShapeExtent& e) const { return {b.fitted(e)}; }
  std::string describe() const { return b.describe(); }
};
static_assert(Binning<PointOnly<SphericalBinning>> && !ColumnBinning<PointOnly<SphericalBinning>>);

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("column path equals the per-voxel path") {
    const auto m = test::figure();
    ShapeHistogramOptions o;
    o.grid.resolution = 48;
    VoxelGridOptions go = o.grid;
    const auto vox = voxelize(m, make_voxel_grid(m, go));
    const auto a = shape_histogram(vox, SphericalBinning{}, o);
    const auto b = shape_histogram(vox, PointOnly<SphericalBinning>{SphericalBinning{}}, o);
    CHECK(a.fine == b.fine);
    CHECK(a.coarse == b.coarse);
    CHECK(a.overflow == b.overflow);
    const auto c = shape_histogram(vox, CylindricalBinning(4, 6, 12, 0.6, -1.0, 1.0), o);
    const auto d =
        shape_histogram(vox, PointOnly<CylindricalBinning>{CylindricalBinning(4, 6, 12, 0.6, -1.0, 1.0)}, o);
    CHECK(c.fine == d.fine);
    CHECK(c.overflow == d.overflow);
    CHECK(c.overflow > 0);
  }

  TEST_CASE("normalisation, SH* consistency and centre of mass (eq. 4)") {
    const auto s = test::translated(test::icosphere(3, 0.5), {0.3, -0.2, 1.0});
    ShapeHistogramOptions o;
    o.grid.resolution = 40;
    const auto h = shape_histogram(s, SphericalBinning{}, o);
    CHECK(h.counts == std::array<Index, 3>{5, 10, 20});
    CHECK(h.fine_per_coarse == 18);
    CHECK(h.fine.size() == 5 * 10 * 360);
    CHECK(h.overflow == 0);
    CHECK((h.centre - Vector3(0.3, -0.2, 1.0)).norm() < 0.01);
    double sum = 0;
    for (double x : h.coarse) sum += x;
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(h.mass() == 1.0);
    // Coarse bins are the sums of 18 consecutive 1-degree bins.
    for (Index c = 0; c < 50; ++c)
      for (Index l = 0; l < 20; ++l) {
        double f = 0;
        for (Index t = 0; t < 18; ++t) f += h.fine[c * 360 + l * 18 + t];
        CHECK(h.coarse[c * 20 + l] == doctest::Approx(f).epsilon(1e-12));
      }
    // Radius 0.5 < 2 * 0.3: shells 2..4 are empty.
    for (Index c = 20; c < 50; ++c)
      for (Index l = 0; l < 20; ++l) CHECK(h.coarse[c * 20 + l] == 0.0);
  }

  TEST_CASE("overflow is counted, not dropped") {
    const auto s = test::icosphere(3, 2.0);
    ShapeHistogramOptions o;
    o.grid.resolution = 32;
    const auto h = shape_histogram(s, SphericalBinning{}, o);
    CHECK(h.overflow > 0);
    double sum = 0;
    for (double x : h.coarse) sum += x;
    CHECK(sum + double(h.overflow) / double(h.occupied) == doctest::Approx(1.0));
    // Fraction beyond 1.5 m of a 2 m ball: 1 - (1.5 / 2)^3.
    CHECK(double(h.overflow) / double(h.occupied) == doctest::Approx(1 - 0.421875).epsilon(0.03));
  }

  TEST_CASE("scale normalisation and the shell model") {
    ShapeHistogramOptions o;
    o.grid.resolution = 48;
    o.scale_normalised = true;
    const auto a = shape_histogram(test::figure(), SphericalBinning{}, o);
    auto big = test::figure();
    big.V *= 3.0;
    const auto b = shape_histogram(big, SphericalBinning{}, o);
    CHECK(a.overflow == 0);
    CHECK(b.overflow == 0);
    CHECK(b.binning.r_max() == doctest::Approx(3 * a.binning.r_max()).epsilon(1e-6));
    CHECK(histogram_distance(a.coarse, b.coarse) < 1e-9);
    // Shells of a ball hold (r_{l+1}^3 - r_l^3) / R^3 of the volume.
    const auto s = shape_histogram(test::icosphere(4, 1.0), ShellBinning(4), o);
    CHECK(s.counts == std::array<Index, 3>{4, 1, 1});
    CHECK(s.fine_per_coarse == 1);
    for (Index l = 0; l < 4; ++l)
      CHECK(s.coarse[l] == doctest::Approx((std::pow(l + 1, 3) - std::pow(l, 3)) / 64.0).epsilon(0.05));
  }

  TEST_CASE("translation invariance") {
    ShapeHistogramOptions o;
    o.grid.resolution = 40;
    const auto m = test::figure();
    const auto a = shape_histogram(m, SphericalBinning{}, o);
    const auto b = shape_histogram(test::translated(m, {12.25, -3.5, 0.75}), SphericalBinning{}, o);
    CHECK(a.occupied == b.occupied);
    CHECK(histogram_distance(a.coarse, b.coarse) < 1e-12);
    CHECK((b.centre - a.centre - Vector3(12.25, -3.5, 0.75)).norm() < 1e-9);
  }

  TEST_CASE("a vertical axis other than +Z") {
    ShapeHistogramOptions o;
    o.grid.resolution = 40;
    const auto m = test::figure();
    const auto a = shape_histogram(m, SphericalBinning{}, o);
    // Lay the figure along +X and declare +X up: same histogram up to the azimuth origin.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitY()).toRotationMatrix();
    o.up = Vector3::UnitX();
    const auto b = shape_histogram(test::rotated(m, R), SphericalBinning{}, o);
    CHECK(b.up.isApprox(Vector3::UnitX()));
    CHECK(rotation_distance(a, b).distance < 0.05);
  }

  TEST_CASE("bad input") {
    ShapeHistogramOptions o;
    o.grid.resolution = 16;
    EigenMesh empty;
    CHECK_THROWS_AS(shape_histogram(empty, SphericalBinning{}, o), InvalidMeshError);
    auto nan = test::icosphere(1);
    nan.V(3, 0) = std::nan("");
    CHECK_THROWS_AS(shape_histogram(nan, SphericalBinning{}, o), InvalidMeshError);
    CHECK_THROWS_AS(shape_histogram(test::grid(3, 3), SphericalBinning{}, o), InvalidMeshError);
    o.voxelize.method = InsideTest::winding;
    CHECK_THROWS_AS(shape_histogram(test::grid(3, 3), SphericalBinning{}, o), InvalidMeshError);  // N_o = 0
    o.up = Vector3::Zero();
    CHECK_THROWS_AS(shape_histogram(test::icosphere(1), SphericalBinning{}, o), InvalidArgument);
  }
}
