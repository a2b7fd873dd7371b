// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A tiny software renderer for looking at synthetic data: orthographic projection, z-buffer,
/// flat Lambert shading with a headlight-ish key light. It fills an RGB byte image (writing a
/// PNG is the caller's business, e.g. with stb_image_write), so the library stays I/O free.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "descry/mesh/eigen_mesh.hpp"

namespace descry::synth {

using Rgb = std::array<std::uint8_t, 3>;

/// RGB image, 3 bytes per pixel, rows top to bottom, with a depth buffer.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth;
  Image(int w, int h, Rgb background = {255, 255, 255})
      : width(w),
        height(h),
        rgb(static_cast<std::size_t>(w) * h * 3),
        depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity()) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
      for (int c = 0; c < 3; ++c) rgb[3 * i + c] = background[c];
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    rgb[i] = c[0];
    rgb[i + 1] = c[1];
    rgb[i + 2] = c[2];
  }
};

/// Orthographic view: a world point p lands at pixel (cx + scale * p.right, cy - scale * p.up);
/// depth grows along `forward` (from the viewer into the scene).
struct OrthoView {
  Vector3 forward = -Vector3::UnitY();  ///< viewing direction
  Vector3 up = Vector3::UnitZ();
  double scale = 100.0;   ///< pixels per metre
  double cx = 0, cy = 0;  ///< pixel of the world origin
  /// Direction towards the light in view coordinates (right, up, towards the viewer).
  Vector3 light = Vector3(-0.35, 0.45, 0.82);
  Vector3 right() const { return forward.cross(up).normalized(); }
};

/// Draws a mesh (two-sided Lambert, flat per face). `face_colors` (optional, one per face)
/// overrides `color`.
inline void render_mesh(Image& img, const EigenMesh& m, const OrthoView& view, Rgb color,
                        const std::vector<Rgb>* face_colors = nullptr) {
  const Vector3 R = view.right(), U = view.up.normalized(), Fw = view.forward.normalized();
  const Vector3 L = (view.light.x() * R + view.light.y() * U - view.light.z() * Fw).normalized();
  const Index nf = num_faces(m);
  for (Index f = 0; f < nf; ++f) {
    std::array<Vector3, 3> p;
    std::array<double, 3> sx, sy, sz;
    for (int k = 0; k < 3; ++k) {
      p[k] = m.V.row(m.F(f, k)).transpose();
      sx[k] = view.cx + view.scale * p[k].dot(R);
      sy[k] = view.cy - view.scale * p[k].dot(U);
      sz[k] = p[k].dot(Fw);
    }
    Vector3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double nn = n.norm();
    if (!(nn > 0)) continue;
    n /= nn;
    if (n.dot(Fw) > 0) n = -n;  // two-sided
    const double lambert = std::max(0.0, n.dot(L));
    const double shade = 0.28 + 0.72 * lambert;
    const Rgb base = face_colors ? (*face_colors)[static_cast<std::size_t>(f)] : color;
    Rgb c;
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::clamp(base[k] * shade, 0.0, 255.0));
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
    const int x1 = std::min(img.width - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
    const int y1 = std::min(img.height - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
    const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (std::abs(area) < 1e-12) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((sx[1] - px) * (sy[2] - py) - (sx[2] - px) * (sy[1] - py)) / area;
        const double w1 = ((sx[2] - px) * (sy[0] - py) - (sx[0] - px) * (sy[2] - py)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>(w0 * sz[0] + w1 * sz[1] + w2 * sz[2]);
        float& zb = img.depth[static_cast<std::size_t>(y) * img.width + x];
        if (z < zb) {
          zb = z;
          img.set(x, y, c);
        }
      }
  }
}

/// Draws a horizontal ground line at world height z (for motion strips).
inline void draw_ground(Image& img, const OrthoView& view, double z, Rgb c = {150, 150, 150}) {
  const int y = static_cast<int>(std::lround(view.cy - view.scale * z * view.up.normalized().z()));
  for (int x = 0; x < img.width; ++x) img.set(x, y, c);
}

}  // namespace descry::synth
