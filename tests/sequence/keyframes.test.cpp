// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/sequence/keyframes.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include "support/descriptors.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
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
    for (std::size_t k = 1; k < r.rd_distortion.size(); ++k)
      CHECK(r.rd_distortion[k] <= r.rd_distortion[k - 1] + 1e-15);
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
