// The production CWT path -- L1 normalisation, reflect padding, analytic Morse and Morlet, an even
// FFT length with its Nyquist bin -- against tests/data/cwt/make_l1_reflect_reference.py, a NumPy
// implementation written from docs/cwt.md only and evaluated by explicit DFT sums (no FFT).
#include <catch2/catch.hpp>

#include <phm/cwt.hpp>
#include <phm/io.hpp>

#include <cmath>
#include <string>

TEST_CASE("Cwt: L1 + reflect padding (Morse 3,20 and Morlet 6) equals the direct-DFT NumPy reference",
          "[cwt][reference]") {
  const auto table = phm::io::read_csv(std::string(PHM_TEST_DATA_DIR) + "/cwt/l1_reflect_reference.csv");
  const phm::Vector x = table.column("x");
  REQUIRE(x.size() == 256);
  for (const auto& [name, wavelet] : {std::pair{"morlet", phm::cwt::Wavelet::morlet(6.0)},
                                      std::pair{"morse", phm::cwt::Wavelet::morse(3.0, 20.0)}}) {
    INFO(name);
    phm::cwt::CwtOptions opt;  // defaults: L1, reflect, 4 e-folding times of padding
    opt.sampling_rate = 1000.0;
    opt.wavelet = wavelet;
    REQUIRE(opt.normalization == phm::cwt::Normalization::l1);
    REQUIRE(opt.padding == phm::cwt::Padding::reflect);
    phm::Vector scales(3);
    const double frequencies[] = {40.0, 120.0, 350.0};
    for (int j = 0; j < 3; ++j) scales[j] = phm::cwt::frequency_to_scale(wavelet, frequencies[j]);
    const phm::cwt::Cwt<double> cwt(x.size(), scales, opt);
    const auto w = cwt.transform(x).coefficients;
    for (phm::Index j = 0; j < 3; ++j) {
      const phm::Vector re = table.column("re_" + std::string(name) + "_" + std::to_string(j));
      const phm::Vector im = table.column("im_" + std::string(name) + "_" + std::to_string(j));
      const double peak = std::max(re.cwiseAbs().maxCoeff(), im.cwiseAbs().maxCoeff());
      const double err = std::max((w.col(j).real() - re).cwiseAbs().maxCoeff(), (w.col(j).imag() - im).cwiseAbs().maxCoeff());
      INFO("scale " << j << ": max error " << err << " of a peak " << peak);
      // O(M^2) sums of ~600 terms against FFTW, and bins below 1e-13 of the peak skipped by the
      // production path: agreement to 1e-11 of the largest coefficient.
      CHECK(err <= 1e-11 * peak);
    }
  }
}
