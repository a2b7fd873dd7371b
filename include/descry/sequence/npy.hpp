// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// NumPy .npy files (format version 1.0) of float64 matrices, so similarity matrices open with
/// `numpy.load("S.npy")`. Written in C order ('<f8', fortran_order False), shape (rows, cols);
/// read: '<f8' or '<f4', C or Fortran order, shape (n,) [read as n by 1] or (rows, cols).
///
/// Layout: the 6 bytes "\x93NUMPY", the version bytes 1 0, a little-endian uint16 header length
/// H, then H bytes of a Python dict literal padded with spaces and ending in '\n' so that the data
/// start at a multiple of 64 bytes, then the raw little-endian doubles.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "descry/core/atomic_file.hpp"
#include "descry/core/error.hpp"

namespace descry {

namespace detail {
inline void npy_put_f64(std::string& out, double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((u >> (8 * b)) & 0xffu));
}
inline double npy_get_f64(const unsigned char* p) {
  std::uint64_t u = 0;
  for (int b = 0; b < 8; ++b) u |= static_cast<std::uint64_t>(p[b]) << (8 * b);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}
inline float npy_get_f32(const unsigned char* p) {
  std::uint32_t u = 0;
  for (int b = 0; b < 4; ++b) u |= static_cast<std::uint32_t>(p[b]) << (8 * b);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
}  // namespace detail

/// The bytes of a .npy v1.0 file holding M (rows by cols, float64, C order).
inline std::string encode_npy(const Eigen::MatrixXd& M) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(M.rows()) + ", " +
                     std::to_string(M.cols()) + "), }";
  // 10 bytes of preamble + dict + padding + '\n' must be a multiple of 64.
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(dict.size() & 0xff));
  out.push_back(static_cast<char>((dict.size() >> 8) & 0xff));
  out += dict;
  out.reserve(out.size() + 8 * static_cast<std::size_t>(M.size()));
  if (M.size() == 0) return out;  // no loop over a huge empty dimension
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) detail::npy_put_f64(out, M(i, j));
  return out;
}

/// Writes M to `path` as .npy v1.0 (float64, C order), atomically (core/atomic_file.hpp).
/// \throws IoError if the file cannot be written.
inline void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& M) {
  write_file_atomically(path, encode_npy(M));
}

/// Parses the bytes of a .npy file. `name` is used in error messages.
/// \throws IoError on a bad magic, an unsupported version/dtype, a malformed header or short data.
inline Eigen::MatrixXd decode_npy(const std::string& bytes, const std::string& name = "<npy>") {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0)
    throw IoError(name, "byte 0", "not a .npy file (bad magic)");
  const int major = b[6];
  std::size_t hlen = 0, pre = 0;
  if (major == 1) {
    hlen = b[8] | (static_cast<std::size_t>(b[9]) << 8);
    pre = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw IoError(name, "byte 8", "truncated header");
    hlen = b[8] | (static_cast<std::size_t>(b[9]) << 8) | (static_cast<std::size_t>(b[10]) << 16) |
           (static_cast<std::size_t>(b[11]) << 24);
    pre = 12;
  } else {
    throw IoError(name, "byte 6", "unsupported .npy version " + std::to_string(major));
  }
  if (bytes.size() < pre + hlen) throw IoError(name, "byte " + std::to_string(pre), "truncated header");
  const std::string header = bytes.substr(pre, hlen);
  auto value_of = [&](const std::string& key) -> std::string {
    const auto k = header.find("'" + key + "'");
    if (k == std::string::npos) throw IoError(name, "header", "missing key '" + key + "'");
    auto c = header.find(':', k);
    if (c == std::string::npos) throw IoError(name, "header", "malformed key '" + key + "'");
    ++c;
    while (c < header.size() && header[c] == ' ') ++c;
    std::size_t e = c;
    if (header[c] == '(') {
      e = header.find(')', c);
      if (e == std::string::npos) throw IoError(name, "header", "malformed shape");
      return header.substr(c, e - c + 1);
    }
    while (e < header.size() && header[e] != ',' && header[e] != '}') ++e;
    return header.substr(c, e - c);
  };
  const std::string descr = value_of("descr"), fortran = value_of("fortran_order"), shape = value_of("shape");
  std::size_t item = 0;
  if (descr == "'<f8'")
    item = 8;
  else if (descr == "'<f4'")
    item = 4;
  else
    throw IoError(name, "header", "unsupported dtype " + descr + " (need '<f8' or '<f4')");
  const bool fortran_order = fortran == "True";
  if (!fortran_order && fortran != "False") throw IoError(name, "header", "bad fortran_order " + fortran);
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')')
    throw IoError(name, "header", "bad shape '" + shape + "' (expected a tuple)");
  std::vector<long long> dims;
  {
    std::string inner = shape.substr(1, shape.size() - 2);
    std::stringstream ss(inner);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      const auto p = tok.find_first_not_of(' ');
      if (p == std::string::npos) continue;
      try {
        std::size_t used = 0;
        const std::string digits = tok.substr(p, tok.find_last_not_of(' ') + 1 - p);
        const long long v = std::stoll(digits, &used);
        if (v < 0 || used != digits.size()) throw std::invalid_argument("negative or not an integer");
        // Even an empty (n, 0) array must not announce a dimension no loop should run over.
        if (v > (1ll << 31)) throw std::invalid_argument("dimension too large");
        dims.push_back(v);
      } catch (const std::exception&) {
        throw IoError(name, "header", "bad shape " + shape);
      }
    }
  }
  if (dims.empty() || dims.size() > 2)
    throw IoError(name, "header", "need a 1-D or 2-D array, shape " + shape);
  const long long rows = dims[0], cols = dims.size() == 2 ? dims[1] : 1;
  const std::size_t data_at = pre + hlen;
  const unsigned long long need =
      static_cast<unsigned long long>(rows) * static_cast<unsigned long long>(cols) * item;
  if (cols != 0 &&
      static_cast<unsigned long long>(rows) > (~0ull) / 8 / static_cast<unsigned long long>(cols))
    throw IoError(name, "header", "shape too large " + shape);
  if (bytes.size() - data_at < need)
    throw IoError(name, "byte " + std::to_string(data_at), "data shorter than shape " + shape);
  Eigen::MatrixXd M(rows, cols);
  if (M.size() == 0) return M;  // (n, 0) or (0, n): no loop over a huge empty dimension
  const unsigned char* d = b + data_at;
  for (long long i = 0; i < rows; ++i)
    for (long long j = 0; j < cols; ++j) {
      const long long lin = fortran_order ? j * rows + i : i * cols + j;
      const unsigned char* p = d + static_cast<std::size_t>(lin) * item;
      M(i, j) = item == 8 ? detail::npy_get_f64(p) : static_cast<double>(detail::npy_get_f32(p));
    }
  return M;
}

/// Reads a .npy file written by `write_npy` or by `numpy.save` (float64/float32, 1-D or 2-D).
/// \throws IoError if the file cannot be read or is not such an array.
inline Eigen::MatrixXd read_npy(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw IoError(path.string(), "", "cannot open for reading");
  std::ostringstream ss;
  ss << is.rdbuf();
  return decode_npy(ss.str(), path.string());
}

}  // namespace descry
