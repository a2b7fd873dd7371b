// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/sequence/sequence.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include "support/descriptors.hpp"
#include "support/meshes.hpp"
#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("natural frame order and list_frames") {
    CHECK(natural_less("frame_2.off", "frame_10.off"));
    CHECK(!natural_less("frame_10.off", "frame_2.off"));
    CHECK(natural_less("frame_0009.off", "frame_0010.off"));
    CHECK(natural_less("a", "b"));
    CHECK(!natural_less("a", "a"));
    const auto dir = fresh_dir("list");
    for (const char* n : {"f10.off", "f2.OFF", "f1.off", "notes.txt", "sequence.json"})
      std::ofstream(dir / n) << "x";
    const auto frames = list_frames(dir);
    REQUIRE(frames.size() == 3);
    CHECK(frames[0].filename() == "f1.off");
    CHECK(frames[1].filename() == "f2.OFF");
    CHECK(frames[2].filename() == "f10.off");
    CHECK_THROWS_AS(list_frames(dir / "missing"), IoError);
    CHECK_THROWS_AS(list_frames(fresh_dir("empty")), IoError);
  }
}
