// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <descry/sequence/descriptor_cache.hpp>
#include <descry/sequence/sequence.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/descriptors.hpp"
#include "support/meshes.hpp"
#include "support/sequences.hpp"
#include "support/temp_dir.hpp"

using namespace descry;
using namespace descry::test;

namespace {
// A cache probe: the value is a vector of doubles derived from the vertex count; counts extractions.
struct CacheProbe {
  using Value = std::vector<double>;
  std::atomic<int>* calls = nullptr;
  static std::string name() { return "cache-probe"; }
  std::string parameters() const { return "p1"; }
  Value extract(const EigenMesh& m) const {
    if (calls) ++*calls;
    return Value(64, static_cast<double>(m.V.rows()));
  }
  double dissimilarity(const Value& a, const Value& b) const { return std::abs(a[0] - b[0]); }
  void write(std::ostream& os, const Value& a) const {
    const auto n = static_cast<std::uint32_t>(a.size());
    os.write(reinterpret_cast<const char*>(&n), sizeof n);
    os.write(reinterpret_cast<const char*>(a.data()), static_cast<std::streamsize>(n * sizeof(double)));
  }
  Value read(std::istream& is) const {
    std::uint32_t n = 0;
    if (!is.read(reinterpret_cast<char*>(&n), sizeof n) || n != 64)
      throw IoError("<cache>", "", "bad length");
    Value a(n);
    if (!is.read(reinterpret_cast<char*>(a.data()), static_cast<std::streamsize>(n * sizeof(double))))
      throw IoError("<cache>", "", "short");
    return a;
  }
};

std::filesystem::path frame_file(const std::filesystem::path& dir, int k) {
  const auto p = dir / ("frame_" + std::to_string(k) + ".off");
  std::ofstream(p) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 " << k << "\n3 0 1 2\n";
  return p;
}
std::string slurp(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("descriptor cache: two processes writing the same entries leave whole, readable entries") {
  const auto dir = test::scratch_dir() / "cache_concurrent";
  std::filesystem::create_directories(dir / "frames");
  std::vector<std::filesystem::path> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(frame_file(dir / "frames", k));
  const CacheProbe d;
  const DescriptorCache cache(dir / "cache");
  // Both processes store every entry many times over; values are identical, so any whole
  // file is correct and a torn one would fail the checksum or the read.
  auto hammer = [&] {
    for (int round = 0; round < 150; ++round)
      for (const auto& f : frames) cache.store(d, f, CacheProbe::Value(64, 3.0));
  };
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    try {
      hammer();
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  hammer();
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  for (const auto& f : frames) {
    const auto v = cache.load(d, f);
    REQUIRE(v.has_value());
    CHECK(*v == CacheProbe::Value(64, 3.0));
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "cache")) {
    CHECK(e.path().extension() == ".dsc");  // no temporary left behind
    ++files;
  }
  CHECK(files == frames.size());
}

TEST_CASE("descriptor cache: a corrupt entry is recomputed and replaced, never misread") {
  const auto dir = test::scratch_dir() / "cache_corrupt";
  std::filesystem::create_directories(dir);
  const auto mesh = frame_file(dir, 7);
  std::atomic<int> calls{0};
  const CacheProbe d{&calls};
  const DescriptorCache cache(dir / "cache");
  const EigenMesh m = [] {
    EigenMesh t;
    t.V = Eigen::MatrixXd::Zero(3, 3);
    t.F.resize(1, 3);
    t.F << 0, 1, 2;
    return t;
  }();
  const auto compute = [&] { return d.extract(m); };
  const CacheProbe::Value good = cache.get_or_compute(d, mesh, compute);
  CHECK(calls == 1);
  const auto entry = cache.entry_path(d, mesh);
  const std::string whole = slurp(entry);
  REQUIRE(whole.size() > 100);
  // Each kind of damage: truncated, a flipped value byte (checksum), a wrong key, garbage, empty.
  std::vector<std::string> damaged = {whole.substr(0, whole.size() / 2), whole, whole,
                                      std::string(whole.size(), 'x'), ""};
  damaged[1][whole.size() - 20] ^= 0x40;
  damaged[2][20] ^= 0x01;
  int expected_calls = 1;
  for (const auto& bytes : damaged) {
    write_file_atomically(entry, bytes);
    CHECK(!cache.load(d, mesh).has_value());
    CHECK(cache.get_or_compute(d, mesh, compute) == good);  // recomputed
    CHECK(calls == ++expected_calls);
    CHECK(slurp(entry) == whole);                           // and replaced by a good entry
    CHECK(cache.get_or_compute(d, mesh, compute) == good);  // now a hit
    CHECK(calls == expected_calls);
  }
}

TEST_SUITE("sequence") {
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
    std::filesystem::last_write_time(
        seq.frame(3), std::filesystem::last_write_time(seq.frame(3)) + std::chrono::seconds(5));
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
}
