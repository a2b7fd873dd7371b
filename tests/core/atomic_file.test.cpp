// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/atomic_file.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "support/temp_dir.hpp"

using namespace descry;

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}
std::size_t entries(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST_CASE("atomic file: the target appears only on commit, whole; an abandoned write leaves the old file") {
  const auto dir = test::scratch_dir() / "atomic";
  std::filesystem::create_directories(dir);
  const auto target = dir / "out.txt";
  write_file_atomically(target, "old contents\n");
  CHECK(slurp(target) == "old contents\n");
  {
    AtomicFile f(target);
    f.stream() << "new, half written";
    CHECK(slurp(target) == "old contents\n");  // not yet visible
    CHECK(entries(dir) == 2);                  // the target and the temporary
    // No commit: as if an exception had left the scope.
  }
  CHECK(slurp(target) == "old contents\n");
  CHECK(entries(dir) == 1);  // temporary removed
  try {
    AtomicFile f(target);
    f.stream() << "partial";
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  CHECK(slurp(target) == "old contents\n");
  {
    AtomicFile f(target);
    f.stream() << "new contents\n";
    f.commit();
  }
  CHECK(slurp(target) == "new contents\n");
  CHECK(entries(dir) == 1);
}

TEST_CASE("atomic file: an unwritable folder is an IoError naming the target") {
  CHECK_THROWS_WITH_AS(AtomicFile(test::scratch_dir() / "no" / "such" / "dir" / "x.npy"),
                       doctest::Contains("x.npy"), IoError);
  CHECK_THROWS_AS(write_file_atomically(test::scratch_dir() / "missing-dir" / "y", "z"), IoError);
}
