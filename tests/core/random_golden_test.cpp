// Golden values of every random stream, computed by an independent Python implementation of the
// published algorithms (tests/data/core/make_rng_golden.py: SplitMix64 from splitmix64.c,
// xoshiro256** 1.0 from xoshiro256starstar.c). The integer streams and the uniforms are compared
// bit for bit, so any compiler (the `clang` preset builds and runs this same test) that changes
// a single bit fails here. The normal deviates go through the C library's log and cos: they are
// compared to 2 ulp (rel 4.5e-16), the libm difference allowed across platforms; on this machine
// the error is 0. The same numbers are checked under the `clang` preset
// (build/clang/tests/phm_core_tests "[golden]"; docs/testing.md).
#include <phm/core/random.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "support/tolerance.hpp"

using phm::test::IsClose;

namespace {

// Read with nlohmann directly (no phm::io): this file needs only the header-only generators, so
// it also builds on its own with any compiler (docs/testing.md, "Random streams on clang").
const nlohmann::json& golden() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(PHM_TEST_DATA_DIR) + "/core/rng_golden.json");
    REQUIRE(in.good());
    return nlohmann::json::parse(in);
  }();
  return j;
}

}  // namespace

TEST_CASE("splitmix64 and derive_seed: golden values of the reference algorithm", "[core][golden]") {
  REQUIRE(golden().at("splitmix64").size() == 4);
  for (const auto& row : golden().at("splitmix64")) {
    INFO("x = " << row[0].get<std::uint64_t>());
    CHECK(phm::splitmix64(row[0].get<std::uint64_t>()) == row[1].get<std::uint64_t>());
  }
  REQUIRE(golden().at("derive_seed").size() == 12);
  for (const auto& row : golden().at("derive_seed")) {
    INFO("seed = " << row[0].get<std::uint64_t>() << ", stream = " << row[1].get<std::uint64_t>());
    CHECK(phm::derive_seed(row[0].get<std::uint64_t>(), row[1].get<std::uint64_t>()) == row[2].get<std::uint64_t>());
  }
  // Constant-evaluated too: the same numbers at compile time.
  static_assert(phm::splitmix64(0) == 0xE220A8397B1DCDAFULL);
}

TEST_CASE("Rng: xoshiro256** outputs equal the reference implementation's, bit for bit", "[core][golden]") {
  REQUIRE(golden().at("xoshiro256ss").size() == 4);
  for (const auto& stream : golden().at("xoshiro256ss")) {
    const auto seed = stream.at("seed").get<std::uint64_t>();
    INFO("seed = " << seed);
    phm::Rng rng(seed);
    for (const auto& expected : stream.at("outputs")) CHECK(rng() == expected.get<std::uint64_t>());
    // reseed restarts the same stream.
    rng.reseed(seed);
    CHECK(rng() == stream.at("outputs")[0].get<std::uint64_t>());
  }
}

TEST_CASE("uniform01, uniform01_open_low and uniform_index: golden values, bit for bit", "[core][golden]") {
  phm::Rng a(42);
  for (const auto& expected : golden().at("uniform01_seed42")) CHECK(phm::uniform01(a) == expected.get<double>());
  phm::Rng b(42);
  for (const auto& expected : golden().at("uniform01_open_low_seed42"))
    CHECK(phm::uniform01_open_low(b) == expected.get<double>());
  // One generator through all n in order: the draws consumed by the rejection branch
  // (n = 2^63 + 1 rejects about half) must match too, or every later value shifts.
  phm::Rng c(9);
  for (const auto& row : golden().at("uniform_index_seed9")) {
    const auto n = row[0].get<std::uint64_t>();
    INFO("n = " << n);
    CHECK(phm::uniform_index(c, n) == row[1].get<std::uint64_t>());
  }
}

TEST_CASE("standard_normal: golden Box-Muller deviates within 2 ulp", "[core][golden]") {
  phm::Rng rng(7);
  double worst = 0;
  for (const auto& expected : golden().at("standard_normal_seed7")) {
    const double z = phm::standard_normal(rng), e = expected.get<double>();
    worst = std::max(worst, std::abs(z - e) / std::abs(e));
    CHECK_THAT(z, IsClose(e, {.rel = 4.5e-16}));
  }
  INFO("worst relative error " << worst);
  CHECK(golden().at("standard_normal_seed7").size() == 16);
}

TEST_CASE("shuffle: Fisher-Yates permutation equals the reference", "[core][golden]") {
  std::vector<int> v(20);
  std::iota(v.begin(), v.end(), 0);
  phm::Rng rng(5);
  phm::shuffle(v.begin(), v.end(), rng);
  CHECK(v == golden().at("shuffle_0_to_19_seed5").get<std::vector<int>>());
}
