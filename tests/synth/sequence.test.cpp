// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <vector>
#include <descry/sequence/roc.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>

using namespace descry;
using namespace descry::synth;

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;  // ~30x slower: one person model serves every test
#else
constexpr bool sanitized = false;
#endif
// Small, coarse models keep the suite fast.
const PersonModel& model(int i) {
  if (sanitized) i = 1;
  static std::map<int, PersonModel> cache;
  auto it = cache.find(i);
  if (it == cache.end()) {
    PersonModelOptions o;
    o.vertices = 250;
    o.mesh.max_cell = 0.025;
    o.mesh.oversampling = 1;
    o.mesh.relax_iterations = 1;
    it = cache.emplace(i, make_person_model(person(i), o)).first;
  }
  return it->second;
}
}  // namespace

TEST_SUITE("synth") {
  TEST_CASE("corresponded frames: same vertices and faces, closed genus-0, on the ground") {
    for (int who : sanitized ? std::vector<int>{1} : std::vector<int>{1, 3}) {
      const PersonModel& m = model(who);
      const SurfaceTopology t0 = surface_topology(m.rest_mesh);
      REQUIRE(t0.is_sphere());
      for (auto motion : {"walk", "run", "faint", "vogue"}) {
        CAPTURE(who);
        CAPTURE(motion);
        const Sequence s = make_sequence(m, motion, {.frames = 6});
        REQUIRE(s.frames.size() == 6);
        CHECK(s.joints.size() == 6);
        for (const EigenMesh& f : s.frames) {
          CHECK(num_vertices(f) == num_vertices(m.rest_mesh));
          CHECK(f.F == m.rest_mesh.F);
          CHECK(f.V.allFinite());
          CHECK(f.V.col(2).minCoeff() > -1e-9);
          CHECK(f.V.col(2).minCoeff() < 0.1);
        }
        CHECK(surface_topology(s.frames[3]).is_sphere());
      }
    }
  }

  TEST_CASE("skinning weights: convex, and the rest pose reproduces the rest mesh") {
    const PersonModel& m = model(0);
    for (Index v = 0; v < num_vertices(m.rest_mesh); ++v) {
      CHECK(m.weights.weights.row(v).sum() == doctest::Approx(1.0));
      CHECK(m.weights.weights.row(v).minCoeff() >= 0.0);
    }
    const VertexMatrix V = skin(m.rest_mesh.V, m.weights, rest_to_pose(m.body.skeleton, m.body.rest_pose, m.body.rest_pose));
    CHECK((V - m.rest_mesh.V).cwiseAbs().maxCoeff() < 1e-12);
    // Hands follow the wrists: vertices mostly weighted to l_wrist move with it.
    const Sequence s = make_sequence(m, "shoot", {.frames = 10});
    const auto& J = s.joints[5];
    for (Index v = 0; v < num_vertices(m.rest_mesh); ++v)
      if (m.weights.joints(v, 0) == l_wrist && m.weights.weights(v, 0) > 0.95)
        CHECK((s.frames[5].V.row(v).transpose() - J[l_wrist]).norm() < 0.2 * m.body.person.height);
  }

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
    const VertexMatrix tilted = s.corresponded[0] * Eigen::AngleAxisd(0.3, Vector3::UnitX()).toRotationMatrix().transpose();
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

  TEST_CASE("temporal filter: eq. 11 box, truncated and renormalised; thresholds") {
    Eigen::MatrixXd S(4, 4);
    S << 0, 1, 2, 3, 1, 0, 4, 5, 2, 4, 0, 6, 3, 5, 6, 0;
    const Eigen::MatrixXd T = temporal_filter(S, 1);
    CHECK(T(1, 2) == doctest::Approx((S(0, 1) + S(1, 2) + S(2, 3)) / 3));
    CHECK(T(0, 1) == doctest::Approx((S(0, 1) + S(1, 2)) / 2));  // k = -1 falls outside
    CHECK(T(0, 3) == doctest::Approx(S(0, 3)));                  // only k = 0 fits
    CHECK(T.diagonal().cwiseAbs().maxCoeff() == 0.0);
    CHECK((temporal_filter(S, 0) - S).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::MatrixXi B = threshold_similar(normalize_by_max(S, 6.0), 0.5);
    CHECK(B(0, 0) == 1);
    CHECK(B(0, 2) == 1);
    CHECK(B(1, 3) == 0);
    CHECK(temporal_ground_truth(S, 1, 2.6)(0, 1) == 1);
    CHECK_THROWS_AS(temporal_filter(S, -1), InvalidArgument);
    // One implementation: these are the sequence module's eq. 11, 13 and 14.
    CHECK((temporal_filter(S, 2) - BoxFilter{2}.apply(S)).cwiseAbs().maxCoeff() == 0.0);
    CHECK((threshold_similar(S, 2.5) - classify_similar(S, 2.5).cast<int>()).cwiseAbs().maxCoeff() == 0);
    CHECK(normalize_by_max(S, 0.0).cwiseAbs().maxCoeff() == 0.0);
    CHECK_THROWS_AS(normalize_by_max(S, -1.0), InvalidArgument);
    Eigen::MatrixXd bad = S;
    bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(temporal_filter(bad, 1), InvalidArgument);
  }

  TEST_CASE("unstructured frames: own connectivity and vertex count, still closed; ground truth kept") {
    const PersonModel& m = model(4);
    SequenceOptions o;
    // Every unstructured frame is polygonised anew (~15 s each under ASan at the finer cell).
    o.frames = sanitized ? 2 : 3;
    o.unstructured = true;
    o.noise = 0.002;
    o.mesh.max_cell = sanitized ? 0.05 : 0.03;
    o.mesh.oversampling = 1;
    o.mesh.relax_iterations = 1;
    const Sequence s = make_sequence(m, "walk", o);
    REQUIRE(s.frames.size() == std::size_t(o.frames));
    CHECK(s.corresponded.size() == std::size_t(o.frames));
    bool any_differs = false;
    for (const EigenMesh& f : s.frames) {
      const SurfaceTopology t = surface_topology(f);
      CHECK(t.closed_manifold());
      any_differs = any_differs || num_vertices(f) != num_vertices(m.rest_mesh) || f.F != m.rest_mesh.F;
    }
    CHECK(any_differs);
    CHECK((num_vertices(s.frames[0]) != num_vertices(s.frames[1]) || s.frames[0].F != s.frames[1].F));
    // Same seed, same frames.
    const Sequence s2 = make_sequence(m, "walk", o);
    CHECK(s2.frames[1].V == s.frames[1].V);
  }
}
