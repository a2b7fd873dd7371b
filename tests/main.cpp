// SPDX-License-Identifier: MPL-2.0
// doctest runner. In debug builds on Linux, floating-point traps make a NaN or division by zero
// fail at the instruction that produced it (libigl's habit).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#if defined(__linux__) && !defined(NDEBUG) && defined(__GLIBC__)
#include <fenv.h>
#endif

int main(int argc, char** argv) {
#if defined(__linux__) && !defined(NDEBUG) && defined(__GLIBC__)
  if (!std::getenv("DESCRY_NO_FPE")) feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
  doctest::Context ctx(argc, argv);
  return ctx.run();
}
