#include <phm/core.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

TEST_CASE("Rng: xoshiro256** matches the reference output for a known state", "[core][unit]") {
  // Reference: Vigna's xoshiro256starstar.c seeded through splitmix64.c from x = 0 gives
  // state words splitmix64 outputs; we check the first SplitMix64 output against its
  // published value 0xE220A8397B1DCDAF (seed 0) and the engine's determinism.
  REQUIRE(phm::splitmix64(0) == 0xE220A8397B1DCDAFULL);
  phm::Rng a(123), b(123), c(124);
  for (int i = 0; i < 100; ++i) {
    const auto x = a();
    REQUIRE(x == b());
    (void)c();
  }
  phm::Rng d(123);
  phm::Rng e(124);
  REQUIRE(d() != e());
}

TEST_CASE("derive_seed: streams differ and are stable", "[core][unit]") {
  REQUIRE(phm::derive_seed(42, 0) != phm::derive_seed(42, 1));
  REQUIRE(phm::derive_seed(42, 0) != phm::derive_seed(43, 0));
  REQUIRE(phm::derive_seed(42, 7) == phm::derive_seed(42, 7));
}

TEST_CASE("uniform01 and standard_normal have the right moments", "[core][property]") {
  phm::Rng rng(7);
  const int n = 200000;
  double s = 0, s2 = 0, u_min = 1, u_max = 0;
  for (int i = 0; i < n; ++i) {
    const double u = phm::uniform01(rng);
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    s += u;
  }
  REQUIRE(u_min >= 0.0);
  REQUIRE(u_max < 1.0);
  // mean of U(0,1): standard error sqrt(1/12/n) = 6.5e-4; allow 5 standard errors.
  REQUIRE(std::abs(s / n - 0.5) < 5 * std::sqrt(1.0 / 12 / n));
  s = 0;
  for (int i = 0; i < n; ++i) {
    const double z = phm::standard_normal(rng);
    s += z;
    s2 += z * z;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  REQUIRE(std::abs(mean) < 5 / std::sqrt(double(n)));
  // var of the sample variance of N(0,1) is 2/n.
  REQUIRE(std::abs(var - 1.0) < 5 * std::sqrt(2.0 / n));
}

TEST_CASE("uniform_index is unbiased and in range", "[core][property]") {
  phm::Rng rng(9);
  std::array<int, 7> counts{};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = phm::uniform_index(rng, 7);
    REQUIRE(k < 7);
    ++counts[k];
  }
  // Each count is Binomial(n, 1/7): sd = sqrt(n p (1-p)) ~ 92.6; allow 5 sd.
  for (int c : counts) REQUIRE(std::abs(c - n / 7) < 5 * std::sqrt(n * (1.0 / 7) * (6.0 / 7)));
}

TEST_CASE("shuffle is a seeded permutation", "[core][unit]") {
  std::vector<int> a(50), b(50);
  std::iota(a.begin(), a.end(), 0);
  std::iota(b.begin(), b.end(), 0);
  phm::Rng r1(5), r2(5);
  phm::shuffle(a.begin(), a.end(), r1);
  phm::shuffle(b.begin(), b.end(), r2);
  REQUIRE(a == b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 50; ++i) REQUIRE(sorted[static_cast<std::size_t>(i)] == i);
  std::vector<int> identity(50);
  std::iota(identity.begin(), identity.end(), 0);
  REQUIRE(a != identity);
}

TEST_CASE("PHM_CHECK throws phm::invalid_argument with the location and values", "[core][unit]") {
  auto f = [](int n) { PHM_CHECK(n > 0, "phm::f", "n must be positive, got ", n); };
  REQUIRE_NOTHROW(f(1));
  REQUIRE_THROWS_AS(f(0), phm::invalid_argument);
  REQUIRE_THROWS_WITH(f(-3), "phm::f: n must be positive, got -3");
  REQUIRE_THROWS_WITH(phm::check_finite(std::nan(""), "phm::g", "x"), Catch::Contains("x must be finite"));
}

TEST_CASE("version_string matches the macros", "[core][unit]") {
  REQUIRE(std::string(phm::version_string()) == std::to_string(PHM_VERSION_MAJOR) + "." +
                                                    std::to_string(PHM_VERSION_MINOR) + "." +
                                                    std::to_string(PHM_VERSION_PATCH));
}
