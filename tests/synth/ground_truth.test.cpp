// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/sequence/roc.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>
#include <limits>
#include <vector>

#include "support/synth_models.hpp"

using namespace descry;
using namespace descry::synth;
using namespace descry::test;

TEST_SUITE("synth") {
  TEST_CASE("ground truth: zero diagonal, symmetric, invariant to a vertical rotation of the sequence") {
    const PersonModel& m = model(2);
    const Sequence s = make_sequence(m, "walk-turn-left", {.frames = 8});
    const Eigen::MatrixXd D = ground_truth_matrix(s.corresponded);
    CHECK(D.diagonal().cwiseAbs().maxCoeff() == 0.0);
    CHECK((D - D.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(D.maxCoeff() > 0.01);
    // Rotating and moving every frame of the sequence (by the same or by different rigid
    // motions about the vertical) changes nothing.
    std::vector<VertexMatrix> turned = s.corresponded;
    for (std::size_t f = 0; f < turned.size(); ++f) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7 + 0.3 * f, Vector3::UnitZ()).toRotationMatrix();
      turned[f] = (turned[f] * R.transpose()).rowwise() + Eigen::RowVector3d(1.0 * f, -2.0, 0.5);
    }
    const Eigen::MatrixXd D2 = ground_truth_matrix(turned);
    CHECK((D - D2).cwiseAbs().maxCoeff() < 1e-9);
    // A frame against itself rotated: 0; against a tilted copy: > 0 (only vertical rotations are free).
    const VertexMatrix tilted =
        s.corresponded[0] * Eigen::AngleAxisd(0.3, Vector3::UnitX()).toRotationMatrix().transpose();
    CHECK(ground_truth_distance(s.corresponded[0], turned[0]) < 1e-12);
    CHECK(ground_truth_distance(s.corresponded[0], tilted) > 0.05);
    CHECK_THROWS_AS(ground_truth_distance(s.corresponded[0], VertexMatrix(3, 3)), InvalidArgument);
  }

  TEST_CASE("ground truth of a translated copy is zero and of a known offset is exact") {
    VertexMatrix A(4, 3);
    A << 1, 0, 0, -1, 0, 0, 0, 1, 1, 0, -1, -1;
    VertexMatrix B = A;
    B(2, 2) += 0.4;  // one vertex moves up by 0.4; centroid moves up by 0.1
    // After centring: vertex 2 differs by 0.3, the others by 0.1 (vertically; no rotation helps).
    CHECK(ground_truth_distance(A, B) == doctest::Approx((0.1 * 3 + 0.3) / 4));
  }

  // The binary ground truth of the ROC is the ground-truth matrix through the sequence module's
  // eq. 11 filter, eq. 13 normalisation and eq. 14 threshold (synth keeps no copy of them).
  TEST_CASE("temporal ground truth: eq. 11 box, truncated and renormalised; thresholds") {
    Eigen::MatrixXd S(4, 4);
    S << 0, 1, 2, 3, 1, 0, 4, 5, 2, 4, 0, 6, 3, 5, 6, 0;
    const Eigen::MatrixXd T = BoxFilter{1}.apply(S);
    CHECK(T(1, 2) == doctest::Approx((S(0, 1) + S(1, 2) + S(2, 3)) / 3));
    CHECK(T(0, 1) == doctest::Approx((S(0, 1) + S(1, 2)) / 2));  // k = -1 falls outside
    CHECK(T(0, 3) == doctest::Approx(S(0, 3)));                  // only k = 0 fits
    CHECK(T.diagonal().cwiseAbs().maxCoeff() == 0.0);
    CHECK((BoxFilter{0}.apply(S) - S).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::MatrixXi B = classify_similar(normalise_dissimilarity(S, 6.0), 0.5).cast<int>();
    CHECK(B(0, 0) == 1);
    CHECK(B(0, 2) == 1);
    CHECK(B(1, 3) == 0);
    CHECK(classify_similar(BoxFilter{1}.apply(S), 2.6)(0, 1));
    CHECK(normalise_dissimilarity(S, 0.0).cwiseAbs().maxCoeff() == 0.0);
    CHECK_THROWS_AS(normalise_dissimilarity(S, -1.0), InvalidArgument);
    Eigen::MatrixXd bad = S;
    bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(BoxFilter{1}.apply(bad), InvalidArgument);
  }
}
