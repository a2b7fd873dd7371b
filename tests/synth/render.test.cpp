// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstdint>
#include <descry/synth/render.hpp>
#include <vector>

using namespace descry;
using namespace descry::synth;

namespace {
// A square [-1, 1]^2 in the plane y = y0 (x, z), two triangles.
EigenMesh square(double y0, double half = 1.0) {
  EigenMesh m;
  m.V.resize(4, 3);
  m.V << -half, y0, -half, half, y0, -half, half, y0, half, -half, y0, half;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}
Rgb pixel(const Image& img, int x, int y) {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * img.width + x);
  return {img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
}
}  // namespace

TEST_SUITE("synth") {
  TEST_CASE("Image: background fill, infinite depth, set ignores pixels outside") {
    Image img(4, 3, {1, 2, 3});
    CHECK(img.rgb.size() == 36);
    CHECK(pixel(img, 3, 2) == Rgb{1, 2, 3});
    CHECK(std::isinf(img.depth[11]));
    img.set(2, 1, {9, 9, 9});
    CHECK(pixel(img, 2, 1) == Rgb{9, 9, 9});
    img.set(-1, 0, {0, 0, 0});
    img.set(4, 0, {0, 0, 0});
    img.set(0, 3, {0, 0, 0});
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x)
        if (x != 2 || y != 1) CHECK(pixel(img, x, y) == Rgb{1, 2, 3});
  }

  TEST_CASE("render_mesh: orthographic coverage, Lambert shade in [0.28, 1], depth test, face colours") {
    OrthoView view;  // looking along -Y, +Z up, so right = -X
    view.scale = 10;
    view.cx = view.cy = 50;
    CHECK((view.right() - Vector3(-1, 0, 0)).norm() < 1e-15);
    Image img(100, 100, {255, 255, 255});
    render_mesh(img, square(0.0), view, {200, 100, 0});
    // The square covers pixels 40..59 in x and y (centres inside [40, 60]); outside stays white.
    const Rgb c = pixel(img, 50, 50);
    CHECK(c != Rgb{255, 255, 255});
    CHECK(pixel(img, 41, 58) == c);  // flat shading: one colour per face, same normal
    CHECK(pixel(img, 30, 50) == Rgb{255, 255, 255});
    CHECK(pixel(img, 50, 65) == Rgb{255, 255, 255});
    // Normal +Y towards the viewer, light (0.35, 0.82, 0.45) / 0.99870 in world coordinates:
    // shade = 0.28 + 0.72 * 0.82107 = 0.87117, so (200, 100, 0) * shade truncated.
    CHECK(c == Rgb{174, 87, 0});
    CHECK(img.depth[50 * 100 + 50] == doctest::Approx(0.0f));
    // A farther square (y = -1, depth +1) does not overwrite; a nearer one (y = +1) does.
    render_mesh(img, square(-1.0, 2.0), view, {0, 0, 255});
    CHECK(pixel(img, 50, 50) == c);
    CHECK(pixel(img, 30, 50)[2] > 0);  // but it fills the background around
    const std::vector<Rgb> colors = {{0, 255, 0}, {0, 255, 0}};
    render_mesh(img, square(1.0, 0.5), view, {0, 0, 0}, &colors);
    CHECK(pixel(img, 50, 50)[1] > 0);
    CHECK(pixel(img, 50, 50)[0] == 0);
    CHECK(img.depth[50 * 100 + 50] == doctest::Approx(-1.0f));
  }

  TEST_CASE("draw_ground: one row at the ground height") {
    OrthoView view;
    view.scale = 10;
    view.cx = view.cy = 20;
    Image img(40, 40, {255, 255, 255});
    draw_ground(img, view, 0.5, {1, 1, 1});
    for (int x = 0; x < 40; ++x) CHECK(pixel(img, x, 15) == Rgb{1, 1, 1});
    CHECK(pixel(img, 7, 14) == Rgb{255, 255, 255});
    CHECK(pixel(img, 7, 16) == Rgb{255, 255, 255});
  }
}
