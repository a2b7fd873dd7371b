// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Parametric motions: the 29 named joint-angle trajectories (with root motion) of the
/// synthetic database, in the spirit of the 28 motion-capture sequences of Huang et al.
///
/// - Gaits (walk, run and their 21 variants, sneak, sprint) share one generator driven by a
///   `GaitStyle`: stance/swing phases per leg (duty factor > 0.5 for walks, so one foot is always
///   down; < 0.5 for runs, so both feet leave the ground twice per cycle), hip/knee/ankle
///   profiles with flat feet in stance, counter-swinging arms, pelvis rotation and drop, trunk
///   lean, and a heading that is constant, turns 90 degrees mid-sequence, or circles.
/// - vogue, faint, rock-n-roll and shoot are key-pose choreographies blended with smoothstep;
///   faint ends lying on its back.
///
/// Time runs at `fps` (25 by default: 100 frames = 4 s). Gaits are periodic in time; the
/// choreographies always span the whole clip. Every pose is put on the ground: the root height
/// is chosen so the lowest contact point (soles, or joints padded by body radii when lying)
/// touches z = 0, plus a ballistic lift during a run's flight phases.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/synth/skeleton.hpp"

namespace descry::synth {

/// All motion names accepted on the command line.
inline constexpr std::array<std::string_view, 29> motion_names = {"walk",
                                                                  "walk-slow",
                                                                  "walk-fast",
                                                                  "walk-turn-left",
                                                                  "walk-turn-right",
                                                                  "walk-circle-left",
                                                                  "walk-circle-right",
                                                                  "walk-cool",
                                                                  "walk-cowboy",
                                                                  "walk-elderly",
                                                                  "walk-tired",
                                                                  "walk-macho",
                                                                  "walk-march",
                                                                  "walk-mickey",
                                                                  "walk-sexy",
                                                                  "walk-dainty",
                                                                  "run",
                                                                  "run-slow",
                                                                  "run-fast",
                                                                  "run-turn-left",
                                                                  "run-turn-right",
                                                                  "run-circle-left",
                                                                  "run-circle-right",
                                                                  "sneak",
                                                                  "sprint",
                                                                  "vogue",
                                                                  "faint",
                                                                  "rock-n-roll",
                                                                  "shoot"};

/// The 28 motions of the paper's database (Table 1 lists run only through its variants): every
/// name except plain "run".
inline std::vector<std::string> database_motions() {
  std::vector<std::string> out;
  for (auto n : motion_names)
    if (n != "run") out.emplace_back(n);
  return out;
}

inline bool is_motion(std::string_view name) {
  return std::find(motion_names.begin(), motion_names.end(), name) != motion_names.end();
}

struct MotionOptions {
  int frames = 100;   ///< number of poses (>= 1)
  double fps = 25.0;  ///< frames per second (> 0)
};

/// A posed clip.
struct MotionClip {
  std::string name;
  double fps = 25.0;
  std::vector<Pose> poses;
};

// --- Semantic joint-angle helpers (signs follow skeleton.hpp) -------------------------------
namespace detail {
/// Side: 0 = left, 1 = right.
inline int jt(int left_joint, int side) {
  const int o = (left_joint >= l_hip ? 4 : 4);
  return side == 0 ? left_joint : left_joint + o;
}
inline void hip_flex(Pose& p, int side, double a) { p.angles[jt(l_hip, side)].y() = -a; }
inline void hip_abduct(Pose& p, int side, double a) { p.angles[jt(l_hip, side)].x() = side == 0 ? a : -a; }
inline void hip_twist(Pose& p, int side, double a) { p.angles[jt(l_hip, side)].z() = side == 0 ? a : -a; }
inline void knee_flex(Pose& p, int side, double a) { p.angles[jt(l_knee, side)].y() = a; }
inline void knee_bow(Pose& p, int side, double a) { p.angles[jt(l_knee, side)].x() = side == 0 ? -a : a; }
/// Toes up positive (relative to the shank).
inline void ankle_dorsi(Pose& p, int side, double a) { p.angles[jt(l_ankle, side)].y() = -a; }
inline void ankle_roll(Pose& p, int side, double a) { p.angles[jt(l_ankle, side)].x() = side == 0 ? a : -a; }
inline void shoulder_flex(Pose& p, int side, double a) { p.angles[jt(l_shoulder, side)].y() = -a; }
inline void shoulder_abduct(Pose& p, int side, double a) {
  p.angles[jt(l_shoulder, side)].x() = side == 0 ? a : -a;
}
/// Rotation about the vertical of the shoulder frame (positive turns the arm's front outwards).
inline void shoulder_twist(Pose& p, int side, double a) {
  p.angles[jt(l_shoulder, side)].z() = side == 0 ? a : -a;
}
inline void elbow_flex(Pose& p, int side, double a) { p.angles[jt(l_elbow, side)].y() = -a; }
inline void wrist_flex(Pose& p, int side, double a) { p.angles[jt(l_wrist, side)].y() = -a; }
/// Forward bend of a trunk joint (spine, chest, neck, head), positive forward.
inline void bend(Pose& p, int joint, double a) { p.angles[joint].y() = a; }
/// Sideways bend, positive towards the person's left.
inline void side_bend(Pose& p, int joint, double a) { p.angles[joint].x() = -a; }
/// Rotation about the vertical, positive turns left.
inline void twist(Pose& p, int joint, double a) { p.angles[joint].z() = a; }
inline double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}
}  // namespace detail

/// Parameters of the shared gait generator (angles in radians, lengths in metres relative to a
/// 1.75 m person and scaled by height).
struct GaitStyle {
  double cadence = 0.95;  ///< gait cycles per second (two steps each)
  double stride = 1.40;   ///< root advance per cycle
  double duty = 0.62;     ///< stance fraction of each leg (> 0.5 walk, < 0.5 run)
  double hip_amp = 0.32, hip_offset = 0.10;
  double knee_stance = 0.20, knee_swing = 1.05, knee_offset = 0.0;
  double knee_lift = 0.0;    ///< extra thigh flexion in mid/late swing (high knees)
  double ankle_push = 0.10;  ///< plantar flexion at toe-off
  double arm_swing = 0.30, arm_offset = 0.0, arm_abduct = 0.14;
  double elbow = 0.25, elbow_swing = 0.15;
  double trunk_lean = 0.03, head_pitch = 0.0;
  double pelvis_yaw = 0.08, pelvis_roll = 0.05, chest_yaw = 0.10;
  double sway = 0.0;        ///< lateral shift of the body over the stance foot
  double step_width = 0.0;  ///< extra hip abduction (negative: feet cross)
  double knee_bow = 0.0;
  double flight = 0.0;    ///< peak lift during flight phases (runs)
  double turn = 0.0;      ///< total heading change, applied between 30% and 70% of the clip
  double circle = 0.0;    ///< constant turning rate, rad/s (positive: left)
  double bank = 0.0;      ///< lean into a turn per rad/s of turning rate
  double shrug = 0.0;     ///< shoulders raised (tired: negative slump)
  double toe_walk = 0.0;  ///< constant plantar flexion (dainty)
};

namespace detail {

// One style per line: the table reads as a table.
// clang-format off
inline GaitStyle gait_style(std::string_view n) {
  GaitStyle s;
  const GaitStyle walk = s;
  GaitStyle run;
  run.cadence = 1.40;
  run.stride = 2.30;
  run.duty = 0.36;
  run.hip_amp = 0.45;
  run.hip_offset = 0.10;
  run.knee_offset = 0.15;
  run.knee_lift = 0.35;
  run.knee_stance = 0.45;
  run.knee_swing = 1.75;
  run.ankle_push = 0.45;
  run.arm_swing = 0.55;
  run.arm_offset = 0.05;
  run.elbow = 1.45;
  run.elbow_swing = 0.20;
  run.trunk_lean = 0.14;
  run.pelvis_yaw = 0.10;
  run.pelvis_roll = 0.04;
  run.chest_yaw = 0.16;
  run.flight = 0.055;
  run.bank = 0.12;
  if (n == "walk") return walk;
  if (n == "walk-slow") { s.cadence = 0.72; s.stride = 1.05; s.hip_amp = 0.25; s.knee_swing = 0.95; s.arm_swing = 0.18; return s; }
  if (n == "walk-fast") { s.cadence = 1.15; s.stride = 1.70; s.hip_amp = 0.40; s.knee_swing = 1.15; s.arm_swing = 0.45; s.elbow = 0.45; s.trunk_lean = 0.06; return s; }
  if (n == "walk-turn-left") { s.turn = 1.5708; return s; }
  if (n == "walk-turn-right") { s.turn = -1.5708; return s; }
  if (n == "walk-circle-left") { s.circle = 0.85; s.bank = 0.06; return s; }
  if (n == "walk-circle-right") { s.circle = -0.85; s.bank = 0.06; return s; }
  if (n == "walk-cool") { s.cadence = 0.85; s.stride = 1.25; s.trunk_lean = -0.06; s.head_pitch = -0.12; s.pelvis_yaw = 0.14;
    s.chest_yaw = 0.22; s.pelvis_roll = 0.08; s.arm_swing = 0.12; s.elbow = 0.9; s.arm_abduct = 0.22; s.sway = 0.03; return s; }
  if (n == "walk-cowboy") { s.cadence = 0.85; s.stride = 1.2; s.step_width = 0.16; s.knee_bow = 0.25; s.arm_abduct = 0.40;
    s.elbow = 0.5; s.arm_swing = 0.15; s.pelvis_roll = 0.09; s.sway = 0.05; s.trunk_lean = -0.04; return s; }
  if (n == "walk-elderly") { s.cadence = 0.78; s.stride = 0.70; s.trunk_lean = 0.38; s.head_pitch = -0.25; s.hip_amp = 0.18;
    s.hip_offset = 0.18; s.knee_offset = 0.22; s.knee_swing = 0.65; s.arm_swing = 0.08; s.elbow = 0.55; s.ankle_push = 0.1; return s; }
  if (n == "walk-tired") { s.cadence = 0.72; s.stride = 0.90; s.trunk_lean = 0.16; s.head_pitch = 0.45; s.hip_amp = 0.22;
    s.knee_swing = 0.60; s.arm_swing = 0.06; s.elbow = 0.05; s.shrug = -0.1; s.pelvis_roll = 0.07; s.sway = 0.035; return s; }
  if (n == "walk-macho") { s.cadence = 0.88; s.stride = 1.35; s.arm_abduct = 0.42; s.elbow = 0.45; s.arm_swing = 0.38; s.chest_yaw = 0.28;
    s.pelvis_yaw = 0.05; s.step_width = 0.06; s.trunk_lean = -0.05; s.shrug = 0.12; s.sway = 0.04; return s; }
  if (n == "walk-march") { s.cadence = 0.95; s.stride = 1.35; s.hip_amp = 0.30; s.hip_offset = 0.10; s.knee_lift = 0.9; s.knee_swing = 1.45;
    s.arm_swing = 0.75; s.elbow = 0.02; s.elbow_swing = 0.0; s.pelvis_yaw = 0.03; s.chest_yaw = 0.02; s.trunk_lean = -0.02; return s; }
  if (n == "walk-mickey") { s.cadence = 1.0; s.stride = 1.20; s.hip_amp = 0.35; s.hip_offset = 0.12; s.knee_lift = 0.4; s.knee_stance = 0.45;
    s.knee_swing = 1.35; s.arm_swing = 0.85; s.elbow = 1.1; s.elbow_swing = 0.4; s.sway = 0.06; s.pelvis_roll = 0.08; s.head_pitch = -0.1; return s; }
  if (n == "walk-sexy") { s.cadence = 0.9; s.stride = 1.15; s.step_width = -0.07; s.pelvis_roll = 0.16; s.pelvis_yaw = 0.16;
    s.chest_yaw = 0.05; s.sway = 0.045; s.arm_swing = 0.25; s.elbow = 0.35; s.trunk_lean = -0.04; s.toe_walk = 0.1; return s; }
  if (n == "walk-dainty") { s.cadence = 1.35; s.stride = 0.62; s.hip_amp = 0.18; s.knee_swing = 0.7; s.arm_abduct = 0.40;
    s.elbow = 1.3; s.arm_swing = 0.10; s.arm_offset = 0.2; s.toe_walk = 0.25; s.ankle_push = 0.15; return s; }
  if (n == "sneak") { s.cadence = 0.55; s.stride = 1.00; s.hip_amp = 0.35; s.hip_offset = 0.45; s.knee_offset = 0.75; s.knee_lift = 0.3;
    s.knee_stance = 0.2; s.knee_swing = 1.0; s.trunk_lean = 0.42; s.head_pitch = -0.35; s.arm_offset = 0.55; s.elbow = 1.35;
    s.arm_swing = 0.18; s.arm_abduct = 0.25; s.pelvis_yaw = 0.05; return s; }
  s = run;
  if (n == "run") return s;
  if (n == "run-slow") { s.cadence = 1.30; s.stride = 1.75; s.hip_amp = 0.42; s.knee_swing = 1.5; s.flight = 0.035; s.duty = 0.40; s.trunk_lean = 0.10; return s; }
  if (n == "run-fast") { s.cadence = 1.55; s.stride = 2.90; s.hip_amp = 0.52; s.knee_lift = 0.45; s.knee_swing = 1.95; s.flight = 0.075; s.duty = 0.32; s.arm_swing = 0.7; s.trunk_lean = 0.18; return s; }
  if (n == "run-turn-left") { s.turn = 1.5708; return s; }
  if (n == "run-turn-right") { s.turn = -1.5708; return s; }
  if (n == "run-circle-left") { s.circle = 1.3; return s; }
  if (n == "run-circle-right") { s.circle = -1.3; return s; }
  if (n == "sprint") { s.cadence = 1.85; s.stride = 3.60; s.duty = 0.28; s.hip_amp = 0.55; s.hip_offset = 0.12; s.knee_lift = 0.7; s.knee_swing = 2.15;
    s.flight = 0.09; s.arm_swing = 0.95; s.elbow = 1.5; s.trunk_lean = 0.28; s.head_pitch = -0.2; return s; }
  throw InvalidArgument("motion: unknown gait '" + std::string(n) + "'");
}
// clang-format on

/// Sagittal profile of one leg at gait phase u in [0,1) (0 = heel strike).
struct LegState {
  double thigh, knee, toe_pitch;  // thigh flexion, knee flexion, foot pitch relative to ground
  bool stance;
};

inline LegState leg_state(const GaitStyle& g, double u) {
  LegState L;
  const double d = g.duty;
  if (u < d) {
    const double s = u / d;
    L.stance = true;
    L.thigh = g.hip_offset + g.hip_amp * std::cos(M_PI * s);
    L.knee = g.knee_offset + g.knee_stance * std::sin(M_PI * std::min(1.0, s * 1.4));
    L.toe_pitch = -g.ankle_push * smoothstep((s - 0.6) / 0.4);
  } else {
    const double s = (u - d) / (1 - d);
    L.stance = false;
    L.thigh = g.hip_offset - g.hip_amp * std::cos(M_PI * s) + g.knee_lift * std::pow(std::sin(M_PI * s), 2);
    L.knee = g.knee_offset + g.knee_swing * std::sin(M_PI * std::pow(s, 0.7));
    L.toe_pitch = -g.ankle_push * (1 - smoothstep(s * 2.5)) + 0.08 * std::sin(M_PI * s);
  }
  return L;
}

inline double wrap01(double x) { return x - std::floor(x); }

/// Gait pose at time t (s) of a clip lasting T seconds; root x/y/heading are integrated by the caller.
inline Pose gait_pose(const GaitStyle& g, double t, double& lift) {
  Pose p;
  const double phase = wrap01(g.cadence * t);
  const double ph[2] = {phase, wrap01(phase + 0.5)};
  LegState L[2];
  for (int side = 0; side < 2; ++side) {
    L[side] = leg_state(g, ph[side]);
    hip_flex(p, side, L[side].thigh);
    knee_flex(p, side, L[side].knee);
    hip_abduct(p, side, 0.04 + g.step_width);
    knee_bow(p, side, g.knee_bow);
    ankle_roll(p, side, -(0.04 + g.step_width));
    // Foot pitch = shank pitch + dorsiflexion (shank pitch = thigh - knee).
    const double shank = L[side].thigh - L[side].knee;
    ankle_dorsi(p, side, L[side].toe_pitch - shank - g.toe_walk);
  }
  // Flight: both legs in swing.
  lift = 0;
  if (g.flight > 0 && !L[0].stance && !L[1].stance) {
    // Position inside the flight window [duty, 0.5) of either leg.
    const double u = (ph[0] >= 0.5 ? ph[0] - 0.5 : ph[0]);
    const double w = std::max(1e-6, 0.5 - g.duty);
    const double s = std::clamp((u - g.duty) / w, 0.0, 1.0);
    lift = g.flight * 4 * s * (1 - s);
  }
  // Arms swing against the opposite leg.
  for (int side = 0; side < 2; ++side) {
    // +1 when the opposite leg is fully forward (its heel strike), -1 half a cycle later.
    const double other = std::cos(2 * M_PI * ph[1 - side]);
    shoulder_flex(p, side, g.arm_offset + g.arm_swing * other);
    shoulder_abduct(p, side, g.arm_abduct);
    elbow_flex(p, side, g.elbow + g.elbow_swing * std::max(0.0, other));
  }
  // Trunk: pelvis turns with the forward leg, chest counter-rotates; hip drop on the swing side.
  const double lead = std::clamp((L[0].thigh - L[1].thigh) / std::max(2 * g.hip_amp, 1e-6), -1.0, 1.0);
  twist(p, pelvis, -g.pelvis_yaw * lead);
  twist(p, chest, g.chest_yaw * lead);
  const double support = std::cos(2 * M_PI * (phase - 0.5 * g.duty));  // +1 mid left stance
  p.angles[pelvis].x() = g.pelvis_roll * support;
  side_bend(p, spine, g.pelvis_roll * 0.6 * support);
  bend(p, spine, 0.5 * g.trunk_lean);
  bend(p, chest, 0.5 * g.trunk_lean);
  bend(p, neck, -0.4 * g.trunk_lean);
  bend(p, head, -0.3 * g.trunk_lean + g.head_pitch);
  // Legs hang from the pelvis: compensate its roll so the feet stay under the body.
  for (int side = 0; side < 2; ++side) p.angles[side == 0 ? l_hip : r_hip].x() -= g.pelvis_roll * support;
  // Shoulders (clavicles are part of the chest): shrug by tilting the arms' base up.
  if (g.shrug != 0)
    for (int side = 0; side < 2; ++side)
      p.angles[side == 0 ? l_shoulder : r_shoulder].x() += (side == 0 ? 1 : -1) * 0.3 * g.shrug;
  p.root.y() = g.sway * support;  // body over the stance foot (+Y = left)
  return p;
}

/// Key pose for the choreographies.
struct Key {
  double t;  // seconds in a 4 s clip
  Pose pose;
};

inline Pose blend_keys(const std::vector<Key>& keys, double t) {
  if (t <= keys.front().t) return keys.front().pose;
  if (t >= keys.back().t) return keys.back().pose;
  std::size_t k = 0;
  while (k + 1 < keys.size() && keys[k + 1].t < t) ++k;
  const double w = smoothstep((t - keys[k].t) / (keys[k + 1].t - keys[k].t));
  const Pose &a = keys[k].pose, &b = keys[k + 1].pose;
  Pose p;
  p.root = (1 - w) * a.root + w * b.root;
  p.heading = (1 - w) * a.heading + w * b.heading;
  for (int j = 0; j < joint_count; ++j) p.angles[j] = (1 - w) * a.angles[j] + w * b.angles[j];
  return p;
}

inline Pose stand() {
  Pose p;
  for (int s = 0; s < 2; ++s) {
    shoulder_abduct(p, s, 0.12);
    elbow_flex(p, s, 0.15);
    hip_abduct(p, s, 0.05);
    ankle_roll(p, s, -0.05);
  }
  return p;
}

/// Choreographed motions; t in seconds of a 4 s clip.
// One pose per line: the table reads as a table.
// clang-format off
inline Pose dance_pose(std::string_view n, double t, double& lift) {
  lift = 0;
  if (n == "vogue") {
    std::vector<Key> k;
    Pose a = stand();  // hands on hips
    for (int s = 0; s < 2; ++s) { shoulder_abduct(a, s, 0.75); elbow_flex(a, s, 1.9); shoulder_flex(a, s, -0.2); }
    k.push_back({0.0, a});
    Pose b = a;  // right arm straight up, hip out to the left, head turned
    shoulder_abduct(b, 1, 2.8); elbow_flex(b, 1, 0.1); b.angles[pelvis].x() = 0.12; side_bend(b, spine, -0.15);
    twist(b, head, 0.5); hip_abduct(b, 0, 0.14);
    k.push_back({0.6, b});
    Pose c = stand();  // both arms frame the face: upper arms out, forearms up and in
    for (int s = 0; s < 2; ++s) { shoulder_flex(c, s, 1.4); shoulder_abduct(c, s, 0.9); elbow_flex(c, s, 2.1); }
    bend(c, head, -0.15); c.root.x() = 0.15; knee_flex(c, 0, 0.3); hip_flex(c, 0, 0.3);
    k.push_back({1.2, c});
    Pose d = b;  // mirrored: left arm up, step right, turn
    shoulder_abduct(d, 1, 0.75); elbow_flex(d, 1, 1.9); shoulder_abduct(d, 0, 2.8); elbow_flex(d, 0, 0.1);
    d.angles[pelvis].x() = -0.12; side_bend(d, spine, 0.15); twist(d, head, -0.5); hip_abduct(d, 0, 0.05); hip_abduct(d, 1, 0.14);
    d.root.y() = -0.2; d.heading = 0.6;
    k.push_back({1.9, d});
    Pose e = stand();  // arms crossed in front of the face, crouch
    for (int s = 0; s < 2; ++s) { shoulder_flex(e, s, 1.5); shoulder_abduct(e, s, -0.45); elbow_flex(e, s, 1.2); knee_flex(e, s, 0.6);
      hip_flex(e, s, 0.45); ankle_dorsi(e, s, 0.2); }
    bend(e, spine, 0.15); e.heading = 0.3; e.root.y() = -0.1;
    k.push_back({2.6, e});
    Pose f = stand();  // diagonal strike: left arm up-out, right arm down-out, lean
    shoulder_abduct(f, 0, 2.3); shoulder_abduct(f, 1, 0.9); side_bend(f, spine, -0.2); twist(f, chest, 0.3);
    hip_abduct(f, 1, 0.2); f.heading = -0.2;
    k.push_back({3.3, f});
    k.push_back({4.0, a});
    Pose p = blend_keys(k, t);
    p.angles[pelvis].z() += 0.12 * std::sin(2 * M_PI * 1.0 * t);  // hip sway on the beat
    return p;
  }
  if (n == "faint") {
    std::vector<Key> k;
    Pose a = stand();
    k.push_back({0.0, a});
    Pose b = a;  // hand to the forehead, sway
    shoulder_flex(b, 1, 2.1); shoulder_abduct(b, 1, 0.5); elbow_flex(b, 1, 2.2); bend(b, head, -0.25); side_bend(b, spine, 0.08);
    k.push_back({0.9, b});
    Pose c = b;  // knees buckle, slump
    for (int s = 0; s < 2; ++s) { knee_flex(c, s, 1.3); hip_flex(c, s, 0.85); ankle_dorsi(c, s, 0.45); }
    shoulder_flex(c, 1, 0.6); elbow_flex(c, 1, 0.8); bend(c, spine, 0.25); bend(c, head, 0.4);
    k.push_back({1.8, c});
    Pose d = c;  // falling backwards
    d.angles[pelvis].y() = -0.9; d.root.x() = -0.25;
    for (int s = 0; s < 2; ++s) { knee_flex(d, s, 0.9); hip_flex(d, s, 0.7); shoulder_abduct(d, s, 0.7); }
    bend(d, head, -0.2);
    k.push_back({2.5, d});
    Pose e = stand();  // lying on the back, limbs loose
    e.angles[pelvis].y() = -1.5708; e.root.x() = -0.55;
    for (int s = 0; s < 2; ++s) { knee_flex(e, s, 0.35); hip_flex(e, s, 0.2); shoulder_abduct(e, s, 0.9); elbow_flex(e, s, 0.4);
      ankle_dorsi(e, s, -0.5); hip_abduct(e, s, 0.15); }
    twist(e, head, 0.6); bend(e, spine, 0.05);
    k.push_back({3.1, e});
    k.push_back({4.0, e});
    return blend_keys(k, t);
  }
  if (n == "rock-n-roll") {
    Pose p = stand();
    const double beat = 2.0;  // steps per second
    const double bounce = std::pow(std::sin(M_PI * beat * t), 2);
    for (int s = 0; s < 2; ++s) {
      knee_flex(p, s, 0.25 + 0.35 * bounce);
      hip_flex(p, s, 0.15 + 0.25 * bounce);
      ankle_dorsi(p, s, 0.1 + 0.1 * bounce);
      const double sw = std::sin(2 * M_PI * 1.0 * t + (s == 0 ? 0 : M_PI));
      shoulder_flex(p, s, 0.35 + 0.7 * sw);
      shoulder_abduct(p, s, 0.35);
      elbow_flex(p, s, 1.5 + 0.3 * sw);
    }
    twist(p, pelvis, 0.45 * std::sin(2 * M_PI * 1.0 * t));
    twist(p, chest, -0.5 * std::sin(2 * M_PI * 1.0 * t));
    for (int s = 0; s < 2; ++s) twist(p, s == 0 ? l_hip : r_hip, -0.45 * std::sin(2 * M_PI * 1.0 * t));
    bend(p, spine, 0.12);
    // Kicks: left around 1.5 s, right around 3 s.
    const double kick_l = std::exp(-std::pow((t - 1.5) / 0.22, 2)), kick_r = std::exp(-std::pow((t - 3.0) / 0.22, 2));
    hip_flex(p, 0, 0.15 + 0.25 * bounce + 1.1 * kick_l);
    knee_flex(p, 0, (0.25 + 0.35 * bounce) * (1 - kick_l) + 0.2 * kick_l);
    hip_flex(p, 1, 0.15 + 0.25 * bounce + 1.1 * kick_r);
    knee_flex(p, 1, (0.25 + 0.35 * bounce) * (1 - kick_r) + 0.2 * kick_r);
    p.root.y() = 0.12 * std::sin(M_PI * 0.5 * t);
    p.heading = 0.5 * std::sin(M_PI * 0.5 * t);
    return p;
  }
  if (n == "shoot") {
    std::vector<Key> k;
    Pose a = stand();
    k.push_back({0.0, a});
    k.push_back({0.6, a});
    Pose b = stand();  // two-handed aim, feet apart, knees bent
    for (int s = 0; s < 2; ++s) {
      shoulder_flex(b, s, 1.5); shoulder_abduct(b, s, -0.22); elbow_flex(b, s, 0.12);
      hip_abduct(b, s, 0.16); ankle_roll(b, s, -0.16); knee_flex(b, s, 0.35); hip_flex(b, s, 0.25); ankle_dorsi(b, s, 0.12);
    }
    bend(b, spine, 0.08); bend(b, head, 0.05);
    k.push_back({1.2, b});
    k.push_back({1.7, b});
    Pose r = b;  // recoil
    for (int s = 0; s < 2; ++s) { shoulder_flex(r, s, 1.85); elbow_flex(r, s, 0.4); }
    bend(r, head, -0.12); bend(r, spine, 0.0);
    k.push_back({1.85, r});
    k.push_back({2.1, b});
    Pose c = b;  // swing the aim to the left
    c.heading = 0.8; twist(c, chest, 0.25);
    k.push_back({2.7, c});
    Pose r2 = r;
    r2.heading = 0.8; twist(r2, chest, 0.25);
    k.push_back({2.85, r2});
    k.push_back({3.1, c});
    Pose d = stand();  // lower the gun
    for (int s = 0; s < 2; ++s) { shoulder_flex(d, s, 0.5); shoulder_abduct(d, s, -0.1); elbow_flex(d, s, 0.5); }
    d.heading = 0.8;
    k.push_back({3.7, d});
    k.push_back({4.0, d});
    return blend_keys(k, t);
  }
  throw InvalidArgument("motion: unknown motion '" + std::string(n) + "'");
}
// clang-format on

/// Lowest point of the posed body, approximated by sole points and joints padded by radii.
inline double lowest_point(const Skeleton& s, const Pose& p) {
  const JointFrames G = forward_kinematics(s, p);
  const double H = s.height;
  static constexpr double pad[joint_count] = {0.070, 0.062, 0.066, 0.030, 0.045, 0.040, 0.025,
                                              0.018, 0.012, 0.040, 0.025, 0.018, 0.012, 0.058,
                                              0.034, 0.020, 0.010, 0.058, 0.034, 0.020, 0.010};
  double low = infinity;
  for (int j = 0; j < joint_count; ++j) low = std::min(low, G[j].translation().z() - pad[j] * H);
  // Head top (the skull sits above the head joint).
  low = std::min(low, (G[head] * Vector3(0.01 * H, 0, 0.064 * H)).z() - 0.06 * H);
  low = std::min(low, (G[chest] * Vector3(0, 0, 0.02 * H)).z() - 0.07 * H);
  for (int side = 0; side < 2; ++side) {
    const int an = side == 0 ? l_ankle : r_ankle, ft = side == 0 ? l_foot : r_foot;
    const Vector3 heel(-0.045 * H, 0, -s.rest[an].z());  // in the ankle frame
    const Vector3 toe = s.rest[ft] - s.rest[an] + Vector3(0, 0, -s.rest[ft].z());
    low = std::min({low, (G[an] * heel).z(), (G[an] * toe).z()});
  }
  return low;
}

}  // namespace detail

/// Poses of a named motion for a skeleton, on the ground (root height solved per frame).
/// \throws InvalidArgument for an unknown name, frames < 1 or fps <= 0.
inline MotionClip make_motion(const Skeleton& s, std::string_view name, const MotionOptions& opt = {}) {
  if (!is_motion(name)) throw InvalidArgument("motion: unknown motion '" + std::string(name) + "'");
  if (opt.frames < 1) throw InvalidArgument("motion: frames must be at least 1");
  if (!(opt.fps > 0)) throw InvalidArgument("motion: fps must be positive");
  MotionClip clip;
  clip.name = std::string(name);
  clip.fps = opt.fps;
  const bool dance = name == "vogue" || name == "faint" || name == "rock-n-roll" || name == "shoot";
  const double scale = s.height / 1.75;
  const double T = opt.frames / opt.fps;
  Vector3 xy = Vector3::Zero();
  double heading = 0;
  for (int f = 0; f < opt.frames; ++f) {
    double lift = 0;
    Pose p;
    if (dance) {
      // Choreographies span the clip whatever its length.
      const double t = opt.frames > 1 ? 4.0 * f / (opt.frames - 1) : 0.0;
      p = detail::dance_pose(name, t, lift);
      const Vector3 off = p.root * scale;
      p.root = s.rest[pelvis] + off;
      p.root.z() = 0;
    } else {
      const GaitStyle g = detail::gait_style(name);
      const double t = f / opt.fps;
      p = detail::gait_pose(g, t, lift);
      lift *= scale;
      double h = 0;
      if (g.circle != 0) h = g.circle * t;
      if (g.turn != 0) h = g.turn * detail::smoothstep((t / T - 0.3) / 0.4);
      if (f > 0) {
        const double v = g.stride * g.cadence * scale;
        const double hm = 0.5 * (heading + h);
        xy += v / opt.fps * Vector3(std::cos(hm), std::sin(hm), 0);
      }
      heading = h;
      const double rate =
          g.circle != 0
              ? g.circle
              : g.turn * 6 * std::max(0.0, (t / T - 0.3) / 0.4 * (1 - (t / T - 0.3) / 0.4)) / (0.4 * T);
      p.angles[pelvis].x() += -g.bank * rate;  // lean into the turn (negative roll leans left)
      const Vector3 sway = Eigen::AngleAxisd(h, Vector3::UnitZ()) * Vector3(0, p.root.y() * scale, 0);
      p.root = s.rest[pelvis] + xy + sway;
      p.root.z() = 0;
      p.heading = h;
    }
    p.root.z() = -detail::lowest_point(s, p) + lift;
    clip.poses.push_back(p);
  }
  return clip;
}

}  // namespace descry::synth
