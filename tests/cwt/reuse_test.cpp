// What the speed work on `phm cwt --frames` (docs/cwt.md, "Performance") must not change:
// Cwt::for_length shares a filter bank only where the result is bit-identical to a fresh
// transform; pooled work arrays carry nothing from one call to the next; the AVX2 and portable
// log(1 + |W|) paths give identical bytes; thread counts give identical bytes.
#include <catch2/catch.hpp>

#include <phm/cwt.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>

namespace {

using phm::Index;
using phm::Vector;
using phm::cwt::Cwt;
using phm::cwt::CwtOptions;

Vector noise_and_tone(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  Vector x(n);
  for (Index i = 0; i < n; ++i)
    x[i] = phm::standard_normal(rng) + 2.0 * std::sin(0.25 * static_cast<double>(i));
  return x;
}

CwtOptions blocked_options(Index threads) {
  CwtOptions o;
  o.fft_length_multiple = 16;  // as `phm cwt --frames` sets it (the largest decimation)
  o.threads = threads;
  return o;
}

template <class Scalar>
void expect_same_as_fresh(const Cwt<Scalar>& donor, Index n) {
  const Cwt<Scalar> shared = donor.for_length(n);
  const Cwt<Scalar> fresh(n, donor.scales(), donor.options());
  REQUIRE(shared.fft_length() == fresh.fft_length());
  REQUIRE(shared.pad_left() == fresh.pad_left());
  const phm::VectorX<Scalar> x = noise_and_tone(n, 5).cast<Scalar>();
  CHECK(shared.transform(x).coefficients == fresh.transform(x).coefficients);
  CHECK(shared.frames(x, {100, 50, true}).values == fresh.frames(x, {100, 50, true}).values);
  CHECK(shared.frames(x, {100, 50, false}).values == fresh.frames(x, {100, 50, false}).values);
}

}  // namespace

TEST_CASE("Cwt::for_length equals a transform constructed for that length, bank shared or not", "[cwt][unit]") {
  const auto donor = Cwt<double>::from_frequency_range(3000, 5.0, 400.0, 4.0, blocked_options(1));
  // 3500 samples pad to the donor's FFT length (the bank is shared), 1200 and 9000 do not.
  REQUIRE(Cwt<double>(3500, donor.scales(), donor.options()).fft_length() == donor.fft_length());
  REQUIRE(Cwt<double>(1200, donor.scales(), donor.options()).fft_length() != donor.fft_length());
  for (const Index n : {Index{3500}, Index{1200}, Index{9000}, Index{3000}}) {
    INFO("length " << n);
    expect_same_as_fresh(donor, n);
  }
  const auto donor_f = Cwt<float>::from_frequency_range(3000, 5.0, 400.0, 4.0, blocked_options(1));
  expect_same_as_fresh(donor_f, 3500);
  // The shared bank outlives the transform it came from.
  const Vector x = noise_and_tone(3500, 9);
  auto first = std::make_unique<Cwt<double>>(Cwt<double>::from_frequency_range(3000, 5.0, 400.0, 4.0, blocked_options(1)));
  const Cwt<double> survivor = first->for_length(3500);
  first.reset();
  CHECK(survivor.frames(x).values == Cwt<double>(3500, donor.scales(), donor.options()).frames(x).values);
}

TEST_CASE("Cwt: pooled work arrays carry nothing between calls, paths and threads", "[cwt][unit]") {
  const Index n = 2500;
  const auto cwt = Cwt<double>::from_frequency_range(n, 3.0, 450.0, 6.0, blocked_options(1));
  const auto cwt3 = Cwt<double>::from_frequency_range(n, 3.0, 450.0, 6.0, blocked_options(3));
  const Vector a = noise_and_tone(n, 1);
  const Vector b = 50.0 * noise_and_tone(n, 2);
  const auto fa = cwt.frames(a).values;
  const auto wa = cwt.transform(a).coefficients;
  // Interleave other signals, both paths and the full transform (which leave the arrays dirty
  // in different ways), then the first signal again: identical bytes.
  (void)cwt.frames(b, {100, 100, false});
  (void)cwt.transform(b);
  (void)cwt3.frames(b);
  CHECK(cwt.frames(a).values == fa);
  CHECK(cwt.transform(a).coefficients == wa);
  CHECK(cwt3.frames(a).values == fa);
  CHECK(cwt3.transform(a).coefficients == wa);
}

TEST_CASE("Cwt: the AVX-512, AVX2 and portable log(1 + |W|) paths of the frames give identical bytes", "[cwt][unit]") {
  // On a CPU without AVX-512F (or AVX2) the wider settings fall back and the checks compare a path
  // with itself; the development machine and CI runners have both.
  const Index n = 4001;  // odd lengths leave a scalar tail after the 4- and 8-wide loops
  const Vector x = noise_and_tone(n, 3);
  const auto cwt = Cwt<double>::from_frequency_range(n, 2.0, 400.0, 8.0);
  const auto cwt_f = Cwt<float>::from_frequency_range(n, 2.0, 400.0, 8.0);
  const phm::VectorX<float> xf = x.cast<float>();
  // Windows of one sample make every frame one log(1 + |W|) value (248,062 of them, every one compared).
  const auto with = [&](bool avx2, bool avx512, bool multirate) {
    phm::cwt::detail::cwt_use_avx2 = avx2;
    phm::cwt::detail::cwt_use_avx512 = avx512;
    const phm::cwt::FrameOptions o{multirate ? 100 : 1, multirate ? 100 : 1, multirate};
    auto values = std::make_pair(cwt.frames(x, o).values, cwt_f.frames(xf, o).values);
    phm::cwt::detail::cwt_use_avx2 = true;
    phm::cwt::detail::cwt_use_avx512 = true;
    return values;
  };
  for (const bool multirate : {true, false}) {
    INFO("multirate " << multirate);
    const auto widest = with(true, true, multirate);
    const auto avx2 = with(true, false, multirate);
    const auto portable = with(false, false, multirate);
    CHECK(widest.first == portable.first);
    CHECK(widest.second == portable.second);
    CHECK(avx2.first == portable.first);
    CHECK(avx2.second == portable.second);
  }
}
