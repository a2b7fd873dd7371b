// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The two checksums of PNG and zlib streams (also used by the descriptor cache): CRC-32 and
/// Adler-32.

#include <cstdint>
#include <span>

namespace descry {

/// CRC-32 (ISO-HDLC, polynomial 0xEDB88320) as used by PNG chunks; `crc` continues a running CRC.
inline std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::uint8_t byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

/// Adler-32 checksum of a zlib stream's uncompressed data.
inline std::uint32_t adler32(std::span<const std::uint8_t> data) {
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t byte : data) {
    a = (a + byte) % 65521u;
    b = (b + a) % 65521u;
  }
  return (b << 16) | a;
}

}  // namespace descry
