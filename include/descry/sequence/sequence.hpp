// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A sequence of frames (a 3D video) stored as one mesh file per frame in a folder, and the
/// descriptors of its frames computed once, in parallel, optionally through a disk cache.
///
/// Frames are the files of the folder with a mesh extension (.off, .obj, .ply; case-insensitive),
/// in *natural* name order: runs of digits compare as numbers, so frame_2 < frame_10, and
/// zero-padded names (frame_0001.off, as `descry synth` writes) sort as plain text would.
/// Other files (sequence.json, ...) are ignored. The library never prints: long computations
/// report through an optional progress callback.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/parallel_for.hpp"
#include "descry/descriptor/any_descriptor.hpp"
#include "descry/io/read_mesh.hpp"
#include "descry/sequence/descriptor_cache.hpp"

namespace descry {

/// Natural order of file names: digit runs compare numerically, the rest byte-wise.
inline bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the numbers without overflow: strip leading zeros, then length, then digits.
      std::size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      if (ie - ia != je - jb) return ie - ia < je - jb;
      const int c = a.compare(ia, ie - ia, b, jb, je - jb);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // fewer leading zeros first
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

/// The mesh files of `dir` in natural name order.
/// \param extensions lowercase extensions with the dot; empty: .off, .obj, .ply
/// \throws IoError if dir is not a readable folder or holds no mesh file.
inline std::vector<std::filesystem::path> list_frames(const std::filesystem::path& dir,
                                                      const std::vector<std::string>& extensions = {}) {
  const std::vector<std::string> exts =
      extensions.empty() ? std::vector<std::string>{".off", ".obj", ".ply"} : extensions;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(dir.string(), "", "not a folder");
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) out.push_back(e.path());
  }
  if (ec) throw IoError(dir.string(), "", "cannot list folder: " + ec.message());
  if (out.empty()) throw IoError(dir.string(), "", "no mesh files (.off/.obj/.ply) in the folder");
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  return out;
}

/// Reads one frame's mesh.
using MeshLoader = std::function<EigenMesh(const std::filesystem::path&)>;

/// Options of `compute_descriptors`.
struct SequenceOptions {
  unsigned threads = 0;                    ///< worker threads (0: hardware concurrency)
  ProgressCallback progress{};             ///< (frames done, frames) from worker threads
  const DescriptorCache* cache = nullptr;  ///< read and fill this cache when set
  MeshLoader loader{};                     ///< empty: descry::read_mesh
};

/// The descriptor of every frame file, in order, computed once each (or taken from the cache).
/// \throws IoError for an unreadable frame; InvalidArgument/InvalidMeshError/NumericalError from
///         the descriptor, prefixed with the frame's file name.
template <RuntimeDescriptor D>
std::vector<typename D::Value> compute_descriptors(const D& d, std::span<const std::filesystem::path> frames,
                                                   const SequenceOptions& opts = {}) {
  using V = typename D::Value;
  std::vector<std::optional<V>> tmp(frames.size());
  detail::parallel_for(
      frames.size(), opts.threads,
      [&](std::size_t k) {
        const auto& path = frames[k];
        auto compute = [&]() -> V {
          const EigenMesh mesh = opts.loader ? opts.loader(path) : read_mesh(path);
          try {
            return d.extract(mesh);
          } catch (const InvalidMeshError& e) {
            throw InvalidMeshError(path.string() + ": " + e.what(), e.elements());
          } catch (const InvalidArgument& e) {
            throw InvalidArgument(path.string() + ": " + e.what());
          } catch (const ConvergenceError& e) {
            throw ConvergenceError(path.string() + ": " + e.what());
          } catch (const NumericalError& e) {
            throw NumericalError(path.string() + ": " + e.what());
          }
        };
        tmp[k].emplace(opts.cache ? opts.cache->get_or_compute(d, path, compute) : compute());
      },
      opts.progress);
  std::vector<V> out;
  out.reserve(frames.size());
  for (auto& v : tmp) out.push_back(std::move(*v));
  return out;
}

/// A folder of frames.
class Sequence {
 public:
  /// The frames of `dir` (see list_frames). \throws IoError as list_frames.
  static Sequence from_folder(const std::filesystem::path& dir) {
    return Sequence(list_frames(dir),
                    dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string());
  }
  /// Explicit frame files (in playing order) and a name for reports.
  Sequence(std::vector<std::filesystem::path> frames, std::string name)
      : frames_(std::move(frames)), name_(std::move(name)) {}

  std::size_t size() const { return frames_.size(); }
  const std::vector<std::filesystem::path>& frames() const { return frames_; }
  const std::filesystem::path& frame(std::size_t i) const { return frames_.at(i); }
  const std::string& name() const { return name_; }

  /// Descriptors of all frames (compute_descriptors).
  template <RuntimeDescriptor D>
  std::vector<typename D::Value> descriptors(const D& d, const SequenceOptions& opts = {}) const {
    return compute_descriptors(d, std::span<const std::filesystem::path>(frames_), opts);
  }

 private:
  std::vector<std::filesystem::path> frames_;
  std::string name_;
};

}  // namespace descry
