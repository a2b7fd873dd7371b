// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Writing synthetic sequences and databases to disk, byte-for-byte reproducibly.
///
/// Layout (what `descry roc` reads):
///
///     DIR/database.json                       people, motions, sequences, max ground truth
///     DIR/person_XX/<motion>/frame_NNNN.off   one mesh per frame (or .obj), names sort in frame order
///     DIR/person_XX/<motion>/sequence.json    manifest of the sequence:
///         person {index,name,gender,height,build,lower,long_hair}, motion, frames, fps,
///         vertices (rest mesh), unstructured, seed, files [...], frame_vertices [...],
///         joint_names [...], joints [frame][joint][x,y,z] (m), root_heading [frame] (rad),
///         ground_truth {distance [i][j] (m), units, definition}
///
/// Coordinates are rounded to 1 micrometre and joint/ground-truth numbers printed with a
/// fixed printf format, so the same seed gives identical files on every run and machine
/// (given the same floating-point results, i.e. the same compiler flags).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "descry/core/atomic_file.hpp"
#include "descry/core/error.hpp"
#include "descry/io/write_mesh.hpp"
#include "descry/synth/ground_truth.hpp"
#include "descry/synth/sequence.hpp"

namespace descry::synth {

/// A copy of the mesh with coordinates rounded to `decimals` decimal places (default 6: one
/// micrometre). Dividing the rounded integer by the exact power of ten gives the double nearest
/// to the decimal, so the shortest-round-trip writers print it in at most `decimals` digits.
inline EigenMesh rounded(const EigenMesh& m, int decimals = 6) {
  EigenMesh r = m;
  const double scale = std::pow(10.0, std::clamp(decimals, 0, 15));
  for (Eigen::Index i = 0; i < r.V.size(); ++i) {
    double& x = r.V.data()[i];
    x = std::round(x * scale) / scale;
    if (x == 0.0) x = 0.0;  // no "-0"
  }
  return r;
}

namespace detail {
inline void put_fixed(std::string& out, double x, const char* fmt = "%.6f") {
  char buf[48];
  if (!std::isfinite(x)) x = 0.0;
  std::snprintf(buf, sizeof buf, fmt, x);
  if (std::string(buf) == "-0.000000") std::snprintf(buf, sizeof buf, fmt, 0.0);
  out += buf;
}
inline std::string json_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}
}  // namespace detail

/// Writes `text` to the file `p` atomically (core/atomic_file.hpp; bytes as given).
/// \throws IoError naming the file if it cannot be opened or the write fails (disk full).
inline void write_text(const std::filesystem::path& p, const std::string& text) {
  write_file_atomically(p, text);
}

/// What goes into a sequence folder besides the frames.
struct SequenceExport {
  int person_index = -1;
  Person person;
  std::uint64_t seed = 0;
  std::string extension = ".off";  ///< ".off" or ".obj"
};

/// Frame file name: frame_NNNN.off (zero padded to 4 digits, more for longer sequences).
inline std::string frame_file_name(std::size_t f, std::size_t frames, const std::string& ext) {
  const int digits =
      frames > 10000 ? static_cast<int>(std::ceil(std::log10(static_cast<double>(frames)))) : 4;
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%0*zu%s", digits, f, ext.c_str());
  return buf;
}

/// Writes the frames and sequence.json into `dir` (created); returns the ground-truth matrix.
/// \throws IoError when a file cannot be written; InvalidArgument for an unknown extension.
inline Eigen::MatrixXd write_sequence(const Sequence& s, const SequenceExport& info,
                                      const std::filesystem::path& dir) {
  if (info.extension != ".off" && info.extension != ".obj")
    throw InvalidArgument("write_sequence: extension must be .off or .obj");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "", "cannot create folder: " + ec.message());
  std::vector<std::string> files;
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    files.push_back(frame_file_name(f, s.frames.size(), info.extension));
    write_mesh(dir / files.back(), rounded(s.frames[f]));
  }
  const Eigen::MatrixXd D = ground_truth_matrix(s.corresponded);
  using detail::json_quote;
  using detail::put_fixed;
  std::string j;
  j.reserve(64 * 1024 + static_cast<std::size_t>(D.size()) * 10);
  const Person& P = info.person;
  j += "{\n  \"format\": \"descry-synth-sequence/1\",\n";
  j += "  \"person\": {\"index\": " + std::to_string(info.person_index) +
       ", \"name\": " + json_quote(P.name) + ", \"gender\": " + json_quote(to_string(P.gender)) +
       ", \"height\": ";
  put_fixed(j, P.height, "%.4f");
  j += ", \"build\": ";
  put_fixed(j, P.build, "%.4f");
  j += ", \"lower\": " + json_quote(to_string(P.lower)) +
       ", \"long_hair\": " + (P.long_hair ? "true" : "false") + "},\n";
  j += "  \"motion\": " + json_quote(s.motion) + ",\n";
  j += "  \"frames\": " + std::to_string(s.frames.size()) + ",\n  \"fps\": ";
  put_fixed(j, s.fps, "%.3f");
  j += ",\n  \"vertices\": " + std::to_string(s.corresponded.empty() ? 0 : s.corresponded[0].rows()) + ",\n";
  j += "  \"faces\": " + std::to_string(s.faces.rows()) + ",\n";
  j += std::string("  \"unstructured\": ") + (s.unstructured ? "true" : "false") + ",\n";
  j += "  \"seed\": " + std::to_string(info.seed) +
       ",\n  \"up\": [0, 0, 1],\n  \"units\": \"m\",\n  \"files\": [";
  for (std::size_t f = 0; f < files.size(); ++f) j += (f ? ", " : "") + json_quote(files[f]);
  j += "],\n  \"frame_vertices\": [";
  for (std::size_t f = 0; f < s.frames.size(); ++f)
    j += (f ? ", " : "") + std::to_string(s.frames[f].V.rows());
  j += "],\n  \"joint_names\": [";
  for (int k = 0; k < joint_count; ++k) j += (k ? ", " : "") + json_quote(std::string(joint_names[k]));
  j += "],\n  \"joints\": [\n";
  for (std::size_t f = 0; f < s.joints.size(); ++f) {
    j += "    [";
    for (int k = 0; k < joint_count; ++k) {
      j += k ? ", [" : "[";
      for (int c = 0; c < 3; ++c) {
        if (c) j += ", ";
        put_fixed(j, s.joints[f][k][c]);
      }
      j += "]";
    }
    j += f + 1 < s.joints.size() ? "],\n" : "]\n";
  }
  j += "  ],\n  \"root_heading\": [";
  for (std::size_t f = 0; f < s.poses.size(); ++f) {
    if (f) j += ", ";
    put_fixed(j, s.poses[f].heading);
  }
  j += "],\n  \"ground_truth\": {\n    \"units\": \"m\",\n";
  j += "    \"definition\": \"mean distance of corresponding vertices after superposing centroids and the "
       "least-squares rotation about the vertical axis\",\n    \"distance\": [\n";
  for (Eigen::Index a = 0; a < D.rows(); ++a) {
    j += "      [";
    for (Eigen::Index b = 0; b < D.cols(); ++b) {
      if (b) j += ", ";
      put_fixed(j, D(a, b));
    }
    j += a + 1 < D.rows() ? "],\n" : "]\n";
  }
  j += "    ]\n  }\n}\n";
  write_text(dir / "sequence.json", j);
  return D;
}

}  // namespace descry::synth
