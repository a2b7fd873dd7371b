// SPDX-License-Identifier: MPL-2.0
// Renders the pictures of docs/synth.md: synthetic people, frame strips of motions and the
// articulated-shape benchmark (orthographic, z-buffered, Lambert), written as PNG.
//
//   example_synth_gallery [OUTPUT_DIR=docs/images] [--vertices K]
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <cstdio>
#include <cstring>
#include <descry/synth/render.hpp>
#include <descry/synth/sequence.hpp>
#include <descry/synth/shapes.hpp>
#include <filesystem>
#include <string>
#include <vector>

using namespace descry;
using namespace descry::synth;

namespace {

Rgb part_color(int part, int person_index) {
  static const Rgb shirts[] = {{70, 110, 170}, {180, 60, 60}, {80, 150, 90}, {150, 100, 170},
                               {200, 150, 60}, {90, 90, 90},  {60, 140, 150}};
  switch (part) {
    case part_head:
    case part_hand:
      return {230, 190, 160};
    case part_hair:
      return {110, 70, 40};
    case part_leg:
      return {60, 70, 100};
    case part_foot:
      return {50, 40, 35};
    case part_skirt:
      return {170, 50, 90};
    default:
      return shirts[person_index % 7];
  }
}

/// Part of each face: the primitive nearest to the face centroid in the rest solid.
std::vector<Rgb> face_colors(const PersonModel& m, int person_index) {
  std::vector<Rgb> out;
  for (Index f = 0; f < num_faces(m.rest_mesh); ++f) {
    const Vector3 c =
        (position(m.rest_mesh, m.rest_mesh.F(f, 0)) + position(m.rest_mesh, m.rest_mesh.F(f, 1)) +
         position(m.rest_mesh, m.rest_mesh.F(f, 2))) /
        3.0;
    double best = infinity;
    int part = 0;
    for (const Primitive& p : m.rest_solid.primitives) {
      const double d = primitive_distance(p, c);
      if (d < best) {
        best = d;
        part = p.part;
      }
    }
    out.push_back(part_color(part, person_index));
  }
  return out;
}

void save(const Image& img, const std::filesystem::path& p) {
  if (!stbi_write_png(p.string().c_str(), img.width, img.height, 3, img.rgb.data(), img.width * 3))
    std::fprintf(stderr, "cannot write %s\n", p.string().c_str());
  else
    std::printf("wrote %s (%dx%d)\n", p.string().c_str(), img.width, img.height);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "docs/images";
  Index vertices = 1000;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--vertices") && i + 1 < argc)
      vertices = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else
      out = argv[i];
  }
  std::filesystem::create_directories(out);
  const double ppm = 150;  // pixels per metre

  if (only.empty() || only == "people") {  // all 14 people, front view, rest pose
    const int cols = 7, cw = 210, ch = 320;
    Image img(cols * cw, 2 * ch);
    for (int i = 0; i < person_count; ++i) {
      PersonModelOptions po;
      po.vertices = vertices;
      const PersonModel m = make_person_model(person(i), po);
      OrthoView v;
      v.forward = Vector3(-1.0, -0.45, 0.0).normalized();  // three-quarter front view: shows the hair
      v.scale = ppm;
      v.cx = cw * (i % cols) + cw / 2.0;
      v.cy = ch * (i / cols + 1) - 15;
      const auto colors = face_colors(m, i);
      render_mesh(img, m.rest_mesh, v, {200, 200, 200}, &colors);
    }
    save(img, out / "synth_people.png");
  }
  if (only.empty() || only == "motions") {  // frame strips, side view
    const std::vector<std::string> motions = {"walk",         "run",   "sprint", "sneak",       "walk-march",
                                              "walk-elderly", "vogue", "faint",  "rock-n-roll", "shoot"};
    const int cols = 10, cw = 150, ch = 300;
    Image img(cols * cw, static_cast<int>(motions.size()) * ch);
    PersonModelOptions po;
    po.vertices = vertices;
    const int who = 7;
    const PersonModel m = make_person_model(person(who), po);
    const auto colors = face_colors(m, who);
    for (std::size_t r = 0; r < motions.size(); ++r) {
      SequenceOptions so;
      const Sequence s = make_sequence(m, motions[r], so);
      for (int c = 0; c < cols; ++c) {
        const int f = c * 10 + 5 * (c > 0);
        const int fr = std::min(f, static_cast<int>(s.frames.size()) - 1);
        EigenMesh mesh = s.frames[static_cast<std::size_t>(fr)];
        const Eigen::RowVector3d root(s.joints[static_cast<std::size_t>(fr)][pelvis].x(),
                                      s.joints[static_cast<std::size_t>(fr)][pelvis].y(), 0);
        mesh.V.rowwise() -= root;
        OrthoView v;
        v.forward = Vector3::UnitY();
        v.scale = ppm;
        v.cx = cw * c + cw / 2.0;
        v.cy = ch * (static_cast<int>(r) + 1) - 20;
        render_mesh(img, mesh, v, {200, 200, 200}, &colors);
        draw_ground(img, v, 0.0);
      }
    }
    save(img, out / "synth_motions.png");
  }
  if (only.empty() || only == "shapes") {  // one row per benchmark class
    const int cols = 8, cw = 140, ch = 140;
    Image img(cols * cw, shape_class_count * ch);
    for (int k = 0; k < shape_class_count; ++k)
      for (int i = 0; i < cols; ++i) {
        const ShapeInstance s = make_shape(static_cast<ShapeClass>(k), i, ShapeOptions{.vertices = 1500});
        const Box3 b = bounds_of(s.mesh);
        const double ext = std::max({b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y(), b.hi.z() - b.lo.z()});
        OrthoView v;
        v.forward = Vector3(-0.55, -0.6, -0.58).normalized();
        v.up = Vector3(0, 0, 1);
        v.up = (v.up - v.up.dot(v.forward) * v.forward).normalized();
        v.scale = 0.8 * cw / ext;
        const Vector3 c = 0.5 * (b.lo + b.hi);
        v.cx = cw * i + cw / 2.0 - v.scale * c.dot(v.right());
        v.cy = ch * k + ch / 2.0 + v.scale * c.dot(v.up);
        render_mesh(img, s.mesh, v, part_color(0, k));
      }
    save(img, out / "synth_shapes.png");
  }
  return 0;
}
