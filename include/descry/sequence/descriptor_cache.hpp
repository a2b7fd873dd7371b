// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A disk cache of descriptor values, so a sequence's descriptors are computed once across runs.
///
/// One file per (mesh file, descriptor, parameters) in a cache folder, named by a 64-bit FNV-1a
/// hash of the canonical mesh path, `d.name()` and `d.parameters()`. Each file holds:
///
///     8 bytes  magic "DSCRYDC\0"
///     u32      format version (kFormatVersion)
///     u32 + n  key: canonical path, file size, mtime (ns), name, parameters, descry version
///     u64 + m  the value, as written by d.write
///     u32      CRC-32 of the value bytes
///
/// (integers little-endian). A lookup is a hit only if the whole key matches, so a changed
/// mesh (size or modification time), other parameters, another descry version, a hash
/// collision, a foreign or truncated file, or a value `d.read` rejects are all misses; a later
/// `store` overwrites the stale entry. Writes go to a temporary file (named by process and
/// object, core/atomic_file.hpp) renamed into place, so concurrent readers never see half a file
/// and concurrent writers of the same entry, threads or processes, are safe: the last rename wins.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "descry/core/atomic_file.hpp"
#include "descry/core/error.hpp"
#include "descry/core/version.hpp"
#include "descry/descriptor/any_descriptor.hpp"
#include "descry/sequence/checksum.hpp"

namespace descry {

/// Hit and miss counts of a cache.
struct CacheStats {
  std::size_t hits = 0, misses = 0, stores = 0;
};

/// Descriptor values cached on disk in a folder (created on first store).
class DescriptorCache {
 public:
  static constexpr std::uint32_t kFormatVersion = 1;

  explicit DescriptorCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

  const std::filesystem::path& directory() const { return dir_; }

  /// The cached value of `mesh` under `d`, or nothing (a miss). Never throws for a bad cache
  /// file (that is a miss); \throws IoError if `mesh` itself does not exist.
  template <RuntimeDescriptor D>
  std::optional<typename D::Value> load(const D& d, const std::filesystem::path& mesh) const {
    const std::string key = make_key(d, mesh);
    std::ifstream is(entry_path(d, mesh), std::ios::binary);
    if (!is) return miss<typename D::Value>();
    std::ostringstream ss;
    ss << is.rdbuf();
    const std::string bytes = ss.str();
    std::size_t pos = 0;
    auto take = [&](std::size_t n) -> const char* {
      if (bytes.size() - pos < n) return nullptr;
      const char* p = bytes.data() + pos;
      pos += n;
      return p;
    };
    const char* magic = take(8);
    if (!magic || std::string(magic, 8) != std::string("DSCRYDC\0", 8)) return miss<typename D::Value>();
    std::uint64_t version = 0, klen = 0, vlen = 0, crc = 0;
    if (!get_le(take(4), 4, version) || version != kFormatVersion) return miss<typename D::Value>();
    if (!get_le(take(4), 4, klen)) return miss<typename D::Value>();
    const char* k = take(klen);
    if (!k || std::string(k, klen) != key) return miss<typename D::Value>();
    if (!get_le(take(8), 8, vlen)) return miss<typename D::Value>();
    const char* v = take(vlen);
    if (!v || !get_le(take(4), 4, crc)) return miss<typename D::Value>();
    const std::string value(v, vlen);
    if (crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(value.data()),
                                            value.size())) != crc)
      return miss<typename D::Value>();
    try {
      std::istringstream vs(value, std::ios::binary);
      auto out = d.read(vs);
      ++hits_;
      return out;
    } catch (const std::exception&) {
      return miss<typename D::Value>();
    }
  }

  /// Stores `value` as the descriptor of `mesh` under `d`.
  /// \throws IoError if the folder or file cannot be written or `mesh` does not exist.
  template <RuntimeDescriptor D>
  void store(const D& d, const std::filesystem::path& mesh, const typename D::Value& value) const {
    const std::string key = make_key(d, mesh);
    std::ostringstream vs(std::ios::binary);
    d.write(vs, value);
    const std::string v = vs.str();
    std::string out("DSCRYDC\0", 8);
    put_le(out, kFormatVersion, 4);
    put_le(out, key.size(), 4);
    out += key;
    put_le(out, v.size(), 8);
    out += v;
    put_le(out,
           crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(v.data()), v.size())),
           4);
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw IoError(dir_.string(), "", "cannot create cache folder: " + ec.message());
    write_file_atomically(entry_path(d, mesh), out);
    ++stores_;
  }

  /// The cached value, or `compute()` stored then returned.
  template <RuntimeDescriptor D, class Compute>
  typename D::Value get_or_compute(const D& d, const std::filesystem::path& mesh, Compute&& compute) const {
    if (auto v = load(d, mesh)) return std::move(*v);
    typename D::Value v = compute();
    store(d, mesh, v);
    return v;
  }

  CacheStats stats() const { return {hits_.load(), misses_.load(), stores_.load()}; }

  /// The cache file of an entry (whether it exists or not).
  template <RuntimeDescriptor D>
  std::filesystem::path entry_path(const D& d, const std::filesystem::path& mesh) const {
    const std::string id =
        canonical(mesh) + '\n' + std::string(d.name()) + '\n' + std::string(d.parameters());
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : id) h = (h ^ c) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return dir_ / (std::string(d.name()) + "-" + buf + ".dsc");
  }

 private:
  static std::string canonical(const std::filesystem::path& mesh) {
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(std::filesystem::absolute(mesh, ec), ec);
    return ec ? std::filesystem::absolute(mesh).string() : c.string();
  }
  template <RuntimeDescriptor D>
  static std::string make_key(const D& d, const std::filesystem::path& mesh) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(mesh, ec);
    if (ec) throw IoError(mesh.string(), "", "cannot stat mesh file: " + ec.message());
    const auto mtime = std::filesystem::last_write_time(mesh, ec);
    if (ec) throw IoError(mesh.string(), "", "cannot stat mesh file: " + ec.message());
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count();
    return canonical(mesh) + '\n' + std::to_string(size) + '\n' + std::to_string(ns) + '\n' +
           std::string(d.name()) + '\n' + std::string(d.parameters()) + '\n' + version_string;
  }
  static void put_le(std::string& out, std::uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
  }
  static bool get_le(const char* p, int bytes, std::uint64_t& v) {
    if (!p) return false;
    v = 0;
    for (int b = 0; b < bytes; ++b)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[b])) << (8 * b);
    return true;
  }
  template <class V>
  std::optional<V> miss() const {
    ++misses_;
    return std::nullopt;
  }

  std::filesystem::path dir_;
  mutable std::atomic<std::size_t> hits_{0}, misses_{0}, stores_{0};
};

}  // namespace descry
