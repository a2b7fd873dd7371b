// SPDX-License-Identifier: MPL-2.0
// Harnesses of the descriptor deserialisers, the descriptor cache, the registry's settings
// parsers and the .npy decoder. Contract of each in its comment; any other exception, a crash,
// or a broken invariant is a finding.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/sequence/checksum.hpp>
#include <descry/sequence/descriptor_cache.hpp>
#include <descry/sequence/npy.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "harness.hpp"

namespace descry::fuzz {

namespace {

const DescriptorRegistry& registry() {
  static const DescriptorRegistry r = builtin_descriptors();
  return r;
}

const AnyDescriptor& descriptor(const std::string& name) {
  static std::map<std::string, std::unique_ptr<AnyDescriptor>> made;
  auto& p = made[name];
  if (!p) p = std::make_unique<AnyDescriptor>(registry().create(name));
  return *p;
}

std::string write_value(const AnyDescriptor& d, const AnyDescriptorValue& v) {
  std::ostringstream os(std::ios::binary);
  d.write(os, v);
  return os.str();
}

}  // namespace

// Contract: d.read gives an IoError, or a value that writes and reads back to the same bytes,
// and whose dissimilarity to itself is a finite number >= 0 (or a documented InvalidArgument /
// NumericalError for a value the distance cannot handle).
int descriptor_read(const char* name, const std::uint8_t* data, std::size_t size) {
  const AnyDescriptor& d = descriptor(name);
  std::istringstream is(std::string(reinterpret_cast<const char*>(data), size), std::ios::binary);
  AnyDescriptorValue v;
  try {
    v = d.read(is);
  } catch (const IoError&) {
    return 0;
  }
  const std::string once = write_value(d, v);
  AnyDescriptorValue again;
  try {
    std::istringstream is2(once, std::ios::binary);
    again = d.read(is2);
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    violation(name, "a value read cannot be read back after write");
  }
  if (write_value(d, again) != once) violation(name, "write(read(write(v))) differs from write(v)");
  try {
    const double s = d.dissimilarity(v, v);
    if (!std::isfinite(s) || s < 0) {
      std::fprintf(stderr, "dissimilarity(v, v) = %g\n", s);
      violation(name, "dissimilarity of a value read with itself is not a finite number >= 0");
    }
  } catch (const InvalidArgument&) {
  } catch (const NumericalError&) {
  }
  return 0;
}

namespace {
/// A mesh file and a cache folder, made once per process (removed at exit).
struct CacheScene {
  std::filesystem::path dir, mesh;
  CacheScene() {
    dir = std::filesystem::temp_directory_path() / ("descry_fuzz_cache_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    mesh = dir / "tet.off";
    std::ofstream(mesh) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  }
  ~CacheScene() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};
void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int b = 0; b < bytes; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}
}  // namespace

// Contract: DescriptorCache::load of a corrupt entry never throws and returns nothing or a value
// the descriptor accepts. Byte 0 picks the descriptor and the mode: raw (the rest is the whole
// entry file) or wrapped (the rest is the value, framed with the right magic, key and CRC so the
// fuzzer reaches d.read through the cache).
int descriptor_cache(const std::uint8_t* data, std::size_t size) {
  static const CacheScene scene;
  static const char* names[] = {"extent", "shvr", "mds", "amrg", "srg"};
  if (size == 0) return 0;
  const AnyDescriptor& d = descriptor(names[(data[0] >> 1) % 5]);
  const bool wrapped = (data[0] & 1) != 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const DescriptorCache cache(scene.dir);
  const auto entry = cache.entry_path(d, scene.mesh);
  std::string file;
  if (wrapped) {
    // The key exactly as DescriptorCache::make_key builds it (kept in step by the seed corpus:
    // a wrapped entry of a real value must hit).
    std::error_code ec;
    const auto fsize = std::filesystem::file_size(scene.mesh, ec);
    const auto mtime = std::filesystem::last_write_time(scene.mesh, ec);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count();
    const auto canon = std::filesystem::weakly_canonical(std::filesystem::absolute(scene.mesh), ec).string();
    const std::string key = canon + '\n' + std::to_string(fsize) + '\n' + std::to_string(ns) + '\n' +
                            d.name() + '\n' + d.parameters() + '\n' + version_string;
    file.assign("DSCRYDC\0", 8);
    put_le(file, DescriptorCache::kFormatVersion, 4);
    put_le(file, key.size(), 4);
    file += key;
    put_le(file, rest.size(), 8);
    file += rest;
    put_le(
        file,
        crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size())),
        4);
  } else {
    file = rest;
  }
  std::ofstream(entry, std::ios::binary | std::ios::trunc)
      .write(file.data(), static_cast<std::streamsize>(file.size()));
  try {
    const auto v = cache.load(d, scene.mesh);
    if (v) (void)write_value(d, *v);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    violation("descriptor_cache", "load threw for a corrupt entry");
  }
  return 0;
}

// Contract: DescriptorRegistry::create(name, settings) gives a descriptor or an InvalidArgument.
// Input: the descriptor name, then key=value lines ('\n' separated).
int settings(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> lines;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t e = std::min(text.find('\n', at), text.size());
    lines.push_back(text.substr(at, e - at));
    at = e + 1;
  }
  if (lines.empty()) return 0;
  const std::string name(lines[0]);
  DescriptorSettings s;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t eq = lines[i].find('=');
    if (eq == std::string_view::npos) continue;
    s[std::string(lines[i].substr(0, eq))] = std::string(lines[i].substr(eq + 1));
  }
  try {
    const AnyDescriptor d = registry().create(name, s);
    (void)d.parameters();
  } catch (const InvalidArgument&) {
  }
  return 0;
}

// Contract: decode_npy gives an IoError or a matrix whose size the header announced.
int npy(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const Eigen::MatrixXd M = decode_npy(bytes, "fuzz.npy");
    if (M.rows() < 0 || M.cols() < 0) violation("npy", "negative size");
    if (static_cast<std::size_t>(M.size()) > bytes.size()) violation("npy", "more values than bytes");
    // Re-encoding and decoding is exact.
    const Eigen::MatrixXd N = decode_npy(encode_npy(M), "again.npy");
    if (N.rows() != M.rows() || N.cols() != M.cols() ||
        (M.size() > 0 &&
         std::memcmp(N.data(), M.data(), sizeof(double) * static_cast<std::size_t>(M.size())) != 0))
      violation("npy", "encode/decode round trip differs");
  } catch (const IoError&) {
  }
  return 0;
}

}  // namespace descry::fuzz
