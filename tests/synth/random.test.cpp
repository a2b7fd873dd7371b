// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <descry/synth/random.hpp>
#include <vector>

using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("splitmix64, derive_seed and xoshiro256**: the reference outputs (platform independent)") {
    std::uint64_t state = 0;
    // splitmix64 from state 0: the published reference sequence.
    CHECK(splitmix64(state) == 0xE220A8397B1DCDAFull);
    CHECK(splitmix64(state) == 0x6E789E6AA1B965F4ull);
    CHECK(splitmix64(state) == 0x06C45D188009454Full);
    // Values of an independent implementation of the same definitions (Python integers).
    CHECK(derive_seed(2024, 0) == 0x18E430BB1511F2D2ull);
    CHECK(derive_seed(2024, 1) == 0x4C6D2248ECC824B8ull);
    Rng r(42);
    CHECK(r.next_u64() == 0x15780B2E0C2EC716ull);
    CHECK(r.next_u64() == 0x6104D9866D113A7Eull);
    CHECK(r.next_u64() == 0xAE17533239E499A1ull);
  }

  TEST_CASE("draws: same seed same stream; uniform in [lo, hi), below(n) in [0, n), normal ~ N(0, 1)") {
    Rng a(7), b(7), c(8);
    bool differs = false;
    for (int k = 0; k < 10; ++k) {
      const double x = a.uniform();
      CHECK(x == b.uniform());
      differs |= x != c.uniform();
    }
    CHECK(differs);
    Rng r(123);
    const int n = 200000;
    double sum = 0, sum_n = 0, sum_n2 = 0;
    std::vector<int> bins(5, 0);
    for (int k = 0; k < n; ++k) {
      const double u = r.uniform(-2.0, 3.0);
      CHECK((u >= -2.0 && u < 3.0));
      sum += u;
      const std::uint64_t i = r.below(5);
      REQUIRE(i < 5);
      ++bins[i];
      const double z = r.normal();
      REQUIRE(std::isfinite(z));
      sum_n += z;
      sum_n2 += z * z;
    }
    CHECK(sum / n == doctest::Approx(0.5).epsilon(0.01));  // 4.5 sigma of the mean is ~0.0146
    for (int k = 0; k < 5; ++k) CHECK(bins[k] == doctest::Approx(n / 5.0).epsilon(0.02));
    CHECK(std::abs(sum_n / n) < 0.01);
    CHECK(sum_n2 / n == doctest::Approx(1.0).epsilon(0.02));
  }
}
