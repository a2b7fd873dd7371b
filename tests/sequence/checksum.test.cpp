// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstdint>
#include <descry/sequence/checksum.hpp>
#include <span>
#include <string_view>
#include <vector>

namespace {
std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

TEST_SUITE("sequence") {
  TEST_CASE("crc32: the standard check values, and a running CRC continues over chunks") {
    using descry::crc32;
    CHECK(crc32(bytes_of("")) == 0u);
    CHECK(crc32(bytes_of("123456789")) == 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
    CHECK(crc32(bytes_of("IEND")) == 0xAE426082u);       // the CRC closing every PNG file
    const std::string_view text = "The quick brown fox jumps over the lazy dog";
    CHECK(crc32(bytes_of(text)) == 0x414FA339u);
    CHECK(crc32(bytes_of(text.substr(10)), crc32(bytes_of(text.substr(0, 10)))) == 0x414FA339u);
  }

  TEST_CASE("adler32: the standard check values, and the modulus 65521 wraps") {
    using descry::adler32;
    CHECK(adler32(bytes_of("")) == 1u);
    CHECK(adler32(bytes_of("Wikipedia")) == 0x11E60398u);
    CHECK(adler32(bytes_of("123456789")) == 0x091E01DEu);
    // 5553 bytes of 0xFF: a = 1 + 5553*255 mod 65521, b = sum_k (1 + 255 k) mod 65521, computed here.
    const std::vector<std::uint8_t> ff(5553, 0xFF);
    std::uint64_t a = 1, b = 0;
    for (std::size_t k = 0; k < ff.size(); ++k) {
      a += 0xFF;
      b += a;
    }
    CHECK(adler32(ff) == static_cast<std::uint32_t>(((b % 65521) << 16) | (a % 65521)));
  }
}
