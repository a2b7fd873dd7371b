// SPDX-License-Identifier: MPL-2.0
#pragma once
// Building binary file images byte by byte in tests.

#include <cstring>
#include <string>

namespace descry::test {

/// Appends the native (little-endian on our targets) bytes of `v` to `s`.
template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

}  // namespace descry::test
