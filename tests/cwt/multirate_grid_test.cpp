// The multi-rate factor as a property of the scale (not of the FFT length) and FFT lengths made
// a multiple of it: what lets blocked frames (phm cwt --frames, docs/io.md "Streaming") evaluate
// every block on the whole-file decimation grid.
#include <phm/cwt.hpp>

#include <catch2/catch.hpp>

using phm::Index;

TEST_CASE("multirate_decimation: a power of two from the band, equal for every FFT length", "[cwt][multirate]") {
  phm::cwt::CwtOptions options;  // Morlet 6, 1 kHz, oversampling 3
  const phm::Vector scales = phm::cwt::scales_from_frequency_range(options.wavelet, 2.0, 400.0, 4.0, 1000.0);
  // 2 Hz (s = 0.4775 s): the band |psi^| >= 1e-4 peak is u in [1.708, 10.292] rad, i.e. w =
  // 8.584 / (2 pi 0.4775 s 1 kHz) = 2.86e-3 cycles per sample; D·3·w <= 1 gives D = 64 (D <= 116.5).
  CHECK(phm::cwt::multirate_decimation(scales[0], options) == 64);
  // The top scale (s = 2.64e-3 s): its band reaches Nyquist, w = 0.5 - 1.708/(2 pi 2.64e-3 s 1 kHz)
  // = 0.397, D <= 0.84: no decimation.
  CHECK(phm::cwt::multirate_decimation(scales[scales.size() - 1], options) == 1);
  Index previous = 1 << 20;
  for (Index j = 0; j < scales.size(); ++j) {
    const Index d = phm::cwt::multirate_decimation(scales[j], options);
    CHECK((d >= 1 && (d & (d - 1)) == 0));
    CHECK(d <= previous);  // higher frequencies are decimated less
    previous = d;
  }
  phm::cwt::CwtOptions dog = options;
  dog.wavelet = phm::cwt::Wavelet::dog(2);
  CHECK(phm::cwt::multirate_decimation(scales[0], dog) == 1);  // real wavelets are never decimated

  options.fft_length_multiple = 64;
  for (const Index n : {Index{1000}, Index{1234}, Index{4097}}) {
    const phm::cwt::Cwt<double> cwt(n, scales, options);
    INFO("n = " << n << ", M = " << cwt.fft_length());
    CHECK(cwt.fft_length() % 64 == 0);
    CHECK(cwt.fft_length() >= n + 2 * cwt.pad_left());
    for (Index j = 0; j < scales.size(); ++j)
      CHECK(cwt.fft_length() / cwt.multirate_length(j) == phm::cwt::multirate_decimation(scales[j], options));
  }
  options.fft_length_multiple = 24;
  CHECK_THROWS_WITH(phm::cwt::Cwt<double>(1000, scales, options), Catch::Contains("fft_length_multiple"));
}
