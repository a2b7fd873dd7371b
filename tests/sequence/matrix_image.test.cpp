// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstring>
#include <descry/sequence/matrix_image.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("png: signature, chunk CRCs, zlib stored blocks, Adler-32, pixel values") {
    CHECK(crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>("123456789"), 9)) ==
          0xCBF43926u);
    CHECK(adler32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>("Wikipedia"), 9)) ==
          0x11E60398u);
    // 300 x 250 so the scanlines (75250 bytes) need two stored blocks.
    Eigen::MatrixXd M(250, 300);
    for (int i = 0; i < 250; ++i)
      for (int j = 0; j < 300; ++j) M(i, j) = (i + j) % 7;
    const auto png = matrix_image(M);
    const std::vector<std::uint8_t> sig = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    CHECK(std::equal(sig.begin(), sig.end(), png.begin()));
    std::size_t at = 8;
    std::vector<std::string> types;
    std::vector<std::uint8_t> idat;
    while (at < png.size()) {
      const std::uint32_t len = be32(png, at);
      const std::string type(png.begin() + static_cast<long>(at + 4),
                             png.begin() + static_cast<long>(at + 8));
      types.push_back(type);
      const std::uint32_t crc = be32(png, at + 8 + len);
      CHECK(crc == crc32(std::span<const std::uint8_t>(png.data() + at + 4, len + 4)));
      if (type == "IHDR") {
        CHECK(be32(png, at + 8) == 300);
        CHECK(be32(png, at + 12) == 250);
        CHECK(png[at + 16] == 8);
        CHECK(png[at + 17] == 0);  // grayscale
      }
      if (type == "IDAT")
        idat.insert(idat.end(), png.begin() + static_cast<long>(at + 8),
                    png.begin() + static_cast<long>(at + 8 + len));
      at += 12 + len;
    }
    CHECK(at == png.size());
    CHECK(types == std::vector<std::string>{"IHDR", "IDAT", "IEND"});
    // Inflate the stored blocks by hand.
    REQUIRE(idat.size() > 6);
    CHECK(((idat[0] << 8) | idat[1]) % 31 == 0);
    std::vector<std::uint8_t> raw;
    std::size_t p = 2;
    int blocks = 0;
    for (bool last = false; !last;) {
      last = idat[p] & 1;
      CHECK((idat[p] >> 1) == 0);  // BTYPE stored
      const std::size_t len = idat[p + 1] | (idat[p + 2] << 8), nlen = idat[p + 3] | (idat[p + 4] << 8);
      CHECK((len ^ 0xffff) == nlen);
      raw.insert(raw.end(), idat.begin() + static_cast<long>(p + 5),
                 idat.begin() + static_cast<long>(p + 5 + len));
      p += 5 + len;
      ++blocks;
    }
    CHECK(blocks == 2);
    CHECK(raw.size() == 250u * 301u);
    CHECK(be32(idat, p) == adler32(raw));
    CHECK(p + 4 == idat.size());
    // Pixel (row 1, column 2): value 3 of range [0, 6] -> 128 (rounded 127.5).
    CHECK(raw[1 * 301] == 0);  // filter byte
    CHECK(raw[1 * 301 + 1 + 2] == 128);
    CHECK(raw[0 * 301 + 1 + 6] == 255);
    CHECK(raw[0 * 301 + 1 + 0] == 0);
  }

  TEST_CASE("png: colour maps, scale, errors") {
    Eigen::MatrixXd M(2, 2);
    M << 0, 1, 2, 3;
    const auto png = matrix_image(M, {.colormap = Colormap::viridis, .scale = 3});
    CHECK(be32(png, 16) == 6);
    CHECK(png[25] == 2);  // RGB
    CHECK(colormap_rgb(Colormap::viridis, 0)[0] == 68);
    CHECK(colormap_rgb(Colormap::viridis, 1)[2] == 37);
    CHECK(colormap_rgb(Colormap::gray_inverted, 0)[0] == 255);
    CHECK_THROWS_AS(matrix_image(Eigen::MatrixXd(0, 0)), InvalidArgument);
    CHECK_THROWS_AS(matrix_image(M, {.min = 1.0, .max = 1.0}), InvalidArgument);
    CHECK_THROWS_AS(parse_colormap("jet"), InvalidArgument);
    const auto path = temp_file("m.png");
    write_matrix_png(path, M);
    CHECK(std::filesystem::file_size(path) == matrix_image(M).size());
  }
}
