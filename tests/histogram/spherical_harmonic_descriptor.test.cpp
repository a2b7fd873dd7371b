// SPDX-License-Identifier: MPL-2.0
// The spherical-harmonic descriptor (sph): analytic shapes (a centred ball has only l = 0 energy,
// a centrally symmetric ellipsoid no odd-l energy, its l = 0 and l = 2 norms match an independent
// closed-form evaluation of the continuous ellipsoid), rotation invariance under arbitrary 3D
// rotations on CGAL meshes, the registry and the CLI, serialisation and hostile bytes.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/histogram/spherical_harmonic_descriptor.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "histogram/support.hpp"
#include "support/cli.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace {

// Energy of the odd and even l > 0 bands relative to the l = 0 band, over all spheres.
struct SphBandEnergy {
  double zero = 0, odd = 0, even = 0;
};
SphBandEnergy sph_band_energy(const SphericalHarmonicValue& v) {
  SphBandEnergy e;
  for (Index i = 0; i < v.radii; ++i)
    for (Index l = 0; l < v.bands; ++l) {
      const double x = v.norms[static_cast<std::size_t>(i * v.bands + l)];
      (l == 0 ? e.zero : l % 2 ? e.odd : e.even) += x * x;
    }
  return e;
}

EigenMesh sph_scaled(EigenMesh m, const Vector3& s) {
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) = m.V.row(v).cwiseProduct(s.transpose());
  return m;
}

Eigen::Matrix3d sph_random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

SphericalHarmonicDescriptorOptions sph_cgal_options() {
  SphericalHarmonicDescriptorOptions o;
  o.scale = SphScale::mean_radius;
  return o;
}

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("sph: a centred ball has only l = 0 energy") {
    const SphericalHarmonicDescriptor d;  // metric: r = 0.6 m inside r_max = 1.5 m
    const auto v = d.extract(test::icosphere(4, 0.6));
    CHECK(v.radii == 32);
    CHECK(v.bands == 16);
    const SphBandEnergy e = sph_band_energy(v);
    CHECK(e.zero > 0);
    CHECK(e.odd < 1e-12 * e.zero);  // the voxelised icosphere is centrally symmetric
    CHECK(e.even < 1e-3 * e.zero);  // only voxel staircase content
    // Spheres well inside are full (||f_0|| = sqrt(4 pi)), spheres outside empty.
    CHECK(v.norms[0] == doctest::Approx(std::sqrt(4 * std::numbers::pi)).epsilon(1e-9));
    CHECK(v.norms[static_cast<std::size_t>(31 * v.bands)] == 0.0);
  }

  TEST_CASE("sph: an axis-aligned ellipsoid has no odd-l energy; l = 0, 2 match the continuous shape") {
    const Vector3 axes(0.9, 0.5, 0.3);
    SphericalHarmonicDescriptorOptions o;
    o.r_max = 1.0;
    o.radii = 10;
    o.grid.resolution = 96;
    o.smoothing = 1.0;  // exercises the Gaussian path
    const SphericalHarmonicDescriptor d(o);
    const auto v = d.extract(sph_scaled(test::icosphere(5, 1.0), axes));
    const SphBandEnergy e = sph_band_energy(v);
    CHECK(e.even > 0.05 * e.zero);  // strongly anisotropic
    CHECK(e.odd < 1e-12 * e.zero);
    // Independent evaluation: the continuous indicator of the ellipsoid on sphere r by a midpoint
    // rule against the closed forms of Y_00 and the five Y_2m.
    const double pi = std::numbers::pi;
    for (Index i = 0; i < v.radii; ++i) {
      const double r = (i + 0.5) * o.r_max / o.radii;
      double a0 = 0, a2[5] = {0, 0, 0, 0, 0};
      const int nt = 400, np = 800;
      for (int t = 0; t < nt; ++t) {
        const double th = (t + 0.5) * pi / nt, w = std::sin(th) * (pi / nt) * (2 * pi / np);
        for (int p = 0; p < np; ++p) {
          const double ph = (p + 0.5) * 2 * pi / np;
          const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
          const Vector3 q = r * Vector3(x, y, z);
          if (q.cwiseQuotient(axes).squaredNorm() >= 1.0) continue;
          a0 += w * 0.5 / std::sqrt(pi);
          a2[0] += w * 0.5 * std::sqrt(15 / pi) * x * y;
          a2[1] += w * 0.5 * std::sqrt(15 / pi) * y * z;
          a2[2] += w * 0.25 * std::sqrt(5 / pi) * (3 * z * z - 1);
          a2[3] += w * 0.5 * std::sqrt(15 / pi) * x * z;
          a2[4] += w * 0.25 * std::sqrt(15 / pi) * (x * x - y * y);
        }
      }
      double n2 = 0;
      for (double c : a2) n2 += c * c;
      // Voxels of 1.9 cm and one cell of smoothing blur the surface: a few percent of sqrt(4 pi).
      CHECK(v.norms[static_cast<std::size_t>(i * v.bands)] ==
            doctest::Approx(std::abs(a0)).epsilon(0.04).scale(1.0));
      CHECK(v.norms[static_cast<std::size_t>(i * v.bands + 2)] ==
            doctest::Approx(std::sqrt(n2)).epsilon(0.04).scale(1.0));
    }
  }

  TEST_CASE("sph: a shape without central symmetry has odd-l energy") {
    const auto m = test::disjoint_union(test::icosphere(3, 0.4),
                                        test::translated(test::icosphere(3, 0.2), {0.55, 0.0, 0.0}));
    const auto v = SphericalHarmonicDescriptor().extract(m);
    const SphBandEnergy e = sph_band_energy(v);
    CHECK(e.odd > 0.01 * e.zero);
  }

  TEST_CASE("sph: invariant under arbitrary 3D rotations of CGAL meshes") {
    // Closed meshes only: an open mesh's inside (|winding number| > 1/2) is ill-defined near its
    // holes, where voxel centres flip under any rotation (the mushroom differs by 0.15 median).
    const char* names[] = {"elephant", "cow",   "bull",        "camel",     "dino",  "hand",
                           "homer",    "knot1", "triceratops", "armadillo", "femur", "blobby"};
    const SphericalHarmonicDescriptor d(sph_cgal_options());
    std::vector<EigenMesh> meshes;
    std::vector<SphericalHarmonicValue> values;
    for (const char* n : names) {
      meshes.push_back(read_mesh(test::cgal_mesh(std::string("meshes/") + n + ".off")));
      values.push_back(d.extract(meshes.back()));
    }
    std::vector<double> between;
    for (std::size_t a = 0; a < values.size(); ++a)
      for (std::size_t b = a + 1; b < values.size(); ++b)
        between.push_back(d.dissimilarity(values[a], values[b]));
    std::nth_element(between.begin(), between.begin() + between.size() / 2, between.end());
    const double median = between[between.size() / 2];
    std::mt19937 rng(2024);
    double worst = 0;
    for (std::size_t a = 0; a < meshes.size(); ++a)
      for (int t = 0; t < 3; ++t) {
        const auto r = d.extract(test::rotated(meshes[a], sph_random_rotation(rng)));
        worst = std::max(worst, d.dissimilarity(values[a], r));
      }
    MESSAGE("sph: worst rotated / median between meshes = " << worst / median);
    CHECK(worst < 0.1 * median);
    CHECK(d.dissimilarity(values[0], values[0]) == 0.0);
    CHECK(d.dissimilarity(values[0], values[1]) == d.dissimilarity(values[1], values[0]));
  }

  TEST_CASE("sph: options are checked") {
    auto bad = [](auto set) {
      SphericalHarmonicDescriptorOptions o;
      set(o);
      CHECK_THROWS_AS(SphericalHarmonicDescriptor{o}, InvalidArgument);
    };
    bad([](auto& o) { o.radii = 0; });
    bad([](auto& o) { o.bands = 0; });
    bad([](auto& o) {
      o.bands = 129;
    });  // beyond the descriptor's cap (the transform's tables grow as bands^2)
    bad([](auto& o) { o.azimuths = 1025; });
    bad([](auto& o) { o.r_max = -1; });
    bad([](auto& o) { o.smoothing = NAN; });
    bad([](auto& o) { o.rings = 3; });  // fewer than 16 rings for 16 bands
    bad([](auto& o) { o.up = Vector3::Zero(); });
    SphericalHarmonicDescriptorOptions o;
    CHECK_THROWS_AS(apply_sph_setting(o, "bins", "1"), InvalidArgument);
    CHECK_THROWS_AS(apply_sph_setting(o, "radii", "2.5"), InvalidArgument);
    CHECK_THROWS_AS(apply_sph_setting(o, "up", "0,1"), InvalidArgument);
    CHECK_THROWS_AS(SphericalHarmonicDescriptor().extract(test::grid(3, 3)), InvalidMeshError);  // open
    SphericalHarmonicDescriptorOptions small;
    small.radii = 4;
    const auto a = SphericalHarmonicDescriptor().extract(test::icosphere(2, 0.5));
    const auto b = SphericalHarmonicDescriptor(small).extract(test::icosphere(2, 0.5));
    CHECK_THROWS_AS(SphericalHarmonicDescriptor().dissimilarity(a, b), InvalidArgument);
  }

  TEST_CASE("sph: registry settings") {
    const auto reg = builtin_descriptors();
    REQUIRE(reg.contains("sph"));
    const AnyDescriptor d =
        reg.create("sph", {{"radii", "8"}, {"bands", "6"}, {"scale", "1"}, {"grid", "40"}});
    CHECK(d.name() == "sph");
    CHECK(d.parameters().find("radii=8 bands=6") != std::string::npos);
    const auto v = d.extract(test::icosphere(2, 0.5));
    CHECK(v.get<SphericalHarmonicValue>().norms.size() == 48);
    CHECK_THROWS_AS(reg.create("sph", {{"metric", "l1"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("sph", {{"bands", "-2"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("sph", {{"inside", "maybe"}}), InvalidArgument);
  }

  TEST_CASE("sph: serialisation round trip and hostile bytes") {
    const SphericalHarmonicDescriptor d;
    const auto v = d.extract(test::figure());
    std::stringstream ss;
    d.write(ss, v);
    const std::string bytes = ss.str();
    std::istringstream in(bytes);
    const auto w = d.read(in);
    CHECK(w.radii == v.radii);
    CHECK(w.bands == v.bands);
    CHECK(w.occupied == v.occupied);
    CHECK(w.r_max == v.r_max);
    CHECK(w.centre == v.centre);
    CHECK(w.norms == v.norms);
    CHECK(d.dissimilarity(v, w) == 0.0);
    // Every truncation is an IoError.
    for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 97)) {
      std::istringstream t(bytes.substr(0, n));
      CHECK_THROWS_AS(d.read(t), IoError);
    }
    auto patched = [&](std::size_t at, const void* x, std::size_t len) {
      std::string b = bytes;
      b.replace(at, len, static_cast<const char*>(x), len);
      std::istringstream t(b);
      CHECK_THROWS_AS(d.read(t), IoError);
    };
    const std::uint32_t version = 99;
    const Index huge = 1 << 30, zero = 0;
    const std::int64_t none = 0;
    const double nan = NAN, neg = -1.0, big = 10.0;
    patched(0, "DSHV", 4);
    patched(4, &version, 4);
    patched(8, &huge, 4);   // radii
    patched(12, &zero, 4);  // bands
    patched(16, &none, 8);  // occupied
    patched(24, &nan, 8);   // r_max
    patched(32, &nan, 8);   // centre
    patched(56, &neg, 8);   // first norm
    patched(64, &nan, 8);
    patched(56, &big, 8);  // 100 > 4 pi on sphere 0
    // Random byte flips never crash: they are read or refused with an IoError.
    std::mt19937 rng(11);
    for (int t = 0; t < 300; ++t) {
      std::string b = bytes;
      for (int k = 0; k < 3; ++k) b[rng() % 64] = static_cast<char>(rng());
      std::istringstream s(b);
      try {
        (void)d.read(s);
      } catch (const IoError&) {
      }
    }
  }

  TEST_CASE("sph: descry distance --descriptor sph --json") {
    const std::string exe = descry::test::cli_executable();
    auto run = [](const std::string& cmd) { return descry::test::run_command(cmd + " 2>&1"); };
    using descry::test::shell_quoted;
    const std::string a = shell_quoted(descry::test::cgal_mesh("meshes/elephant.off"));
    const std::string b = shell_quoted(descry::test::cgal_mesh("meshes/cow.off"));
    const auto r = run(exe + " distance " + a + " " + b + " --descriptor sph --set scale=1 --json");
    REQUIRE(r.status == 0);
    CHECK(r.out.find("\"descriptor\": \"sph\"") != std::string::npos);
    CHECK(r.out.find("\"distance\"") != std::string::npos);
    const auto bad = run(exe + " distance " + a + " " + b + " --descriptor sph --set colour=red");
    CHECK(bad.status == 1);
    CHECK(bad.out.find("no setting 'colour'") != std::string::npos);
  }
}
