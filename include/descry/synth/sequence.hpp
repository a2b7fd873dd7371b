// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Synthetic "3D video": a person performing a motion as a sequence of meshes.
///
/// - Corresponded mode (default): the person's rest mesh is polygonised once and skinned into
///   every frame, so all frames share vertices and faces (vertex k is the same body point).
/// - Unstructured mode: every frame is re-polygonised from the posed implicit body with its own
///   grid jitter and vertex count, as real 3D video is; limbs that touch merge (the surface may
///   then have handles or fewer parts) and optional surface noise is added. The corresponded
///   vertex positions are still computed for each frame, so ground truth is available.
///
/// Frames stand on the ground (z = 0) exactly: after skinning, each frame is lifted so its
/// lowest corresponded vertex sits at the motion's flight height (0 unless airborne).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "descry/mesh/eigen_mesh.hpp"
#include "descry/synth/body.hpp"
#include "descry/synth/motion.hpp"
#include "descry/synth/random.hpp"
#include "descry/synth/remesh.hpp"
#include "descry/synth/skinning.hpp"

namespace descry::synth {

/// A person ready to animate: body, rest-pose mesh and skinning weights.
struct PersonModel {
  Body body;
  ImplicitSurface rest_solid;  ///< the solid posed in the rest pose
  EigenMesh rest_mesh;         ///< closed genus-0 surface in the rest pose
  SkinWeights weights;
};

struct PersonModelOptions {
  Index vertices = 1000;      ///< vertices of the rest mesh (>= 100)
  SurfaceMeshOptions mesh{};  ///< target_vertices is overwritten
  SkinningOptions skinning{};
};

/// Polygonises and skins a person once (the expensive part of a sequence: ~0.5-1 s at 1K vertices).
/// \throws InvalidArgument for vertices < 100 or bad person parameters.
inline PersonModel make_person_model(const Person& p, const PersonModelOptions& opt = {}) {
  if (opt.vertices < 100) throw InvalidArgument("make_person_model: vertices must be at least 100");
  PersonModel m;
  m.body = make_body(p);
  m.rest_solid = posed(m.body.solid, bone_transforms(m.body.skeleton, m.body.rest_pose));
  SurfaceMeshOptions so = opt.mesh;
  so.target_vertices = opt.vertices;
  m.rest_mesh = surface_mesh(m.rest_solid, so);
  m.weights = compute_skin_weights(m.rest_mesh, m.rest_solid, opt.skinning);
  return m;
}

struct SequenceOptions {
  int frames = 100;
  double fps = 25.0;
  bool unstructured = false;
  /// Unstructured mode: vertex count per frame varies uniformly by this fraction around the
  /// person's rest vertex count.
  double vertex_jitter = 0.1;
  /// Unstructured mode: standard deviation of displacement along the normal, metres.
  double noise = 0.0;
  std::uint64_t seed = 1;     ///< seeds grid jitter, vertex counts and noise of unstructured frames
  SurfaceMeshOptions mesh{};  ///< unstructured polygonisation settings (target_vertices overwritten)
};

/// A generated sequence.
struct Sequence {
  std::string person, motion;
  double fps = 25.0;
  bool unstructured = false;
  std::vector<Pose> poses;                               ///< per frame, after ground contact
  std::vector<std::array<Vector3, joint_count>> joints;  ///< joint positions per frame, metres
  std::vector<VertexMatrix> corresponded;                ///< skinned rest-mesh vertices per frame
  FaceMatrix faces;                                      ///< faces of the corresponded frames
  std::vector<EigenMesh> frames;                         ///< the output meshes
};

/// Generates a sequence of `motion` for a person model.
/// \throws InvalidArgument for an unknown motion or bad options.
inline Sequence make_sequence(const PersonModel& model, std::string_view motion,
                              const SequenceOptions& opt = {}) {
  if (opt.frames < 1) throw InvalidArgument("make_sequence: frames must be at least 1");
  if (!(opt.noise >= 0)) throw InvalidArgument("make_sequence: noise must be non-negative");
  const Skeleton& S = model.body.skeleton;
  MotionOptions mo;
  mo.frames = opt.frames;
  mo.fps = opt.fps;
  MotionClip clip = make_motion(S, motion, mo);
  Sequence seq;
  seq.person = model.body.person.name;
  seq.motion = std::string(motion);
  seq.fps = opt.fps;
  seq.unstructured = opt.unstructured;
  seq.faces = model.rest_mesh.F;
  for (int f = 0; f < opt.frames; ++f) {
    Pose p = clip.poses[static_cast<std::size_t>(f)];
    const double lift = detail::lowest_point(S, p);  // the flight height the motion asked for
    VertexMatrix V = skin(model.rest_mesh.V, model.weights, rest_to_pose(S, model.body.rest_pose, p));
    const double dz = lift - V.col(2).minCoeff();
    V.col(2).array() += dz;
    p.root.z() += dz;
    seq.poses.push_back(p);
    seq.joints.push_back(joint_positions(S, p));
    seq.corresponded.push_back(V);
  }
  if (!opt.unstructured) {
    for (const VertexMatrix& V : seq.corresponded) seq.frames.push_back(EigenMesh{V, seq.faces});
    return seq;
  }
  for (int f = 0; f < opt.frames; ++f) {
    Rng rng(derive_seed(opt.seed, static_cast<std::uint64_t>(f)));
    const ImplicitSurface solid =
        posed(model.body.solid, bone_transforms(S, seq.poses[static_cast<std::size_t>(f)]));
    SurfaceMeshOptions so = opt.mesh;
    so.grid_offset = Vector3(rng.uniform(), rng.uniform(), rng.uniform());
    const double nv = static_cast<double>(num_vertices(model.rest_mesh));
    so.target_vertices = std::max<Index>(
        100, static_cast<Index>(std::lround(nv * (1.0 + opt.vertex_jitter * rng.uniform(-1.0, 1.0)))));
    EigenMesh m = surface_mesh(solid, so);
    if (opt.noise > 0)
      for (Index v = 0; v < num_vertices(m); ++v) {
        Vector3 n = solid.gradient(m.V.row(v).transpose());
        if (n.squaredNorm() > 0) n.normalize();
        m.V.row(v) += (opt.noise * rng.normal()) * n.transpose();
      }
    seq.frames.push_back(std::move(m));
  }
  return seq;
}

}  // namespace descry::synth
