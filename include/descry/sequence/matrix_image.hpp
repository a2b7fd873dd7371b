// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// PNG images of matrices, like the similarity matrices of Figure 7 of Huang, Tung et al.: entry
/// (i, j) is pixel (column j, row i), row 0 at the top. Values are mapped linearly from
/// [min, max] (the matrix's own range unless given) to a grayscale or a colour map.
///
/// The PNG encoder is self-contained (no stb, no zlib): 8-bit grayscale or RGB, filter type 0,
/// and a zlib stream of *stored* (uncompressed) deflate blocks with its Adler-32, each chunk with
/// its CRC-32. Files are therefore about 1 byte (gray) or 3 bytes (RGB) per pixel; any PNG
/// reader opens them.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "descry/core/atomic_file.hpp"
#include "descry/core/error.hpp"
#include "descry/sequence/checksum.hpp"

namespace descry {

/// PNG bytes of an 8-bit image. \param pixels row-major, height rows of width * channels bytes;
/// \param channels 1 (gray) or 3 (RGB).
/// \throws InvalidArgument for a zero or inconsistent size or another channel count.
inline std::vector<std::uint8_t> encode_png(int width, int height, int channels,
                                            std::span<const std::uint8_t> pixels) {
  if (width <= 0 || height <= 0) throw InvalidArgument("encode_png: width and height must be > 0");
  if (channels != 1 && channels != 3) throw InvalidArgument("encode_png: channels must be 1 or 3");
  const std::size_t row = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  if (pixels.size() != row * static_cast<std::size_t>(height))
    throw InvalidArgument("encode_png: pixel buffer size does not match width * height * channels");
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto put32 = [](std::vector<std::uint8_t>& v, std::uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>((x >> s) & 0xff));
  };
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put32(out, crc32(std::span<const std::uint8_t>(out.data() + start, out.size() - start)));
  };
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, static_cast<std::uint8_t>(channels == 1 ? 0 : 2), 0, 0, 0});
  chunk("IHDR", ihdr);
  // Scanlines, each prefixed by filter type 0 (None).
  std::vector<std::uint8_t> raw;
  raw.reserve((row + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), pixels.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
               pixels.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)));
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};  // deflate, 32K window, no dictionary; 0x7801 % 31 == 0
  std::size_t pos = 0;
  do {
    const std::size_t len = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + len == raw.size();
    z.push_back(last ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
    z.push_back(static_cast<std::uint8_t>(len & 0xff));
    z.push_back(static_cast<std::uint8_t>(len >> 8));
    z.push_back(static_cast<std::uint8_t>(~len & 0xff));
    z.push_back(static_cast<std::uint8_t>((~len >> 8) & 0xff));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
             raw.begin() + static_cast<std::ptrdiff_t>(pos + len));
    pos += len;
  } while (pos < raw.size());
  put32(z, adler32(raw));
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

/// How matrix values become colours.
enum class Colormap {
  gray,           ///< min -> black, max -> white
  gray_inverted,  ///< min -> white, max -> black (similar frames dark on white, as printed)
  viridis,        ///< perceptually uniform dark blue -> yellow
  hot             ///< black -> red -> yellow -> white
};

/// Options of `matrix_image`.
struct MatrixImageOptions {
  Colormap colormap = Colormap::gray;
  /// Value range mapped to the ends of the colour map; unset: the matrix's finite min / max.
  std::optional<double> min{}, max{};
  /// Each entry becomes a scale by scale block of pixels (>= 1).
  int scale = 1;
};

/// The 8-bit colour of t in [0, 1] (clamped) under a colour map.
inline std::array<std::uint8_t, 3> colormap_rgb(Colormap cm, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  auto u8 = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); };
  switch (cm) {
    case Colormap::gray:
      return {u8(255 * t), u8(255 * t), u8(255 * t)};
    case Colormap::gray_inverted:
      return {u8(255 * (1 - t)), u8(255 * (1 - t)), u8(255 * (1 - t))};
    case Colormap::hot:
      return {u8(255 * 3 * t), u8(255 * (3 * t - 1)), u8(255 * (3 * t - 2))};
    case Colormap::viridis: {
      // Nine samples of matplotlib's viridis, linearly interpolated.
      static constexpr double c[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                         {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                         {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
      const double x = t * 8;
      const int k = std::min(7, static_cast<int>(x));
      const double f = x - k;
      return {u8(c[k][0] + f * (c[k + 1][0] - c[k][0])), u8(c[k][1] + f * (c[k + 1][1] - c[k][1])),
              u8(c[k][2] + f * (c[k + 1][2] - c[k][2]))};
    }
  }
  return {0, 0, 0};
}

/// PNG bytes of M (rows -> image rows). Non-finite entries are drawn as the colour of min.
/// \throws InvalidArgument for an empty matrix, scale < 1, or min >= max given explicitly.
inline std::vector<std::uint8_t> matrix_image(const Eigen::MatrixXd& M, const MatrixImageOptions& opts = {}) {
  if (M.size() == 0) throw InvalidArgument("matrix_image: empty matrix");
  if (opts.scale < 1) throw InvalidArgument("matrix_image: scale must be >= 1");
  double lo = opts.min.value_or(0), hi = opts.max.value_or(0);
  if (!opts.min || !opts.max) {
    double fmin = std::numeric_limits<double>::infinity(), fmax = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < M.size(); ++i)
      if (std::isfinite(M.data()[i])) {
        fmin = std::min(fmin, M.data()[i]);
        fmax = std::max(fmax, M.data()[i]);
      }
    if (!std::isfinite(fmin)) fmin = fmax = 0;
    if (!opts.min) lo = fmin;
    if (!opts.max) hi = fmax;
  } else if (!(lo < hi)) {
    throw InvalidArgument("matrix_image: need min < max");
  }
  const double span = hi > lo ? hi - lo : 1.0;
  const bool gray = opts.colormap == Colormap::gray || opts.colormap == Colormap::gray_inverted;
  const int ch = gray ? 1 : 3;
  const long long w = M.cols() * opts.scale, h = M.rows() * opts.scale;
  if (w > (1 << 24) || h > (1 << 24)) throw InvalidArgument("matrix_image: image too large");
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * ch));
  for (long long y = 0; y < h; ++y)
    for (long long x = 0; x < w; ++x) {
      const double v = M(y / opts.scale, x / opts.scale);
      const auto rgb = colormap_rgb(opts.colormap, std::isfinite(v) ? (v - lo) / span : 0.0);
      for (int c = 0; c < ch; ++c)
        px[static_cast<std::size_t>((y * w + x) * ch + c)] = rgb[static_cast<std::size_t>(c)];
    }
  return encode_png(static_cast<int>(w), static_cast<int>(h), ch, px);
}

/// Writes `matrix_image(M, opts)` to `path`. \throws IoError if the file cannot be written,
/// InvalidArgument as matrix_image.
inline void write_matrix_png(const std::filesystem::path& path, const Eigen::MatrixXd& M,
                             const MatrixImageOptions& opts = {}) {
  const auto bytes = matrix_image(M, opts);
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

/// Parses a colour map name: gray, gray-inverted, viridis, hot. \throws InvalidArgument listing them.
inline Colormap parse_colormap(const std::string& s) {
  if (s == "gray" || s == "grey") return Colormap::gray;
  if (s == "gray-inverted" || s == "grey-inverted") return Colormap::gray_inverted;
  if (s == "viridis") return Colormap::viridis;
  if (s == "hot") return Colormap::hot;
  throw InvalidArgument("unknown colormap '" + s + "' (valid: gray, gray-inverted, viridis, hot)");
}

}  // namespace descry
