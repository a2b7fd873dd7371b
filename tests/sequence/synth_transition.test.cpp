// SPDX-License-Identifier: MPL-2.0
// Transitions between two synthetic walks (descry::synth), found with a real descriptor (SHvr)
// and checked against the ground truth of known vertex correspondence.
#include <doctest/doctest.h>

#include <descry/descriptor/registry.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/sequence/transitions.hpp>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>

#include <algorithm>
#include <vector>

using namespace descry;

TEST_SUITE("sequence") {
  TEST_CASE("the best transition between a walk and a later part of it is at the matching phase") {
    const synth::PersonModel model = synth::make_person_model(synth::person(0), {.vertices = 300});
    const synth::Sequence walk = synth::make_sequence(model, "walk", {.frames = 64});
    // A: frames 0..39; B: frames 17..56 of the same walk, so B(j) is A(j + 17) and the gait
    // phases of A and B match on the diagonals i - j = 17 (mod the gait period).
    const int n = 40, shift = 17;
    const AnyDescriptor d = builtin_descriptors().create("shvr", {{"grid", "48"}});
    std::vector<AnyDescriptorValue> all;
    for (const auto& f : walk.frames) all.push_back(d.extract(f));
    const std::vector<AnyDescriptorValue> a(all.begin(), all.begin() + n), b(all.begin() + shift, all.begin() + shift + n);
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
