// Randomness without a global generator (docs/conventions.md):
//  * every stochastic API takes a seed (std::uint64_t) or an Rng&;
//  * independent streams come from derive_seed(seed, stream), so work split over
//    threads draws the same numbers whatever the thread count;
//  * the distributions below are written out here, not taken from <random>, because
//    std::normal_distribution & co. differ between standard libraries: the same seed
//    gives the same numbers with g++ and clang, libstdc++ and libc++.
#ifndef PHM_CORE_RANDOM_HPP
#define PHM_CORE_RANDOM_HPP

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>

namespace phm {

/// The seed used when a caller does not choose one (reference scenario: 42).
inline constexpr std::uint64_t default_seed = 42;

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of the independent sub-stream `stream` of `seed` (e.g. one per mode or restart).
[[nodiscard]] constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
  return splitmix64(splitmix64(seed) ^ splitmix64(stream + 0x632BE59BD9B4E019ULL));
}

/// xoshiro256** 1.0 (Blackman & Vigna 2018). Satisfies UniformRandomBitGenerator.
class Rng {
 public:
  using result_type = std::uint64_t;

  explicit constexpr Rng(std::uint64_t seed = default_seed) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    // The state is the SplitMix64 stream started at `seed`, as Vigna recommends.
    std::uint64_t x = seed;
    for (auto& word : s_) {
      word = splitmix64(x);
      x += 0x9E3779B97F4A7C15ULL;
    }
  }

  [[nodiscard]] static constexpr result_type min() noexcept { return 0; }
  [[nodiscard]] static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

/// Uniform double in [0, 1) with 53 random bits.
[[nodiscard]] inline double uniform01(Rng& rng) noexcept {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform double in (0, 1]: safe to take the logarithm of.
[[nodiscard]] inline double uniform01_open_low(Rng& rng) noexcept {
  return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
}

/// Unbiased uniform integer in [0, n): rejection of the incomplete last block of 2^64. @pre n > 0.
[[nodiscard]] inline std::uint64_t uniform_index(Rng& rng, std::uint64_t n) noexcept {
  const std::uint64_t excess = (std::numeric_limits<std::uint64_t>::max() % n + 1) % n;  // 2^64 mod n
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - excess;       // accept x <= limit
  std::uint64_t x = rng();
  while (x > limit) x = rng();
  return x % n;
}

/// Standard normal deviate by the Box–Muller transform (one of the pair is used, so the
/// function keeps no state and a stream of calls is reproducible from the generator alone).
[[nodiscard]] inline double standard_normal(Rng& rng) noexcept {
  const double u1 = uniform01_open_low(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// Fisher–Yates shuffle of [first, last) with phm's generator (std::shuffle is not portable).
template <class RandomIt>
void shuffle(RandomIt first, RandomIt last, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(last - first);
  for (std::uint64_t i = n; i > 1; --i) {
    const auto j = uniform_index(rng, i);
    using std::swap;
    swap(first[static_cast<std::ptrdiff_t>(i - 1)], first[static_cast<std::ptrdiff_t>(j)]);
  }
}

}  // namespace phm

#endif  // PHM_CORE_RANDOM_HPP
