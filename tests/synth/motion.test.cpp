// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/synth/body.hpp>
#include <descry/synth/motion.hpp>

using namespace descry;
using namespace descry::synth;

namespace {
struct Ankles {
  std::vector<double> l, r;
};
Ankles ankle_heights(const Skeleton& s, const MotionClip& c) {
  Ankles a;
  for (const Pose& p : c.poses) {
    const auto J = joint_positions(s, p);
    a.l.push_back(J[l_ankle].z() - s.rest[l_ankle].z());
    a.r.push_back(J[r_ankle].z() - s.rest[r_ankle].z());
  }
  return a;
}
}  // namespace

TEST_SUITE("synth") {
  TEST_CASE("all 29 motions exist, the database has 28, every pose is finite and grounded") {
    CHECK(motion_names.size() == 29);
    CHECK(database_motions().size() == 28);
    CHECK_FALSE(is_motion("moonwalk"));
    const Skeleton s = make_body(person(2)).skeleton;
    for (auto name : motion_names) {
      CAPTURE(name);
      const MotionClip c = make_motion(s, name, {.frames = 25});
      REQUIRE(c.poses.size() == 25);
      for (const Pose& p : c.poses) {
        CHECK(p.root.allFinite());
        for (const auto& a : p.angles) CHECK(a.allFinite());
        // Standing on (or above, in flight) the ground, never below. Qualified: with both
        // namespaces used, a bare `detail::` would be ambiguous with descry::detail.
        CHECK(synth::detail::lowest_point(s, p) > -1e-9);
        CHECK(synth::detail::lowest_point(s, p) < 0.12);
      }
    }
    CHECK_THROWS_AS(make_motion(s, "moonwalk"), InvalidArgument);
    CHECK_THROWS_AS(make_motion(s, "walk", {.frames = 0}), InvalidArgument);
  }

  TEST_CASE("walks: one foot always down, and the supporting foot alternates") {
    const Skeleton s = make_body(person(0)).skeleton;
    for (auto name :
         {"walk", "walk-slow", "walk-fast", "walk-turn-left", "walk-march", "walk-elderly", "sneak"}) {
      CAPTURE(name);
      const Ankles a = ankle_heights(s, make_motion(s, name));
      int switches = 0, prev = 0;
      double max_low = 0;
      for (std::size_t f = 0; f < a.l.size(); ++f) {
        max_low = std::max(max_low, std::min(a.l[f], a.r[f]));
        const double d = a.l[f] - a.r[f];
        const int side = d < -0.01 ? -1 : d > 0.01 ? 1 : 0;
        if (side != 0 && prev != 0 && side != prev) ++switches;
        if (side != 0) prev = side;
      }
      CHECK(max_low < 0.03);  // the lower ankle never leaves the ground by more than 3 cm
      CHECK(switches >= 3);   // left, right, left, ... over 4 s
    }
  }

  TEST_CASE("runs: both feet leave the ground (flight phases), alternately landing") {
    const Skeleton s = make_body(person(5)).skeleton;
    for (auto name : {"run", "run-slow", "run-fast", "run-circle-left", "sprint"}) {
      CAPTURE(name);
      const MotionClip c = make_motion(s, name);
      const Ankles a = ankle_heights(s, c);
      int flight_frames = 0;
      for (std::size_t f = 0; f < a.l.size(); ++f) flight_frames += std::min(a.l[f], a.r[f]) > 0.01;
      CHECK(flight_frames >= 5);
      // Feet alternate: each is the lower one for a good share of the frames.
      int left_lower = 0;
      for (std::size_t f = 0; f < a.l.size(); ++f) left_lower += a.l[f] < a.r[f];
      CHECK(left_lower > 25);
      CHECK(left_lower < 75);
    }
  }

  TEST_CASE("turns and circles change heading the right way; walk goes forward") {
    const Skeleton s = make_body(person(1)).skeleton;
    const auto walk = make_motion(s, "walk");
    CHECK(walk.poses.back().root.x() - walk.poses.front().root.x() > 3.0);  // ~1.3 m/s for 4 s
    CHECK(std::abs(walk.poses.back().heading) < 1e-12);
    CHECK(make_motion(s, "walk-turn-left").poses.back().heading == doctest::Approx(M_PI / 2));
    CHECK(make_motion(s, "walk-turn-right").poses.back().heading == doctest::Approx(-M_PI / 2));
    CHECK(make_motion(s, "run-circle-left").poses.back().heading > 3.0);
    CHECK(make_motion(s, "walk-circle-right").poses.back().heading < -2.0);
    // Turning left means the path bends towards +Y.
    CHECK(make_motion(s, "walk-turn-left").poses.back().root.y() > 1.0);
  }

  TEST_CASE("faint ends lying on the ground; shoot raises the arms forward") {
    const Skeleton s = make_body(person(3)).skeleton;
    const MotionClip c = make_motion(s, "faint");
    const auto J0 = joint_positions(s, c.poses.front()), J1 = joint_positions(s, c.poses.back());
    CHECK(J0[head].z() > 0.8 * s.height);
    CHECK(J1[head].z() < 0.25 * s.height);
    CHECK(J1[pelvis].z() < 0.2 * s.height);
    const MotionClip sh = make_motion(s, "shoot");
    const auto J = joint_positions(s, sh.poses[40]);
    for (int w : {l_wrist, r_wrist}) CHECK(J[w].z() > J[l_elbow].z() - 0.1);
  }

  TEST_CASE("motions are deterministic and frame-count independent for choreographies") {
    const Skeleton s = make_body(person(4)).skeleton;
    const auto a = make_motion(s, "rock-n-roll"), b = make_motion(s, "rock-n-roll");
    for (std::size_t f = 0; f < a.poses.size(); ++f) CHECK(a.poses[f].root == b.poses[f].root);
    // A faint of 10 frames still ends lying.
    const auto J = joint_positions(s, make_motion(s, "faint", {.frames = 10}).poses.back());
    CHECK(J[head].z() < 0.25 * s.height);
  }
}
