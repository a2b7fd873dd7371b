// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/descriptor/registry.hpp>
#include <descry/sequence/descriptor_cache.hpp>
#include <descry/sequence/keyframes.hpp>
#include <descry/sequence/query.hpp>
#include <descry/sequence/sequence.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/sequence/transitions.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include "support/meshes.hpp"

using namespace descry;

namespace {
// A test descriptor: the height of the vertex centroid; counts its extractions.
struct CentroidHeight {
  using Value = double;
  std::atomic<int>* calls = nullptr;
  static std::string name() { return "centroid-height"; }
  std::string parameters() const { return "v1"; }
  Value extract(const EigenMesh& m) const {
    if (calls) ++*calls;
    return m.V.col(2).mean();
  }
  double dissimilarity(Value a, Value b) const { return std::abs(a - b); }
  void write(std::ostream& os, const Value& a) const { os.write(reinterpret_cast<const char*>(&a), sizeof a); }
  Value read(std::istream& is) const {
    Value a;
    if (!is.read(reinterpret_cast<char*>(&a), sizeof a)) throw IoError("<stream>", "", "short");
    return a;
  }
};
static_assert(Descriptor<CentroidHeight>);
static_assert(RuntimeDescriptor<CentroidHeight>);
static_assert(Descriptor<ExtentDescriptor>);

void write_off(const std::filesystem::path& p, const EigenMesh& m) {
  std::ofstream os(p);
  os.precision(17);
  os << "OFF\n" << m.V.rows() << " " << m.F.rows() << " 0\n";
  for (int v = 0; v < m.V.rows(); ++v) os << m.V(v, 0) << " " << m.V(v, 1) << " " << m.V(v, 2) << "\n";
  for (int f = 0; f < m.F.rows(); ++f) os << "3 " << m.F(f, 0) << " " << m.F(f, 1) << " " << m.F(f, 2) << "\n";
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("descry_test_sequence_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A toy "walk": an ellipsoid whose x radius and height oscillate with the gait phase, so the
// extent descriptor (height, max and mean horizontal radius) is a one-to-one function of it.
EigenMesh toy_frame(double phase) {
  EigenMesh m = test::icosphere(1);
  const double ax = 1.2 + 0.4 * std::sin(phase), az = 1.0 + 0.3 * std::cos(phase);
  m.V.col(0) *= ax;
  m.V.col(1) *= 0.5;
  m.V.col(2) *= az;
  return m;
}
}  // namespace

TEST_SUITE("sequence") {
  TEST_CASE("natural frame order and list_frames") {
    CHECK(natural_less("frame_2.off", "frame_10.off"));
    CHECK(!natural_less("frame_10.off", "frame_2.off"));
    CHECK(natural_less("frame_0009.off", "frame_0010.off"));
    CHECK(natural_less("a", "b"));
    CHECK(!natural_less("a", "a"));
    const auto dir = fresh_dir("list");
    for (const char* n : {"f10.off", "f2.OFF", "f1.off", "notes.txt", "sequence.json"}) std::ofstream(dir / n) << "x";
    const auto frames = list_frames(dir);
    REQUIRE(frames.size() == 3);
    CHECK(frames[0].filename() == "f1.off");
    CHECK(frames[1].filename() == "f2.OFF");
    CHECK(frames[2].filename() == "f10.off");
    CHECK_THROWS_AS(list_frames(dir / "missing"), IoError);
    CHECK_THROWS_AS(list_frames(fresh_dir("empty")), IoError);
  }
  TEST_CASE("similarity matrices: values, symmetry, threads agree, errors name the pair") {
    const std::vector<double> p = {0, 1, 3, 7, 2}, q = {1, 5};
    const CentroidHeight d;
    const Eigen::MatrixXd S = self_similarity_matrix(d, std::span<const double>(p), {.threads = 3});
    CHECK(S.rows() == 5);
    CHECK((S - S.transpose()).cwiseAbs().maxCoeff() == 0);
    CHECK(S(1, 3) == 6);
    CHECK(S.diagonal().sum() == 0);
    const Eigen::MatrixXd C = similarity_matrix(d, std::span<const double>(p), std::span<const double>(q), {.threads = 1});
    CHECK(C.rows() == 5);
    CHECK(C.cols() == 2);
    CHECK(C(3, 1) == 2);
    // Same as the full (non-symmetric) evaluation of P against itself.
    const Eigen::MatrixXd F = similarity_matrix(d, std::span<const double>(p), std::span<const double>(p));
    CHECK(F == S);
    // Progress reaches (rows, rows).
    std::size_t last = 0;
    self_similarity_matrix(d, std::span<const double>(p), {.threads = 2, .progress = [&](std::size_t k, std::size_t n) {
                             CHECK(n == 5);
                             last = std::max(last, k);
                           }});
    CHECK(last == 5);
    auto bad = [](Eigen::Index i, Eigen::Index j) { return i == 2 && j == 3 ? -1.0 : 0.0; };
    CHECK_THROWS_WITH_AS(pairwise_matrix(4, 4, bad, false), doctest::Contains("(2, 3)"), NumericalError);
  }
  TEST_CASE("descriptors of a folder sequence, and the disk cache: hit, miss, invalidation") {
    const auto dir = fresh_dir("frames");
    for (int k = 0; k < 6; ++k) {
      EigenMesh m = test::tetrahedron();
      m.V.col(2).array() += 0.5 * k;
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.off", k);
      write_off(dir / name, m);
    }
    const Sequence seq = Sequence::from_folder(dir);
    CHECK(seq.size() == 6);
    CHECK(seq.name() == "descry_test_sequence_frames");
    std::atomic<int> calls{0};
    const CentroidHeight d{&calls};
    const double base = test::tetrahedron().V.col(2).mean();
    DescriptorCache cache(fresh_dir("cache"));
    const auto v1 = seq.descriptors(d, {.threads = 2, .cache = &cache});
    REQUIRE(v1.size() == 6);
    for (int k = 0; k < 6; ++k) CHECK(v1[static_cast<std::size_t>(k)] == doctest::Approx(base + 0.5 * k));
    CHECK(calls == 6);
    CHECK(cache.stats().misses == 6);
    CHECK(cache.stats().stores == 6);
    const auto v2 = seq.descriptors(d, {.cache = &cache});
    CHECK(calls == 6);  // all hits
    CHECK(cache.stats().hits == 6);
    CHECK(v2 == v1);
    // Changing a mesh (size and mtime) invalidates its entry only.
    EigenMesh m = test::tetrahedron();
    m.V.col(2).array() += 100.0;
    write_off(seq.frame(3), m);
    std::filesystem::last_write_time(seq.frame(3), std::filesystem::last_write_time(seq.frame(3)) + std::chrono::seconds(5));
    const auto v3 = seq.descriptors(d, {.cache = &cache});
    CHECK(calls == 7);
    CHECK(v3[3] == doctest::Approx(base + 100));
    // Other parameters: a different entry.
    struct Other : CentroidHeight {
      std::string parameters() const { return "v2"; }
    };
    CHECK(cache.entry_path(Other{}, seq.frame(0)) != cache.entry_path(d, seq.frame(0)));
    CHECK(!cache.load(Other{}, seq.frame(0)).has_value());
    // A corrupted cache file is a miss, not an error.
    {
      std::ofstream os(cache.entry_path(d, seq.frame(1)), std::ios::binary | std::ios::in);
      os.seekp(20);
      os.write("garbage!", 8);
    }
    CHECK(!cache.load(d, seq.frame(1)).has_value());
    const auto v4 = seq.descriptors(d, {.cache = &cache});
    CHECK(calls == 8);
    CHECK(v4[1] == doctest::Approx(v1[1]));
    // Loading errors carry the file name.
    std::ofstream(dir / "frame_9999.off") << "OFF\n3 1 0\n0 0 0\n";
    CHECK_THROWS_AS(Sequence::from_folder(dir).descriptors(d), IoError);
  }
  TEST_CASE("registry: built-in names, type-erased values, unknown names list the valid ones") {
    DescriptorRegistry reg = builtin_descriptors();
    CHECK(reg.contains("extent"));
    reg.add("centroid-height", [](const DescriptorSettings& s) {
      check_settings("centroid-height", s, {});
      return AnyDescriptor(CentroidHeight{});
    });
    const AnyDescriptor d = reg.create("centroid-height");
    CHECK(d.name() == "centroid-height");
    CHECK(d.target<CentroidHeight>() != nullptr);
    CHECK(d.target<ExtentDescriptor>() == nullptr);
    EigenMesh a = test::tetrahedron(), b = a;
    b.V.col(2).array() += 2;
    CHECK(d.dissimilarity(d.extract(a), d.extract(b)) == doctest::Approx(2));
    std::stringstream ss;
    d.write(ss, d.extract(b));
    CHECK(d.dissimilarity(d.read(ss), d.extract(a)) == doctest::Approx(2));
    const AnyDescriptor e = reg.create("extent");
    CHECK_THROWS_AS(d.dissimilarity(d.extract(a), e.extract(a)), InvalidArgument);
    CHECK_THROWS_WITH_AS(reg.create("nope"), doctest::Contains("centroid-height, extent"), InvalidArgument);
    CHECK_THROWS_WITH_AS(reg.create("extent", {{"bins", "3"}}), doctest::Contains("no setting 'bins'"), InvalidArgument);
    // The type-erased descriptor drives the same generic code.
    const std::vector<AnyDescriptorValue> vals = {e.extract(a), e.extract(b)};
    const Eigen::MatrixXd S = self_similarity_matrix(e, std::span<const AnyDescriptorValue>(vals));
    CHECK(S(0, 1) == doctest::Approx(0.0));  // translation invariant
  }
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
  TEST_CASE("transitions between two toy walks are found at the matching phase") {
    // A: phase 2 pi i / 20; B starts 7 frames later in the gait cycle. B(j) matches A(j + 7).
    const int n = 40, shift = 7;
    const auto tau = 2 * std::numbers::pi / 20;
    const ExtentDescriptor d;
    std::vector<Eigen::Vector3d> a, b;
    for (int k = 0; k < n; ++k) {
      a.push_back(d.extract(toy_frame(tau * k)));
      b.push_back(d.extract(toy_frame(tau * (k + shift) + 0.05)));  // slightly off-phase: no exact tie
    }
    const Eigen::MatrixXd S = similarity_matrix(d, std::span<const Eigen::Vector3d>(a), std::span<const Eigen::Vector3d>(b));
    const Eigen::MatrixXd St = BoxFilter{3}.apply(S);
    const auto t = find_transitions(St, {.count = 3, .margin = 3, .min_separation = 5});
    REQUIRE(t.size() == 3);
    for (const auto& x : t) {
      CAPTURE(x.i);
      CAPTURE(x.j);
      CHECK(((x.i - x.j - shift) % 20 + 20) % 20 == 0);
      CHECK(x.cost < 0.05);
    }
    CHECK(t[0].cost <= t[1].cost);
    // Restricting A's window moves the answer into it.
    const auto r = find_transitions(St, {.a_begin = 10, .a_end = 15});
    REQUIRE(r.size() == 1);
    CHECK(r[0].i >= 10);
    CHECK(r[0].i < 15);
    CHECK(((r[0].i - r[0].j - shift) % 20 + 20) % 20 == 0);
    // Self-transitions (loops) outside the trivial band: one period apart.
    const Eigen::MatrixXd Saa = BoxFilter{3}.apply(
        self_similarity_matrix(d, std::span<const Eigen::Vector3d>(a)));
    const auto loop = find_transitions(Saa, {.margin = 3, .exclude_band = 5});
    REQUIRE(loop.size() == 1);
    CHECK(std::abs(loop[0].i - loop[0].j) % 20 == 0);
    CHECK_THROWS_AS(find_transitions(St, {.count = 0}), InvalidArgument);
    CHECK(find_transitions(St, {.margin = 25}).empty());
  }
  TEST_CASE("query: local minima below the threshold, best first, separated") {
    Eigen::VectorXd c(9);
    c << 0.5, 0.1, 0.6, 0.9, 0.05, 0.7, 0.3, 0.2, 0.25;
    QueryResult r = query_matches(c, {.threshold = 0.25, .normalise = false});
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});
    r = query_matches(c, {.threshold = 0.25 / 0.9});  // normalised by the maximum 0.9
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});
    CHECK(r.curve(3) == doctest::Approx(1.0));
    r = query_matches(c, {.threshold = 1.0, .normalise = false, .min_separation = 4});
    CHECK(r.matches == std::vector<Eigen::Index>{4});  // 1 and 7 are within 4 frames of 4
    r = query_matches(c, {.threshold = 1.0, .normalise = false, .min_separation = 3});
    CHECK(r.matches == std::vector<Eigen::Index>{4, 1, 7});  // 0 and 8 are not minima
    CHECK_THROWS_AS(query_matches(Eigen::VectorXd()), InvalidArgument);
  }
  TEST_CASE("key-frames: exact on piecewise-constant sequences; rate-distortion decreases") {
    // Three poses held for 4, 3 and 5 frames: D = |pose_i - pose_j|.
    std::vector<double> pose;
    for (int k = 0; k < 4; ++k) pose.push_back(0);
    for (int k = 0; k < 3; ++k) pose.push_back(5);
    for (int k = 0; k < 5; ++k) pose.push_back(2);
    const Eigen::MatrixXd D = self_similarity_matrix(CentroidHeight{}, std::span<const double>(pose));
    const KeyframeResult r = select_keyframes(D);
    CHECK(r.keyframes.size() == 3);  // the knee
    CHECK(r.segment_begin == std::vector<Eigen::Index>{0, 4, 7});
    CHECK(r.distortion == 0);
    CHECK(r.rd_distortion.front() > r.rd_distortion[1]);
    for (std::size_t k = 1; k < r.rd_distortion.size(); ++k) CHECK(r.rd_distortion[k] <= r.rd_distortion[k - 1] + 1e-15);
    // K = 1: the medoid of everything is a '2' frame (sum |.-2| = 4*2 + 3*3 = 17 is least).
    const KeyframeResult one = select_keyframes(D, {.count = 1});
    CHECK(one.keyframes.size() == 1);
    CHECK(pose[static_cast<std::size_t>(one.keyframes[0])] == 2);
    CHECK(one.distortion == doctest::Approx(17.0 / 12));
    // K = 2: best split merges the shortest costly segment: {0000 555} | {22222} costs 3*5=15 vs
    // {0000} | {555 22222} costs 3*3 = 9 -> the second.
    const KeyframeResult two = select_keyframes(D, {.count = 2});
    CHECK(two.segment_begin == std::vector<Eigen::Index>{0, 4});
    CHECK(two.distortion == doctest::Approx(9.0 / 12));
    CHECK(select_keyframes(D, {.max_distortion = 0.8}).keyframes.size() == 2);
    CHECK(select_keyframes(D, {.lambda = 100}).keyframes.size() == 1);
    // Segment length limit forces at least ceil(12 / 4) = 3 segments.
    CHECK(select_keyframes(D, {.count = 3, .max_segment_length = 5}).keyframes.size() == 3);
    CHECK_THROWS_AS(select_keyframes(D, {.count = 2, .max_segment_length = 5}), InvalidArgument);
    CHECK_THROWS_AS(select_keyframes(Eigen::MatrixXd::Ones(2, 3)), InvalidArgument);
  }
}
