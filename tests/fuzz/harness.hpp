// SPDX-License-Identifier: MPL-2.0
#pragma once
// The libFuzzer harnesses' entry points (tests/fuzz/README in docs/reliability.md). Each takes
// the fuzzed bytes and returns 0; a contract violation (an exception descry does not document,
// an inconsistent result) aborts, which libFuzzer reports as a finding. The heavy headers are
// compiled once per group (readers.cpp, descriptors.cpp) and linked into one small executable per
// harness (main_<harness>.cpp).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace descry::fuzz {

int read_off(const std::uint8_t* data, std::size_t size);
int read_obj(const std::uint8_t* data, std::size_t size);
int read_ply(const std::uint8_t* data, std::size_t size);
int read_stl(const std::uint8_t* data, std::size_t size);

/// A descriptor's `read` (name as in the registry: shvr, mds, amrg, srg, extent, sph).
int descriptor_read(const char* name, const std::uint8_t* data, std::size_t size);
/// A corrupt descriptor-cache entry file.
int descriptor_cache(const std::uint8_t* data, std::size_t size);
/// DescriptorRegistry::create(name, settings) with fuzzed key/value settings.
int settings(const std::uint8_t* data, std::size_t size);
/// decode_npy.
int npy(const std::uint8_t* data, std::size_t size);

/// Aborts with a message on stderr (a finding).
[[noreturn]] inline void violation(const char* harness, const char* what) {
  std::fprintf(stderr, "descry fuzz %s: contract violated: %s\n", harness, what);
  std::fflush(stderr);
  std::abort();
}

}  // namespace descry::fuzz
