// SPDX-License-Identifier: MPL-2.0
// find_transitions on toy walks (extent descriptor), and between two synthetic walks (descry::synth)
// found with a real descriptor (SHvr), checked against the ground truth of known vertex correspondence.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <descry/descriptor/extent.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/sequence/transitions.hpp>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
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
    const Eigen::MatrixXd S =
        similarity_matrix(d, std::span<const Eigen::Vector3d>(a), std::span<const Eigen::Vector3d>(b));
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
    const Eigen::MatrixXd Saa =
        BoxFilter{3}.apply(self_similarity_matrix(d, std::span<const Eigen::Vector3d>(a)));
    const auto loop = find_transitions(Saa, {.margin = 3, .exclude_band = 5});
    REQUIRE(loop.size() == 1);
    CHECK(std::abs(loop[0].i - loop[0].j) % 20 == 0);
    CHECK_THROWS_AS(find_transitions(St, {.count = 0}), InvalidArgument);
    CHECK(find_transitions(St, {.margin = 25}).empty());
  }

  TEST_CASE("the best transition between a walk and a later part of it is at the matching phase") {
    const synth::PersonModel model = synth::make_person_model(synth::person(0), {.vertices = 300});
    const synth::Sequence walk = synth::make_sequence(model, "walk", {.frames = 64});
    // A: frames 0..39; B: frames 17..56 of the same walk, so B(j) is A(j + 17) and the gait
    // phases of A and B match on the diagonals i - j = 17 (mod the gait period).
    const int n = 40, shift = 17;
    const AnyDescriptor d = builtin_descriptors().create("shvr", {{"grid", "48"}});
    std::vector<AnyDescriptorValue> all;
    for (const auto& f : walk.frames) all.push_back(d.extract(f));
    const std::vector<AnyDescriptorValue> a(all.begin(), all.begin() + n),
        b(all.begin() + shift, all.begin() + shift + n);
    const Eigen::MatrixXd S = BoxFilter{3}.apply(
        similarity_matrix(d, std::span<const AnyDescriptorValue>(a), std::span<const AnyDescriptorValue>(b)));
    const auto t = find_transitions(S, {.count = 3, .margin = 3, .min_separation = 6});
    REQUIRE(t.size() == 3);
    // Ground truth between A's and B's frames (vertex correspondence), time-filtered the same way.
    const std::vector<VertexMatrix> va(walk.corresponded.begin(), walk.corresponded.begin() + n),
        vb(walk.corresponded.begin() + shift, walk.corresponded.begin() + shift + n);
    const Eigen::MatrixXd G = BoxFilter{3}.apply(synth::ground_truth_matrix(va, vb));
    std::vector<double> sorted(G.data(), G.data() + G.size());
    std::sort(sorted.begin(), sorted.end());
    const double q05 = sorted[sorted.size() / 20];
    for (const auto& x : t) {
      CAPTURE(x.i);
      CAPTURE(x.j);
      CAPTURE(G(x.i, x.j));
      CAPTURE(q05);
      // The chosen cut is among the 5% best-matching frame pairs of the ground truth.
      CHECK(G(x.i, x.j) <= q05);
    }
    // The identical frames (i = j + 17) are a perfect transition: S is 0 there.
    CHECK(S(shift + 5, 5) < 1e-12);
    CHECK(t[0].cost < 1e-12);
    CHECK(t[0].i - t[0].j == shift);
  }
}
