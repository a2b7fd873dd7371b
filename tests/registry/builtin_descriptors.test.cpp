// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/registry/builtin_descriptors.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/meshes.hpp"
#include "support/shapes.hpp"

using namespace descry;

namespace builtin_test {
// A composed variant: the SRG over mu_N instead of phi_2, with the all-pairs matcher.
using MuSrg = BasicSrgDescriptor<AllPairsSum, IntegralGeodesic<DijkstraGeodesics>>;
// A variant with no serialisation of its own: its AttributedMrg values are written by the
// derived write_value / read_value.
struct BareAmrg {
  using Value = AttributedMrg;
  AmrgDescriptor d{{.resolution = 1}};
  template <TriangleMesh M>
  Value extract(const M& m) const {
    return d.extract(m);
  }
  double dissimilarity(const Value& a, const Value& b) const { return d.dissimilarity(a, b); }
};
static_assert(SerializableValue<AttributedMrg>);

// The serialised bytes of a descriptor's value.
std::string bytes(const AnyDescriptor& d, const AnyDescriptorValue& v) {
  std::ostringstream os;
  d.write(os, v);
  return os.str();
}
// Every `--set` key of a Reeb-graph descriptor, one per line: the key, its default as typed, a
// value other than the default, what the parameters show for it, and a value out of range.
struct KeyCase {
  std::string key, at_default, other, shown, bad;
};
std::vector<KeyCase> key_cases(const std::string& table) {
  std::vector<KeyCase> out;
  std::istringstream in(table);
  KeyCase k;
  while (in >> k.key >> k.at_default >> k.other >> k.shown >> k.bad) out.push_back(k);
  return out;
}
const std::string amrg_keys = R"(
hilaga 0.4 0.8 area:0.4 -0.1
w 0.5 0.75 area:0.3 1.5
volume 0.1 0.3 volume:0.3 1001
cord_length 0.15 0 cord-length:0.000 x
cord_angle_1 0.1 0.2 cord-angle-1:0.2 -1
cord_angle_2 0.1 0.2 cord-angle-2:0.2 nan
curvature 0.15 0.05 curvature:0.05 inf
orientation 0 0.2 orientation:0.2 -0.2
scored 0,1 1 S=1; 2
resolution 1 2 R=2; 11
min_leaf_area 0.003 0.01 leaf=0.01 1
same_end_status 1 0 topo=000 2
same_neighbour_counts 0 1 topo=110 0.5
same_end_node_counts 0 1 topo=101 -1
max_group 5 1 groups=1 65
diffusion 10 3 diffusion=3 1001
normalization range hilaga norm=1 bogus
)";
const std::string srg_keys = R"(
levels 32 20 K=20 0
prune 1 0 prune=0 2
min_branch_length 0.04 0.1 len=0.1 1
min_branch_area 0.01 0 area=0; -0.01
contract_chains 1 0 contract=0 3
interior_extrema 1 0 extrema=0 0.5
weight_area 1 2 w=2,1,1 -1
weight_node_path 1 0.5 w=1,0.5,1 1e9
weight_centroid_path 1 0 w=1,1,0 x
)";
}  // namespace builtin_test

TEST_SUITE("registry") {
  TEST_CASE("builtin_descriptors: every descry descriptor, each refusing unknown settings") {
    const DescriptorRegistry r = builtin_descriptors();
    CHECK(r.names() == std::vector<std::string>{"amrg", "extent", "mds", "shvr", "sph", "srg"});
    for (const auto& n : r.names()) {
      INFO(n);
      CHECK(r.create(n).name() == n);
      CHECK_FALSE(r.description(n).empty());
      CHECK_THROWS_WITH_AS(r.create(n, {{"frobnicate", "1"}}),
                           doctest::Contains("has no setting 'frobnicate'"), InvalidArgument);
    }
    CHECK_THROWS_WITH_AS(r.create("shvrr"), doctest::Contains("unknown descriptor 'shvrr'"), InvalidArgument);
  }

  TEST_CASE("a composed Reeb-graph variant registers in one call and runs through the registry") {
    DescriptorRegistry r = builtin_descriptors();
    register_descriptor<builtin_test::MuSrg>(
        r, "mu-srg", "SRG of mu_N", {"levels"}, [](const DescriptorSettings& s) {
          SpectralReebGraphOptions o;
          o.levels = static_cast<Index>(
              setting_number("mu-srg", s, "levels", 16, {.lo = 1, .hi = 1000, .integer = true}));
          return builtin_test::MuSrg(o);
        });
    const AnyDescriptor d = r.create("mu-srg", {{"levels", "12"}});
    CHECK(d.name() == "mu-srg");
    // The variant's own parameters(): its policies appear in the key, so caches never mix them up.
    CHECK(d.parameters().find("K=12") != std::string::npos);
    CHECK(d.parameters().find(";f=") != std::string::npos);
    CHECK(d.parameters().find("matcher=all-pairs") != std::string::npos);
    const EigenMesh a = test::icosphere(2), b = test::torus(24, 12);
    const auto va = d.extract(a), vb = d.extract(b);
    CHECK(d.dissimilarity(va, vb) > 0.0);
    std::stringstream ss;
    d.write(ss, va);
    CHECK(d.dissimilarity(d.read(ss), vb) == d.dissimilarity(va, vb));
    CHECK_THROWS_AS(r.create("mu-srg", {{"levels", "0"}}), InvalidArgument);
    CHECK_THROWS_AS(r.create("mu-srg", {{"prune", "0"}}), InvalidArgument);
  }

  TEST_CASE("a variant without write/read gets a derived serialisation of its Reeb graphs") {
    DescriptorRegistry r;
    register_descriptor<builtin_test::BareAmrg>(
        r, "bare-amrg", "", {}, [](const DescriptorSettings&) { return builtin_test::BareAmrg{}; });
    const AnyDescriptor d = r.create("bare-amrg");
    CHECK(d.parameters() == "bare-amrg");
    const auto va = d.extract(test::torus(24, 12)), vb = d.extract(test::icosphere(2));
    std::stringstream ss;
    d.write(ss, va);
    const auto back = d.read(ss);
    CHECK(d.dissimilarity(back, vb) == d.dissimilarity(va, vb));
    CHECK(d.dissimilarity(back, va) == doctest::Approx(0.0).epsilon(1e-12));
    std::stringstream shvr;  // a value of another descriptor is refused, never misread
    const AnyDescriptor other = builtin_descriptors().create("amrg");
    other.write(shvr, other.extract(test::icosphere(2)));
    CHECK_THROWS_AS(d.read(shvr), IoError);
  }

  TEST_CASE(
      "every aMRG and SRG --set key: a default value is the default, another shows, a bad one is refused") {
    const DescriptorRegistry r = builtin_descriptors();
    const EigenMesh a = test::humanoid(0.05), b = test::spider(0.05);
    for (const auto& [name, keys] :
         {std::pair{"amrg", &builtin_test::amrg_keys}, std::pair{"srg", &builtin_test::srg_keys}}) {
      const AnyDescriptor base = r.create(name);
      const auto va = base.extract(a), vb = base.extract(b);
      const std::string base_bytes = builtin_test::bytes(base, va);
      const double base_d = base.dissimilarity(va, vb);
      for (const auto& k : builtin_test::key_cases(*keys)) {
        INFO(name << " " << k.key);
        // The default as typed: the same parameters (cache key), bytes and dissimilarity.
        const AnyDescriptor same = r.create(name, {{k.key, k.at_default}});
        CHECK(same.parameters() == base.parameters());
        const auto sa = same.extract(a);
        CHECK(builtin_test::bytes(same, sa) == base_bytes);
        CHECK(same.dissimilarity(sa, same.extract(b)) == base_d);
        // Another value reaches the descriptor (its parameters show it).
        const AnyDescriptor other = r.create(name, {{k.key, k.other}});
        INFO(other.parameters());
        CHECK(other.parameters() != base.parameters());
        CHECK(other.parameters().find(k.shown) != std::string::npos);
        // A bad value names the descriptor and the key.
        const std::string want = k.key + "='";
        CHECK_THROWS_WITH_AS(r.create(name, {{k.key, k.bad}}), doctest::Contains(want.c_str()),
                             InvalidArgument);
        CHECK_THROWS_WITH_AS(r.create(name, {{k.key, k.bad}}), doctest::Contains(name), InvalidArgument);
      }
    }
  }

  TEST_CASE("aMRG settings: ranges in the messages, orientation changes values, all-zero weights refused") {
    const DescriptorRegistry r = builtin_descriptors();
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"scored", "0,3"}}), doctest::Contains("resolutions in [0, 1]"),
                         InvalidArgument);
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"resolution", "3"}, {"scored", "4"}}),
                         doctest::Contains("resolutions in [0, 3]"), InvalidArgument);
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"scored", "1,1"}}), doctest::Contains("twice"), InvalidArgument);
    // The key's range is the builder's (AmrgOptions::resolution, [0, 10]), so the key names the error.
    CHECK_NOTHROW(r.create("amrg", {{"resolution", "10"}}));
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"resolution", "11"}}), doctest::Contains("resolution"),
                         InvalidArgument);
    CHECK_THROWS_AS(r.create("amrg", {{"scored", ""}}), InvalidArgument);
    CHECK_THROWS_AS(r.create("amrg", {{"scored", "0,"}}), InvalidArgument);
    CHECK(r.create("amrg", {{"scored", "all"}}).parameters() == r.create("amrg").parameters());
    CHECK(r.create("amrg", {{"resolution", "2"}, {"scored", "2,0"}}).parameters().find("S=0,2;") !=
          std::string::npos);
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"orientation", "-1"}}), doctest::Contains("must be in [0, 1000]"),
                         InvalidArgument);
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"w", "2"}}), doctest::Contains("must be in [0, 1]"),
                         InvalidArgument);
    CHECK_THROWS_WITH_AS(r.create("amrg", {{"hilaga", "0"},
                                           {"volume", "0"},
                                           {"cord_length", "0"},
                                           {"cord_angle_1", "0"},
                                           {"cord_angle_2", "0"},
                                           {"curvature", "0"}}),
                         doctest::Contains("must not all be 0"), InvalidArgument);
    // The orientation histogram is stored only when weighted, and then counts.
    const AnyDescriptor base = r.create("amrg"), with = r.create("amrg", {{"orientation", "0.2"}});
    const EigenMesh a = test::humanoid(0.05), b = test::spider(0.05);
    const auto wa = with.extract(a), wb = with.extract(b);
    CHECK(builtin_test::bytes(with, wa).size() > builtin_test::bytes(base, base.extract(a)).size());
    CHECK(with.dissimilarity(wa, wb) != base.dissimilarity(base.extract(a), base.extract(b)));
    std::stringstream ss;
    with.write(ss, wa);
    CHECK(with.dissimilarity(with.read(ss), wb) == with.dissimilarity(wa, wb));
  }

  TEST_CASE("SRG settings: thresholds in [0, 1), feature weights scale the endpoint distance") {
    const DescriptorRegistry r = builtin_descriptors();
    CHECK_THROWS_WITH_AS(r.create("srg", {{"min_branch_area", "1"}}), doctest::Contains("must be in [0, 1)"),
                         InvalidArgument);
    CHECK_THROWS_WITH_AS(
        r.create("srg", {{"weight_area", "0"}, {"weight_node_path", "0"}, {"weight_centroid_path", "0"}}),
        doctest::Contains("must not all be 0"), InvalidArgument);
    const EigenMesh a = test::humanoid(0.05), b = test::spider(0.05);
    for (const char* matching : {"assignment", "all-pairs"}) {
      INFO(matching);
      const AnyDescriptor base = r.create("srg", {{"matching", matching}});
      const AnyDescriptor twice = r.create("srg", {{"matching", matching},
                                                   {"weight_area", "2"},
                                                   {"weight_node_path", "2"},
                                                   {"weight_centroid_path", "2"}});
      const AnyDescriptor area = r.create("srg", {{"matching", matching}, {"weight_area", "3"}});
      const auto va = base.extract(a), vb = base.extract(b);
      const double d = base.dissimilarity(va, vb);
      CHECK(d > 0);
      CHECK(twice.dissimilarity(va, vb) == 2 * d);  // ||2 x|| = 2 ||x||, exactly
      CHECK(area.dissimilarity(va, vb) != d);
      CHECK(builtin_test::bytes(area, va) == builtin_test::bytes(base, va));  // weights act in the matcher
    }
  }

  TEST_CASE("aMRG normalization=fixed: a reference mu_lo < mu_hi, in the parameters; refused alone or bad") {
    const DescriptorRegistry r = builtin_descriptors();
    const AnyDescriptor fixed =
        r.create("amrg", {{"normalization", "fixed"}, {"mu_lo", "0.4"}, {"mu_hi", "1"}});
    CHECK(fixed.parameters().find("norm=3;mu_ref=0.40000000000000002,1;") != std::string::npos);
    CHECK(fixed.parameters() !=
          r.create("amrg", {{"normalization", "fixed"}, {"mu_lo", "0.4"}, {"mu_hi", "1.1"}}).parameters());
    const EigenMesh a = test::humanoid(0.05), b = test::spider(0.05);
    const auto fa = fixed.extract(a);
    CHECK(fixed.dissimilarity(fa, fa) == 0.0);
    CHECK(fixed.dissimilarity(fa, fixed.extract(b)) > 0.0);
    for (const auto& [settings, needle] : std::vector<std::pair<DescriptorSettings, std::string>>{
             {{{"normalization", "fixed"}}, "mu_lo"},
             {{{"normalization", "fixed"}, {"mu_lo", "0.4"}}, "mu_hi"},
             {{{"normalization", "fixed"}, {"mu_hi", "0.4"}}, "mu_lo"},
             {{{"normalization", "fixed"}, {"mu_lo", "0.4"}, {"mu_hi", "0.4"}}, "mu_hi='0.4' must exceed"},
             {{{"normalization", "fixed"}, {"mu_lo", "nan"}, {"mu_hi", "1"}}, "mu_lo='nan'"},
             {{{"normalization", "fixed"}, {"mu_lo", "0"}, {"mu_hi", "inf"}}, "mu_hi='inf'"},
             {{{"mu_lo", "0.4"}, {"mu_hi", "1"}}, "mu_lo applies to normalization=fixed only"},
             {{{"normalization", "hilaga"}, {"mu_hi", "1"}}, "mu_hi applies to normalization=fixed only"},
             {{{"normalization", "none"}}, "normalization='none'"}}) {
      INFO(needle);
      CHECK_THROWS_WITH_AS(r.create("amrg", settings), doctest::Contains(needle.c_str()), InvalidArgument);
    }
  }

  TEST_CASE("aMRG min_leaf_area: a share of the area in [0, 1), default 0.003, in the parameters when on") {
    const DescriptorRegistry r = builtin_descriptors();
    CHECK(r.create("amrg", {{"min_leaf_area", "0.001"}}).parameters().find(";leaf=0.001") !=
          std::string::npos);
    CHECK(r.create("amrg", {{"min_leaf_area", "0.003"}}).parameters() == r.create("amrg", {}).parameters());
    CHECK(r.create("amrg", {{"min_leaf_area", "0"}}).parameters().find(";leaf=") == std::string::npos);
    for (const char* v : {"1", "-0.1", "nan", "inf", "x"}) {
      INFO(v);
      CHECK_THROWS_WITH_AS(r.create("amrg", {{"min_leaf_area", v}}), doctest::Contains("min_leaf_area"),
                           InvalidArgument);
    }
  }
}
