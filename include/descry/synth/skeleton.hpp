// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The articulated skeleton of the synthetic people: 21 joints (pelvis root, two spine joints,
/// neck, head, and per side shoulder, elbow, wrist, hand tip, hip, knee, ankle, toe), their
/// zero pose, joint rotations and forward kinematics.
///
/// Frame: metres, +Z up, the person faces +X and their left is +Y. In the zero pose ("I-pose")
/// every bone frame is aligned with the world axes, arms hang straight down and the soles touch
/// z = 0. A joint's rotation turns everything below it (its children) about the joint, as
/// R = Rz(yaw) * Ry(pitch) * Rx(roll) in the parent's frame. Sign conventions (see the helpers in
/// motion.hpp): a positive pitch tilts an upward bone forward (+X) and a downward bone backward;
/// a positive roll swings a downward bone towards +Y (left).

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry::synth {

/// Joint ids. `hand` and `foot` joints are end sites (fingertips, toe tip); rotating them moves nothing.
enum Joint : int {
  pelvis = 0,
  spine,
  chest,
  neck,
  head,
  l_shoulder,
  l_elbow,
  l_wrist,
  l_hand,
  r_shoulder,
  r_elbow,
  r_wrist,
  r_hand,
  l_hip,
  l_knee,
  l_ankle,
  l_foot,
  r_hip,
  r_knee,
  r_ankle,
  r_foot,
  joint_count
};

/// Lower-case names, in Joint order (used in the JSON manifests).
inline constexpr std::array<std::string_view, joint_count> joint_names = {
    "pelvis",  "spine",   "chest",      "neck",    "head",    "l_shoulder", "l_elbow",
    "l_wrist", "l_hand",  "r_shoulder", "r_elbow", "r_wrist", "r_hand",     "l_hip",
    "l_knee",  "l_ankle", "l_foot",     "r_hip",   "r_knee",  "r_ankle",    "r_foot"};

/// Parent of every joint (-1 for the root).
inline constexpr std::array<int, joint_count> joint_parents = {-1,     pelvis,     spine,   chest,   neck,  //
                                                               chest,  l_shoulder, l_elbow, l_wrist,        //
                                                               chest,  r_shoulder, r_elbow, r_wrist,        //
                                                               pelvis, l_hip,      l_knee,  l_ankle,        //
                                                               pelvis, r_hip,      r_knee,  r_ankle};

/// Body proportions that place the joints, as fractions of the standing height unless noted.
struct SkeletonDimensions {
  double height = 1.75;               ///< standing height, metres (head top to sole)
  double shoulder_half_width = 0.12;  ///< shoulder joint distance from the mid-plane / height
  double hip_half_width = 0.05;       ///< hip joint distance from the mid-plane / height
  double leg_scale = 1.0;             ///< relative leg length (1 = average)
  double arm_scale = 1.0;             ///< relative arm length (1 = average)
};

/// Joint positions of the zero pose and the kinematic tree.
struct Skeleton {
  std::array<Vector3, joint_count> rest;  ///< zero-pose joint positions, metres
  double height = 0;                      ///< standing height, metres
  /// Offset of joint j from its parent in the zero pose (the root's is its position).
  Vector3 offset(int j) const {
    return joint_parents[j] < 0 ? rest[j] : Vector3(rest[j] - rest[joint_parents[j]]);
  }
};

/// Builds a skeleton from proportions (anthropometric ratios of the height, scaled for leg and
/// arm length). \throws InvalidArgument for a non-positive height or scale.
inline Skeleton make_skeleton(const SkeletonDimensions& d) {
  if (!(d.height > 0) || !(d.leg_scale > 0) || !(d.arm_scale > 0) || !(d.shoulder_half_width > 0) ||
      !(d.hip_half_width > 0))
    throw InvalidArgument("make_skeleton: height, widths and scales must be positive");
  const double H = d.height;
  // Leg length changes the hip height; the trunk and head fill the rest of the height.
  const double leg = d.leg_scale;
  const double hip_z = 0.50 * H * leg;
  const double trunk = (H - hip_z) / (0.50 * H);
  const double sw = d.shoulder_half_width * H, hw = d.hip_half_width * H;
  const double arm = d.arm_scale;
  Skeleton s;
  s.height = H;
  auto z_trunk = [&](double frac) { return hip_z + (frac - 0.50) * H * trunk; };
  s.rest[pelvis] = {0.0, 0.0, z_trunk(0.53)};
  s.rest[spine] = {-0.008 * H, 0.0, z_trunk(0.61)};
  s.rest[chest] = {-0.012 * H, 0.0, z_trunk(0.70)};
  s.rest[neck] = {-0.008 * H, 0.0, z_trunk(0.818)};
  s.rest[head] = {0.0, 0.0, z_trunk(0.868)};
  const double sh_z = z_trunk(0.805);
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? 1.0 : -1.0;
    const int o = side == 0 ? 0 : 4;
    s.rest[l_shoulder + o] = {-0.012 * H, y * sw, sh_z};
    s.rest[l_elbow + o] = {-0.018 * H, y * sw, sh_z - 0.186 * H * arm};
    s.rest[l_wrist + o] = {-0.010 * H, y * sw, sh_z - 0.332 * H * arm};
    s.rest[l_hand + o] = {-0.006 * H, y * sw, sh_z - 0.432 * H * arm};
    const int q = side == 0 ? 0 : 4;
    s.rest[l_hip + q] = {0.0, y * hw, hip_z};
    s.rest[l_knee + q] = {0.006 * H, y * hw, 0.285 * H * leg};
    s.rest[l_ankle + q] = {-0.004 * H, y * hw, 0.042 * H};
    s.rest[l_foot + q] = {0.112 * H, y * hw * 1.05, 0.010 * H};
  }
  return s;
}

/// One posed frame: root position, heading and a rotation per joint.
struct Pose {
  /// World position of the pelvis joint, metres.
  Vector3 root = Vector3::Zero();
  /// Rotation of the whole body about +Z, radians (0: facing +X; positive turns left).
  double heading = 0.0;
  /// Per joint (roll about X, pitch about Y, yaw about Z), radians, applied as Rz*Ry*Rx.
  std::array<Vector3, joint_count> angles{};
  Pose() { angles.fill(Vector3::Zero()); }
};

/// The zero pose of a skeleton (root at its rest position).
inline Pose zero_pose(const Skeleton& s) {
  Pose p;
  p.root = s.rest[pelvis];
  return p;
}

/// Rotation of one joint from its Euler angles (roll, pitch, yaw).
inline Eigen::Matrix3d joint_rotation(const Vector3& a) {
  return (Eigen::AngleAxisd(a.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(a.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(a.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

/// Global rigid frame of every joint.
using JointFrames = std::array<Eigen::Isometry3d, joint_count>;

/// Forward kinematics: the world frame of each joint (its translation is the joint position).
inline JointFrames forward_kinematics(const Skeleton& s, const Pose& p) {
  JointFrames G;
  for (int j = 0; j < joint_count; ++j) {
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    if (joint_parents[j] < 0) {
      local.translation() = p.root;
      local.linear() =
          Eigen::AngleAxisd(p.heading, Vector3::UnitZ()).toRotationMatrix() * joint_rotation(p.angles[j]);
      G[j] = local;
    } else {
      local.translation() = s.offset(j);
      local.linear() = joint_rotation(p.angles[j]);
      G[j] = G[joint_parents[j]] * local;
    }
  }
  return G;
}

/// Joint positions of a pose, metres.
inline std::array<Vector3, joint_count> joint_positions(const Skeleton& s, const Pose& p) {
  const JointFrames G = forward_kinematics(s, p);
  std::array<Vector3, joint_count> out;
  for (int j = 0; j < joint_count; ++j) out[j] = G[j].translation();
  return out;
}

/// Bone transforms for skinning: M_j maps a point given in the zero pose and carried by joint j
/// to its posed position, M_j = G_j(pose) * T(-rest_j).
inline JointFrames bone_transforms(const Skeleton& s, const Pose& p) {
  JointFrames G = forward_kinematics(s, p);
  for (int j = 0; j < joint_count; ++j) G[j] = G[j] * Eigen::Translation3d(-s.rest[j]);
  return G;
}

}  // namespace descry::synth
